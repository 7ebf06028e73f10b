/*
 * rt_exec.h - the accelerator's execution schemes as bit-exact C: ray
 * packets (rt_traverse_packet) and the step scheduler of the slot array
 * (rt_sched_*): the stencil multipass and SIMD lockstep groups.
 * docs/execution-schemes.md describes them.
 *
 * mimd (rt_traverse, rt_trav.h): every slot runs its own ray.
 *
 * packet:W (Wald et al. 2001): up to W consecutive rays of a launch traverse
 * as one. One node fetch serves the packet; each child box is tested for
 * every active ray; a child is entered when any active ray hits it, with the
 * mask of the rays that hit it. Children are taken in the sign order of the
 * packet's leader (its first ray): for BVH2, slot 0 first when the leader's
 * direction sign on the node's split axis is clear; for BVH4, the node's
 * order byte for the leader's octant. That order depends on nothing that
 * changes during the traversal, so the restart trail works for packets too.
 * A deferred child is kept as (child, entry distance min over its rays,
 * mask); when it is popped, each ray whose tmax * (1 + 2^-21) is below that
 * minimum (so its own box test would now miss) leaves the mask, as do
 * rays that have their any hit. Leaves test only the active rays; each ray
 * keeps its own closest hit and tmax. Closest hits are those of mimd, bit for
 * bit (the leaf rule of rt_trav.h makes them independent of the order).
 * An any-hit ray reports a hit exactly when mimd does; which occluder it
 * reports may differ, as between mimd's schemes.
 *
 * Lanes: a box or triangle unit issue carries up to L rays of one packet, the
 * rays of one aligned group of L (rays g L .. g L + L - 1); a group with no
 * active ray is not issued. Issued lane slots = L x issues; useful = the
 * active rays carried. Under mimd each issue carries one ray.
 *
 * stencil (Purcell et al. 2002): the slots run their rays as under mimd, but
 * the slot array executes one step kind at a time. rt_traverse_steps()
 * records a ray's steps (ray set-up, node fetch with its box tests, leaf with
 * its triangle tests, pop / restart / climb); rt_sched_run() replays the
 * launch's rays on R slots, pass by pass, with the rule of the RTL core
 * (rt_step_sched.sv; docs/execution-schemes.md) but without
 * memory timing, and counts passes and enabled slots per kind. The steps of
 * each kind are the RTL's exactly; its passes depend on timing.
 *
 * simd:W (Aila and Laine 2009): the slots form groups of W lanes in lockstep;
 * each lane holds its own ray and traversal state, a group issues one step
 * kind at a time for the lanes that want it, and the others idle.
 * while-while and if-if are the pass rules of rt_sched_run; a group takes
 * W new rays when all its lanes are done, or (+persistent) each lane takes
 * the next ray as soon as its own ends. Each lane's steps are mimd's, so the
 * hits and the work are mimd's; the lockstep costs lane-passes.
 */
#ifndef RT_EXEC_H
#define RT_EXEC_H

#include <stdint.h>
#include "rt_trav.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RT_EXEC_PACKET_MAX 16u
#define RT_EXEC_LANES_MAX  16u

/* A packet stack entry: child reference, entry distance (min over the
 * entry's rays), the mask (one bit per packet ray, whole bytes); the short
 * stack's adds level, position and last flag (one byte), as under mimd. */
#define RT_EXEC_MASK_BYTES(w)        (((w) + 7u) / 8u)
#define RT_EXEC_FULL_ENTRY_BYTES(w)  (8u + RT_EXEC_MASK_BYTES(w))
#define RT_EXEC_SHORT_ENTRY_BYTES(w) (9u + RT_EXEC_MASK_BYTES(w))

/* Counters of a launch (or a packet) beside the per-ray rt_trav_counters. */
typedef struct {
    uint64_t packets;            /* packets traversed (0 under mimd) */
    uint64_t node_fetches;       /* interior node fetches (one per packet visit) */
    uint64_t leaf_visits;
    uint64_t tri_fetches;        /* triangle records fetched (one serves a packet) */
    uint64_t box_issues;         /* box unit issues, each up to box_lanes rays */
    uint64_t box_useful;         /* ray-box tests carried: useful lane slots */
    uint64_t tri_issues;
    uint64_t tri_useful;
    uint64_t restarts;           /* the packets' returns to the root */
    uint64_t push_bytes, pop_bytes, spill_bytes, fill_bytes;   /* packet stacks, masks included */
    uint64_t spill_entries, fill_entries;
    uint64_t max_depth;          /* most entries on one packet's stack (the largest) */
} rt_exec_counters;

/* Trace one packet of n (1..W) rays. W and the lanes set the issue counts and
 * the entry sizes; cfg->scheme must be FULL_STACK, SHORT_STACK or
 * RESTART_TRAIL. hit[i], ctr[i] and the returned status st[i] are ray i's;
 * per-ray counters hold the ray's share (nodes and leaves it was active in,
 * its own box and triangle tests, restarts it took part in); stack bytes are
 * the packet's, in ec. An error (a corrupt BVH) ends the packet and every
 * ray of it reports it. ec is added to, not cleared. */
void rt_traverse_packet(const rt_mem *mem, const rt_trav_cfg *cfg, uint32_t w,
                        uint32_t box_lanes, uint32_t tri_lanes,
                        const rt_ray_prep *rays, uint32_t n, rt_hit *hit,
                        rt_trav_counters *ctr, rt_trav_status *st, rt_exec_counters *ec);

/* 1 when packets can run with this traversal scheme (not PARENT_BACKTRACK,
 * whose climb would need the masks of the way down). */
int rt_exec_packet_scheme_ok(uint32_t scheme);

/* ---- stencil ---- */

typedef enum {
    RT_STEP_SETUP = 0,   /* ray set-up and its first tmax product */
    RT_STEP_NODE = 1,    /* node fetch, box tests, order, pushes */
    RT_STEP_LEAF = 2,    /* a leaf's triangle tests */
    RT_STEP_POP = 3,     /* a pop (with its fill; also the pop that finds the
                            stack empty), a restart or a climb */
    RT_STEP_KINDS = 4
} rt_step_kind;

typedef struct {
    uint8_t *kind;       /* kind[0 .. len) */
    uint32_t len, cap;   /* steps past cap are counted in len but not stored */
} rt_step_trace;

/* rt_traverse() that also records the ray's steps (a set-up step first). */
rt_trav_status rt_traverse_steps(const rt_mem *mem, const rt_trav_cfg *cfg,
                                 const rt_ray_prep *ray, rt_hit *hit,
                                 rt_trav_counters *ctr, rt_step_trace *trace);

/* ---- the step scheduler: the stencil and SIMD lockstep ---- */

/* How a group picks the kind of its next pass: rt_pkg::sched_rule_e
 * (RT_SCHED_RULE_MAJORITY: if-if and the stencil; RT_SCHED_RULE_LEAF_LAST:
 * while-while) */
typedef enum {
#define RT_SCHED_RULE_CODE(name, code, cli_name, note) RT_SCHED_RULE_##name = code,
    RT_PKG_SCHED_RULE_E(RT_SCHED_RULE_CODE)
#undef RT_SCHED_RULE_CODE
} rt_sched_rule;

/* When a group's slots take new rays: rt_pkg::sched_refill_e
 * (RT_SCHED_REFILL_GROUP: simd:W; RT_SCHED_REFILL_LANE: the stencil and
 * simd:W+persistent) */
typedef enum {
#define RT_SCHED_REFILL_CODE(name, code, cli_name, note) RT_SCHED_REFILL_##name = code,
    RT_PKG_SCHED_REFILL_E(RT_SCHED_REFILL_CODE)
#undef RT_SCHED_REFILL_CODE
} rt_sched_refill;

#define RT_SCHED_SLOTS_MAX 64u

typedef struct {
    uint32_t slots;    /* the slot array: 1 .. RT_SCHED_SLOTS_MAX */
    uint32_t group;    /* lanes per group, 1 .. slots: slots / group groups of
                          consecutive slots (the rest idle); the stencil's group
                          is the whole array, simd:W's is W */
    uint32_t rule;     /* rt_sched_rule */
    uint32_t refill;   /* rt_sched_refill */
} rt_sched_cfg;

/* The stencil: one group of every slot, the majority rule, lane refill. */
rt_sched_cfg rt_sched_stencil(uint32_t slots);
/* simd:W on `slots` slots: groups of W (a power of two), at most the largest
 * power of two the slots hold (as the RTL forms them: every group whole),
 * with the rule and the refill. */
rt_sched_cfg rt_sched_simd(uint32_t slots, uint32_t w, uint32_t rule, uint32_t refill);

typedef struct {
    uint64_t passes[RT_STEP_KINDS];     /* passes (lockstep issues) of each kind, over the groups */
    uint64_t enabled[RT_STEP_KINDS];    /* lane steps executed in them (enabled slots) */
    uint64_t occupied[RT_STEP_KINDS];   /* lanes holding a ray in those passes */
    uint64_t empty_wait;                /* lanes of the passes' groups without a ray while
                                           the launch had rays not yet taken */
    uint64_t empty_done;                /* ... when every ray had been taken */
    uint64_t slots, group;              /* the configuration's */
} rt_sched_counters;
/* The registers' order (RT_REG_STENCIL_BASE): passes, enabled and occupied
 * per kind, then empty_wait and empty_done. The lanes of a group's passes sum
 * to group x passes: enabled + (occupied - enabled: idle on divergence) +
 * empty_wait + empty_done. */

const char *rt_step_kind_name(rt_step_kind k);

/* Run the schedule of a launch of `rays` rays whose step traces are trace[i]
 * (rt_traverse_steps). The groups run in rounds: in each, every group that
 * holds a ray makes one pass: it tallies its lanes by the kind of their next
 * step (their tag), picks a kind by cfg->rule and enables exactly the lanes
 * at that kind, each of which takes that one step.
 *   RT_SCHED_RULE_MAJORITY: the kind most lanes wait for, equal counts by the
 *     lower kind (setup, node, leaf, pop);
 *   RT_SCHED_RULE_LEAF_LAST: leaf only when every lane with a ray waits for a
 *     leaf; else the majority among the other kinds.
 * After the round, rays are taken in launch order, the groups in order:
 *   RT_SCHED_REFILL_LANE: every lane whose ray ended takes the next ray;
 *   RT_SCHED_REFILL_GROUP: a group of which no lane holds a ray takes the
 *     next `group` rays (fewer at the launch's end), lane 0 first.
 * Under group refill each group's passes depend only on the rays it took,
 * W consecutive rays of the launch, so its counters are those of any timing;
 * under lane refill the rounds are an idealised timing (every pass takes the
 * same time). Adds to sc; returns 0, or -1 (nothing counted) for a
 * configuration outside the limits above. */
int rt_sched_run(const rt_step_trace *trace, uint32_t rays, const rt_sched_cfg *cfg,
                 rt_sched_counters *sc);

#ifdef __cplusplus
}
#endif

#endif
