// rt_cpu_costs.h - the control CPU's instructions per kernel call, written by
// tests/firmware/cpu/calibrate_cpu.sh (make calibrate-cpu); do not edit.
//
// Measured under qemu-riscv32 (the plugin qemu_icount.c) on the firmware built
// for rv32imf, tree 6122a31e1f3c9d889db9d068edcbefc44c4ac7f6 of firmware/, and fitted per
// kernel over every call of these frames (rtsim --engine golden):
//   cornell16: scenes/cornell.json --res 16x16 --spp 2
//   cornell24: scenes/cornell.json --res 24x24 --spp 1
//   cornell8: scenes/cornell.json --res 8x8 --spp 4
//   stencil16: scenes/cornell.json --res 16x16 --spp 1 --set render.wavefront=stencil
//   many12: scenes/many-lights.json --res 12x12 --spp 1
//   learned16: scenes/many-lights.json --res 16x16 --spp 2 --set render.learned_occlusion=true --set render.occlusion_tile=4
//   furnace12: scenes/furnace.json --res 12x12 --spp 1
//   glass8: scenes/glass.json --res 8x8 --spp 1
//   glossy4: scenes/glossy.json --res 4x4 --spp 1
// instructions = fixed + per_item * items + per_inner * inner
//              + per_nlogn * items * log2(items)
#ifndef RT_CPU_COSTS_H
#define RT_CPU_COSTS_H

#include "rt_hal.h"

#define RT_CPU_COSTS_FIRMWARE_TREE "6122a31e1f3c9d889db9d068edcbefc44c4ac7f6"

// {fixed, per_item, per_inner, per_nlogn} by rt_cpu_kernel
static const double rt_cpu_costs[RT_CPU_KERNELS][4] = {
    {0.0000, 1711.762502, 0.000000, 464.708224},   // 0 bvh_build
    {343.5747, 27.032554, 6.822848, 0.000000},   // 1 setup
    {61.6443, 332.003218, 0.000000, 0.000000},   // 2 raygen
    {25.1506, 113.013656, 0.000000, 0.000000},   // 3 ray_records
    {0.0000, 51.245182, 0.000000, 0.000000},   // 4 stencil
    {0.0000, 2049.172131, 0.000000, 0.000000},   // 5 launch
    {474.6529, 1531.549247, 170.719103, 0.000000},   // 6 shade
    {77.9259, 137.113271, 5.947373, 0.000000},   // 7 shadow
    {19.9388, 13.053539, 0.000000, 0.000000},   // 8 compaction
    {27.0000, 89.000000, 14.606934, 0.000000},   // 9 accumulate
};

#endif
