/*
 * rt_launch.h - one ray batch on the accelerator through the HAL: program the
 * launch registers, start, wait for the interrupt, collect status and
 * counters. Freestanding C11.
 */
#ifndef RT_LAUNCH_H
#define RT_LAUNCH_H

#include <stdint.h>

#include "rt_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint32_t scheme, short_k, arity, any_hit;   /* as in rt_trav_cfg */
    uint32_t node_base, node_count, tri_base, tri_count;
    uint32_t ray_base, ray_count, hit_base;
    uint32_t spill_base, spill_stride;
    uint32_t stack_onchip, stack_capacity, max_visits;
    uint32_t exec_mode;        /* MODE's execution fields: RT_MODE_EXEC(exec, wcode) and, under
                                  simd, RT_MODE_PUT(SIMD_RULE, r) | RT_MODE_PUT(SIMD_REFILL, f) */
    uint32_t pass_switch;      /* stencil: cycles between passes */
} rt_launch_desc;

typedef struct {
    uint32_t status;        /* RT_REG_STATUS after completion */
    uint32_t err_status, err_ray, err_addr, err_unit;
    uint32_t cycles, rays, errors, box_busy, tri_busy;
    uint32_t mem_reqs, mem_read_bytes, mem_write_bytes;
    uint32_t ctr[RT_REG_CTR_COUNT];         /* per-ray counter sums, rt_trav_counters order */
    /* execution-scheme counters: node fetches, leaf visits, triangle record
     * fetches, box issues and useful lane slots, triangle issues and useful
     * lane slots, packets */
    uint32_t node_fetches, leaf_visits, tri_fetches;
    uint32_t box_issues, box_useful, tri_issues, tri_useful, packets;
    uint32_t stencil[RT_REG_STENCIL_COUNT]; /* passes, enabled slots, occupied slots per pass kind */
    uint32_t slots[RT_REG_SLOTS_COUNT];     /* slot-cycles by class (RT_CYC_*) */
    uint32_t lanes;         /* RT_REG_LANES: lanes, slots, whether slot-cycles are counted */
} rt_launch_result;

/* 0 when the launch completed (its rays may still carry error statuses:
 * check result->status), -1 when a CSR access failed or the run was stopped. */
int rt_launch(const rt_launch_desc *d, rt_launch_result *result);

#ifdef __cplusplus
}
#endif

#endif
