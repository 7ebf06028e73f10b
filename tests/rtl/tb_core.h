// tb_core.h - drive a Verilated rt_trav_core's launch configuration from an
// rt_trav_cfg (tb_trav_core, tb_trav_latency).
#ifndef TB_CORE_H
#define TB_CORE_H

#include <cstdint>

#include "rt_trav.h"

// Slot s spills at spill_base + s * spill_stride.
template <class M>
void tb_core_configure(M &m, const rt_trav_cfg &cfg, uint32_t spill_base, uint32_t spill_stride)
{
    m.cfg_node_base_i = cfg.node_base;
    m.cfg_tri_base_i = cfg.tri_base;
    m.cfg_node_count_i = cfg.node_count;
    m.cfg_tri_count_i = cfg.tri_count;
    m.cfg_arity4_i = cfg.arity == 4;
    m.cfg_scheme_i = cfg.scheme;
    m.cfg_short_k_i = cfg.short_k;
    m.cfg_stack_onchip_i = cfg.stack_onchip;
    m.cfg_stack_capacity_i = cfg.stack_capacity;
    m.cfg_spill_base_i = spill_base;
    m.cfg_spill_stride_i = spill_stride;
    m.cfg_any_hit_i = cfg.any_hit;
    m.cfg_max_visits_i = cfg.max_visits;
}

#endif
