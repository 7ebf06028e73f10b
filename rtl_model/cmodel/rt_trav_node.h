/*
 * rt_trav_node.h - the steps every traversal engine of the C model shares
 * (rt_trav.c: one ray; rt_exec.c: a packet): decoding and checking a
 * fetched node, the sign order of a ray, and the order of two hits.
 * Internal to the C model: static inline, so each engine keeps its inner
 * loop in one translation unit.
 */
#ifndef RT_TRAV_NODE_H
#define RT_TRAV_NODE_H

#include "rt_trav.h"

/* The node's meta word, child count and references, checked: count 1 ..
 * arity, interior children below node_count, leaf ranges within tri_count. */
static inline rt_trav_status rt_node_decode(const rt_trav_cfg *c, const uint8_t *p,
                                            uint32_t *meta, uint32_t *count, uint32_t ref[4])
{
    const uint32_t arity = c->arity;
    *meta = rt_le32(p + RT_BVH_META_OFF(arity));
    *count = RT_BVH_META_COUNT(*meta);
    if (*count == 0 || *count > arity)
        return RT_TRAV_ERR_NODE;
    for (uint32_t k = 0; k < *count; k++) {
        uint32_t r = rt_le32(p + RT_BVH_REF_OFF(arity, k));
        ref[k] = r;
        if (!rt_bvh_ref_is_leaf(r) && rt_bvh_ref_node(r) >= c->node_count)
            return RT_TRAV_ERR_NODE_INDEX;
        if (rt_bvh_ref_is_leaf(r) && (uint64_t)rt_bvh_ref_first(r) + rt_bvh_ref_count(r) > c->tri_count)
            return RT_TRAV_ERR_TRI_INDEX;
    }
    return RT_TRAV_OK;
}

/* The sign order of the ray with inverse direction inv_dir at node p: BVH2,
 * slot 0 first when the sign on the split axis is clear; BVH4, the node's
 * order byte for the ray's octant. 0 when the split axis is 3 or the order
 * byte is not a permutation. */
static inline int rt_node_sign_order(uint32_t arity, const uint32_t inv_dir[3], const uint8_t *p,
                                     uint32_t meta, uint32_t count, uint8_t order[4])
{
    if (arity == 2) {
        uint32_t axis = RT_BVH_META_AXIS(meta);
        if (axis == 3)
            return 0;
        uint32_t first = count == 2 ? inv_dir[axis] >> 31 : 0;
        order[0] = (uint8_t)first;
        order[1] = (uint8_t)(first ^ 1u);
        return 1;
    }
    uint32_t oct = (inv_dir[0] >> 31) | (inv_dir[1] >> 31) << 1 | (inv_dir[2] >> 31) << 2;
    uint32_t byte = p[RT_BVH4_ORDER_OFF + oct], seen = 0;
    for (uint32_t j = 0; j < count; j++) {
        order[j] = (uint8_t)((byte >> (2 * j)) & 3u);
        seen |= 1u << order[j];
    }
    return seen == (1u << count) - 1u;
}

/* (t, prim) before (bt, bprim): nearer, or as near with a lower index. */
static inline int rt_hit_better(rt_f32 t, uint32_t prim, rt_f32 bt, uint32_t bprim)
{
    return rt_fp_lt(t, bt) || (rt_fp_eq(t, bt) && prim < bprim);
}

/* The restart trail (docs/traversal.md): the position taken at each level
 * and its last bit. */
typedef struct {
    uint8_t pos[RT_BVH_MAX_DEPTH], last[RT_BVH_MAX_DEPTH];
} rt_trail;

static inline void rt_trail_clear_below(rt_trail *tr, uint32_t level)
{
    for (uint32_t l = level + 1; l < RT_BVH_MAX_DEPTH; l++) {
        tr->pos[l] = 0;
        tr->last[l] = 0;
    }
}

/* Everything below pop_level is finished: advance the deepest level at or
 * above it that has a child left and clear the deeper ones. 0 when there is
 * none (the traversal is done), else 1: restart from the root. */
static inline int rt_trail_restart(rt_trail *tr, int pop_level)
{
    int l = pop_level;
    while (l >= 0 && tr->last[l])
        l--;
    if (l < 0)
        return 0;
    tr->pos[l]++;
    tr->last[l] = 0;
    rt_trail_clear_below(tr, (uint32_t)l);
    return 1;
}

#endif
