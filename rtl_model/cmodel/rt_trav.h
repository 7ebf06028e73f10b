/*
 * rt_trav.h - BVH traversal of the accelerator as bit-exact C.
 *
 * rt_traverse() runs one ray through a BVH image (rt_bvh.h) with one of four
 * schemes and returns the hit and the per-ray counters. The RTL traversal
 * core (rtl_model/rtl/rt_trav_core.sv) performs the same node fetches, box and
 * triangle tests and stack operations, in the same order, so its hits and
 * counters equal these bit for bit. docs/traversal.md describes each scheme.
 *
 * Rules shared by every scheme:
 *   - a node fetch tests the boxes of all its children (one box test each);
 *   - distance order: children sorted by entry distance tnear (which does not
 *     depend on tmax), equal distances by slot; FULL_STACK, SHORT_STACK and
 *     RESTART_TRAIL use it. PARENT_BACKTRACK uses the sign order (the ray
 *     direction's sign on the node's split axis, BVH4: the node's order byte);
 *   - a leaf tests all its triangles against the tmax in force when the leaf
 *     starts, then keeps the best of them: closest hit = smallest t, equal t
 *     (-0 == +0) broken by the lower primitive index; any hit stops after the
 *     first leaf that holds a hit;
 *   - a deferred child (on a stack, or re-found on a restart) is skipped when
 *     its entry distance exceeds tmax * (1 + 2^-21), exactly when the box test
 *     with the current tmax would now miss.
 */
#ifndef RT_TRAV_H
#define RT_TRAV_H

#include <stddef.h>
#include <stdint.h>
#include "rt_bvh.h"
#include "rt_isect.h"
#include "rt_pkg_codes.h"   /* written from rt_pkg.sv at build time */

#ifdef __cplusplus
extern "C" {
#endif

/* The traversal schemes: rt_pkg::trav_scheme_e (RT_TRAV_FULL_STACK, ...) */
typedef enum {
#define RT_TRAV_SCHEME_CODE(name, code, cli_name, note) RT_TRAV_##name = code,
    RT_PKG_TRAV_SCHEME_E(RT_TRAV_SCHEME_CODE)
#undef RT_TRAV_SCHEME_CODE
} rt_trav_scheme;
#define RT_TRAV_SCHEMES RT_PKG_TRAV_SCHEME_E_COUNT

#define RT_TRAV_SHORT_STACK_MAX 8u

/* Result status of one ray; the RTL reports the same codes. */
typedef enum {
    RT_TRAV_OK = 0,
    RT_TRAV_ERR_MEM = 1,          /* a fetch or spill outside device memory */
    RT_TRAV_ERR_NODE = 2,         /* child count 0 or above the arity */
    RT_TRAV_ERR_NODE_INDEX = 3,   /* interior child index >= node_count */
    RT_TRAV_ERR_TRI_INDEX = 4,    /* leaf range past tri_count */
    RT_TRAV_ERR_DEPTH = 5,        /* deeper than RT_BVH_MAX_DEPTH levels */
    RT_TRAV_ERR_STACK = 6,        /* full stack past its spill capacity */
    RT_TRAV_ERR_PARENT = 7,       /* a node is not a child of its parent */
    RT_TRAV_ERR_VISITS = 8        /* more node and leaf visits than max_visits */
} rt_trav_status;

/* Stack entry sizes used by the byte counters. */
#define RT_TRAV_FULL_ENTRY_BYTES  8u   /* child reference, tnear */
#define RT_TRAV_SHORT_ENTRY_BYTES 9u   /* + level, slot position, last flag */

/* Device memory as the accelerator sees it: bytes [0, size). */
typedef struct {
    const uint8_t *base;
    uint64_t size;
} rt_mem;

/* What a launch tells the traversal: the BVH and the scheme. */
typedef struct {
    uint32_t node_base;       /* device address of node 0 (the root) */
    uint32_t tri_base;        /* device address of triangle record 0 */
    uint32_t node_count;
    uint32_t tri_count;
    uint32_t arity;           /* 2 or 4 */
    uint32_t scheme;          /* rt_trav_scheme */
    uint32_t short_k;         /* SHORT_STACK entries, 1..8 */
    uint32_t stack_onchip;    /* FULL_STACK entries kept on chip */
    uint32_t stack_capacity;  /* FULL_STACK entries in all (on chip + spill) */
    uint32_t any_hit;         /* 1: shadow ray, stop at the first hit */
    uint32_t max_visits;      /* node + leaf visits before RT_TRAV_ERR_VISITS */
} rt_trav_cfg;

typedef struct {
    uint32_t hit;
    uint32_t prim;            /* primitive index, 0xffffffff when no hit */
    rt_f32 t, u, v;
} rt_hit;

/* A ray's counters: the fields of rt_pkg::trav_ctr_t (nodes, leaves,
 * box_tests, tri_tests, restarts, max_depth, push_bytes, pop_bytes,
 * spill_bytes, fill_bytes), least significant first, each a uint32_t. */
typedef struct {
#define RT_TRAV_COUNTER_FIELD(field, lsb, bits, note) uint32_t field;
    RT_PKG_TRAV_CTR_T(RT_TRAV_COUNTER_FIELD)
#undef RT_TRAV_COUNTER_FIELD
    uint32_t fault_addr;      /* not a counter: the address of an access outside
                                 device memory (status RT_TRAV_ERR_MEM) */
} rt_trav_counters;

#define RT_TRAV_COUNTER_FIELDS ((int)(RT_PKG_TRAV_CTR_T_BITS / 32u))
/* The counters as an array of RT_TRAV_COUNTER_FIELDS uint32_t, nodes first
 * (the order of the CSR block's RT_REG_CTR_BASE and of rt_pkg::trav_ctr_t):
 * the index of counter FIELD */
#define RT_TRAV_CTR_INDEX(field) (offsetof(rt_trav_counters, field) / sizeof(uint32_t))

/* Defaults for a launch over a BVH image whose header is at hdr. */
void rt_trav_cfg_from_header(rt_trav_cfg *cfg, const rt_bvh_header *hdr, uint32_t image_addr);

rt_trav_status rt_traverse(const rt_mem *mem, const rt_trav_cfg *cfg,
                           const rt_ray_prep *ray, rt_hit *hit,
                           rt_trav_counters *ctr);

/* Closest (or any) hit by testing every triangle record in order: the
 * reference the schemes are checked against. */
void rt_brute_force(const rt_mem *mem, const rt_trav_cfg *cfg,
                    const rt_ray_prep *ray, rt_hit *hit);

const char *rt_trav_status_name(rt_trav_status s);
const char *rt_trav_scheme_name(rt_trav_scheme s);
/* The bits of on-chip traversal state a ray slot holds under scheme s
 * (rtsim compare's state_bits; short_k entries for SHORT_STACK) */
uint32_t rt_trav_state_bits(rt_trav_scheme s, uint32_t short_k);

#ifdef __cplusplus
}
#endif

#endif
