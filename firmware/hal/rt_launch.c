/*
 * rt_launch.c - one ray batch on the accelerator (rt_launch.h).
 */
#include "rt_launch.h"

#include "rt_hal.h"
#include "rt_regs.h"

int rt_launch(const rt_launch_desc *d, rt_launch_result *r)
{
    const struct {
        uint32_t reg, value;
    } writes[] = {
        {RT_REG_MODE, RT_MODE(d->scheme, d->short_k, d->arity == 4, d->any_hit) | d->exec_mode},
        {RT_REG_NODE_BASE, d->node_base},
        {RT_REG_NODE_COUNT, d->node_count},
        {RT_REG_TRI_BASE, d->tri_base},
        {RT_REG_TRI_COUNT, d->tri_count},
        {RT_REG_RAY_BASE, d->ray_base},
        {RT_REG_RAY_COUNT, d->ray_count},
        {RT_REG_HIT_BASE, d->hit_base},
        {RT_REG_SPILL_BASE, d->spill_base},
        {RT_REG_SPILL_STRIDE, d->spill_stride},
        {RT_REG_STACK_ONCHIP, d->stack_onchip},
        {RT_REG_STACK_CAPACITY, d->stack_capacity},
        {RT_REG_MAX_VISITS, d->max_visits},
        {RT_REG_IRQ_ENABLE, 1},
        {RT_REG_CTRL, 1u << RT_CTRL_START},
    };
    /* the pass switch only when the launch runs passes (a CSR write takes
     * an accelerator cycle: mimd launches keep their cycles) */
    const uint32_t exec = RT_MODE_GET(d->exec_mode, EXEC);
    if ((exec == RT_MODE_EXEC_STENCIL || exec == RT_MODE_EXEC_SIMD) &&
        rt_hal_csr_write(RT_REG_PASS_SWITCH, d->pass_switch) != 0)
        return -1;
    for (unsigned i = 0; i < sizeof writes / sizeof writes[0]; i++)
        if (rt_hal_csr_write(writes[i].reg, writes[i].value) != 0)
            return -1;
    if (rt_hal_wait_irq() != 0)
        return -1;
    const struct {
        uint32_t reg;
        uint32_t *dst;
    } reads[] = {
        {RT_REG_STATUS, &r->status},
        {RT_REG_ERR_STATUS, &r->err_status},
        {RT_REG_ERR_RAY, &r->err_ray},
        {RT_REG_ERR_ADDR, &r->err_addr},
        {RT_REG_ERR_UNIT, &r->err_unit},
        {RT_REG_CYCLES, &r->cycles},
        {RT_REG_RAYS, &r->rays},
        {RT_REG_ERRORS, &r->errors},
        {RT_REG_BOX_BUSY, &r->box_busy},
        {RT_REG_TRI_BUSY, &r->tri_busy},
        {RT_REG_MEM_REQS, &r->mem_reqs},
        {RT_REG_MEM_READ_BYTES, &r->mem_read_bytes},
        {RT_REG_MEM_WRITE_BYTES, &r->mem_write_bytes},
        {RT_REG_EXEC_NODE_FETCHES, &r->node_fetches},
        {RT_REG_EXEC_LEAF_VISITS, &r->leaf_visits},
        {RT_REG_EXEC_TRI_FETCHES, &r->tri_fetches},
        {RT_REG_EXEC_BOX_ISSUES, &r->box_issues},
        {RT_REG_EXEC_BOX_USEFUL, &r->box_useful},
        {RT_REG_EXEC_TRI_ISSUES, &r->tri_issues},
        {RT_REG_EXEC_TRI_USEFUL, &r->tri_useful},
        {RT_REG_EXEC_PACKETS, &r->packets},
    };
    for (unsigned i = 0; i < sizeof reads / sizeof reads[0]; i++)
        if (rt_hal_csr_read(reads[i].reg, reads[i].dst) != 0)
            return -1;
    for (uint32_t k = 0; k < RT_REG_CTR_COUNT; k++)
        if (rt_hal_csr_read(RT_REG_CTR_BASE + 4 * k, &r->ctr[k]) != 0)
            return -1;
    for (uint32_t k = 0; k < RT_REG_STENCIL_COUNT; k++)
        if (rt_hal_csr_read(RT_REG_STENCIL_BASE + 4 * k, &r->stencil[k]) != 0)
            return -1;
    for (uint32_t k = 0; k < RT_REG_SLOTS_COUNT; k++)
        if (rt_hal_csr_read(RT_REG_SLOTS_BASE + 4 * k, &r->slots[k]) != 0)
            return -1;
    if (rt_hal_csr_read(RT_REG_LANES, &r->lanes) != 0)
        return -1;
    return rt_hal_csr_write(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);
}
