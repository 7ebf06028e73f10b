// placeholder until calibrate_cpu.sh writes it
#ifndef RT_CPU_COSTS_H
#define RT_CPU_COSTS_H
#include "rt_hal.h"
static const double rt_cpu_costs[RT_CPU_KERNELS][4] = {{0}};
#endif
