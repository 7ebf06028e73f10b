/*
 * rt_exec.c - ray packets and the stencil schedule (rt_exec.h).
 *
 * The packet traversal is written as the steps of a packet slot: a node fetch
 * with one box issue per child and lane group, a decision (the children in
 * the leader's sign order, with their masks), pushes, a leaf with one
 * triangle issue per triangle and lane group, a pop with its mask update, a
 * restart. Its counters are incremented at those steps.
 */
#include "rt_exec.h"
#include "rt_trav_node.h"

#define MAX_STACK 512u    /* as rt_trav.c: the C model's bound on full-stack entries */

typedef struct {
    uint32_t count, meta;
    uint32_t ref[4];
    uint32_t mask[4];     /* rays that hit child slot k */
    rt_f32 tmin_k[4];     /* min entry distance over them */
    uint8_t order[4];     /* slot visited j-th */
} pnode_t;

typedef struct {
    uint32_t ref, mask;
    rt_f32 tnear;
    uint8_t level, pos, last;
} pentry_t;

typedef struct {
    const rt_mem *mem;
    const rt_trav_cfg *cfg;
    uint32_t w, n, lanes_box, lanes_tri;
    rt_ray_prep ray[RT_EXEC_PACKET_MAX];
    rt_f32 tmax_s[RT_EXEC_PACKET_MAX];
    int box_fast[RT_EXEC_PACKET_MAX], tri_fast[RT_EXEC_PACKET_MAX];
    rt_hit *best;
    rt_trav_counters *ctr;
    rt_exec_counters *ec;
    uint32_t all;         /* the packet's rays */
    uint32_t done;        /* rays with their any hit */
    uint32_t visits;
    uint32_t depth_max;
} packet_t;

static uint32_t popcount(uint32_t x)
{
    uint32_t c = 0;
    for (; x; x &= x - 1)
        c++;
    return c;
}

/* Issues of one operation for the rays of mask: one per aligned group of
 * `lanes` rays that holds an active one. */
static uint32_t issues(uint32_t mask, uint32_t lanes, uint32_t w)
{
    const uint32_t group = lanes >= 32 ? 0xffffffffu : (1u << lanes) - 1u;
    uint32_t k = 0;
    for (uint32_t g = 0; g < w; g += lanes)
        if (mask >> g & group)
            k++;
    return k;
}

static rt_trav_status count_visit(packet_t *p)
{
    p->visits++;
    return p->visits > p->cfg->max_visits ? RT_TRAV_ERR_VISITS : RT_TRAV_OK;
}

static int mem_ok(packet_t *p, uint32_t addr, uint32_t bytes)
{
    if ((uint64_t)addr + bytes <= p->mem->size)
        return 1;
    for (uint32_t r = 0; r < p->n; r++)
        p->ctr[r].fault_addr = addr;
    return 0;
}

/* Fetch node idx for the rays of mask m: checks, the leader's sign order,
 * the box tests of every child for every active ray. */
static rt_trav_status fetch_node(packet_t *p, uint32_t idx, uint32_t m, pnode_t *nd)
{
    const rt_trav_cfg *c = p->cfg;
    const uint32_t arity = c->arity, nb = RT_BVH_NODE_BYTES(arity);
    const uint32_t addr = c->node_base + idx * nb;
    rt_trav_status st = count_visit(p);
    if (st != RT_TRAV_OK)
        return st;
    if (!mem_ok(p, addr, nb))
        return RT_TRAV_ERR_MEM;
    p->ec->node_fetches++;
    const uint8_t *b = p->mem->base + addr;
    if ((st = rt_node_decode(c, b, &nd->meta, &nd->count, nd->ref)) != RT_TRAV_OK)
        return st;
    const uint32_t count = nd->count;
    /* the leader's sign order */
    if (!rt_node_sign_order(arity, p->ray[0].inv_dir, b, nd->meta, count, nd->order))
        return RT_TRAV_ERR_NODE;
    for (uint32_t k = 0; k < count; k++) {
        nd->mask[k] = 0;
        nd->tmin_k[k] = 0x7f800000u;   /* +inf until a ray hits */
    }
    for (uint32_t r = 0; r < p->n; r++) {
        if (!(m >> r & 1u))
            continue;
        uint8_t hit[4];
        rt_f32 tnear[4];
        rt_box_test_stored(&p->ray[r], p->box_fast[r], b + RT_BVH_BOX_OFF(arity, 0), count, hit,
                           tnear);
        p->ctr[r].nodes++;
        p->ctr[r].box_tests += count;
        for (uint32_t k = 0; k < count; k++)
            if (hit[k]) {
                nd->mask[k] |= 1u << r;
                if (rt_fp_lt(tnear[k], nd->tmin_k[k]))
                    nd->tmin_k[k] = tnear[k];
            }
    }
    p->ec->box_issues += (uint64_t)count * issues(m, p->lanes_box, p->w);
    p->ec->box_useful += (uint64_t)count * popcount(m);
    return RT_TRAV_OK;
}

/* A leaf for the rays of mask m: each triangle record fetched once and
 * tested for every active ray against the tmax in force at the leaf start. */
static rt_trav_status do_leaf(packet_t *p, uint32_t ref, uint32_t m)
{
    const rt_trav_cfg *c = p->cfg;
    rt_trav_status st = count_visit(p);
    if (st != RT_TRAV_OK)
        return st;
    p->ec->leaf_visits++;
    rt_hit leaf_best[RT_EXEC_PACKET_MAX];
    for (uint32_t r = 0; r < p->n; r++)
        if (m >> r & 1u) {
            p->ctr[r].leaves++;
            leaf_best[r] = p->best[r];
        }
    uint32_t found = 0;
    const uint32_t first = rt_bvh_ref_first(ref), count = rt_bvh_ref_count(ref);
    const uint32_t per_tri = issues(m, p->lanes_tri, p->w), active = popcount(m);
    for (uint32_t i = 0; i < count; i++) {
        uint32_t addr = c->tri_base + (first + i) * RT_BVH_TRI_BYTES;
        if (!mem_ok(p, addr, RT_BVH_TRI_BYTES))
            return RT_TRAV_ERR_MEM;
        p->ec->tri_fetches++;
        p->ec->tri_issues += per_tri;
        p->ec->tri_useful += active;
        const uint8_t *rec = p->mem->base + addr;
        const uint32_t prim = rt_le32(rec + 36u);
        for (uint32_t r = 0; r < p->n; r++) {
            if (!(m >> r & 1u))
                continue;
            rt_tri_result res;
            rt_tri_test_stored(&p->ray[r], p->tri_fast[r], rec, &res);
            p->ctr[r].tri_tests++;
            if (res.hit && rt_hit_better(res.t, prim, leaf_best[r].t, leaf_best[r].prim)) {
                leaf_best[r] = (rt_hit){1, prim, res.t, res.u, res.v};
                found |= 1u << r;
            }
        }
    }
    for (uint32_t r = 0; r < p->n; r++)
        if (found >> r & 1u) {
            p->best[r] = leaf_best[r];
            p->ray[r].tmax = leaf_best[r].t;
            p->tmax_s[r] = rt_fp_mul(leaf_best[r].t, RT_BOX_ROBUST_SCALE);
        }
    if (c->any_hit)
        p->done |= found;
    return RT_TRAV_OK;
}

/* The rays of a deferred entry that still need it: not done, and the entry
 * distance (a lower bound of each ray's own) within the ray's widened tmax. */
static uint32_t live_mask(const packet_t *p, uint32_t mask, rt_f32 tnear)
{
    mask &= ~p->done;
    for (uint32_t r = 0; r < p->n; r++)
        if ((mask >> r & 1u) && !rt_fp_le(tnear, p->tmax_s[r]))
            mask &= ~(1u << r);
    return mask;
}

static void note_depth(packet_t *p, uint32_t depth)
{
    if (depth > p->depth_max)
        p->depth_max = depth;
}

/* ---- full stack ---- */

typedef struct {
    pentry_t e[MAX_STACK];
    uint32_t depth, window;   /* entries in all, entries on chip */
} pstack_t;

static rt_trav_status full_push(packet_t *p, pstack_t *s, uint32_t ref, uint32_t mask, rt_f32 tnear)
{
    const rt_trav_cfg *c = p->cfg;
    const uint32_t eb = RT_EXEC_FULL_ENTRY_BYTES(p->w);
    if (s->depth >= c->stack_capacity || s->depth >= MAX_STACK)
        return RT_TRAV_ERR_STACK;
    if (s->window == c->stack_onchip) {
        /* the oldest on-chip entry goes to device memory */
        p->ec->spill_bytes += eb;
        p->ec->spill_entries++;
        s->window--;
    }
    s->e[s->depth++] = (pentry_t){ref, mask, tnear, 0, 0, 0};
    s->window++;
    p->ec->push_bytes += eb;
    note_depth(p, s->depth);
    return RT_TRAV_OK;
}

static pentry_t full_pop(packet_t *p, pstack_t *s)
{
    const uint32_t eb = RT_EXEC_FULL_ENTRY_BYTES(p->w);
    if (s->window == 0) {
        p->ec->fill_bytes += eb;
        p->ec->fill_entries++;
        s->window++;
    }
    s->window--;
    p->ec->pop_bytes += eb;
    return s->e[--s->depth];
}

/* The first child at or after order position `from` that an active ray hit:
 * its reference, mask and position (*mask 0: none). */
static void first_child(const pnode_t *nd, uint32_t from, uint32_t *ref, uint32_t *mask,
                        uint32_t *pos)
{
    *mask = 0;
    for (uint32_t j = from; j < nd->count; j++) {
        uint32_t k = nd->order[j];
        if (nd->mask[k]) {
            *ref = nd->ref[k];
            *mask = nd->mask[k];
            *pos = j;
            return;
        }
    }
}

static rt_trav_status packet_full_stack(packet_t *p)
{
    pstack_t s;
    pnode_t nd;
    rt_trav_status st;
    s.depth = 0;
    s.window = 0;
    if ((st = fetch_node(p, 0, p->all, &nd)) != RT_TRAV_OK)
        return st;
    for (;;) {
        uint32_t next = 0, next_mask = 0, q = 0;
        first_child(&nd, 0, &next, &next_mask, &q);
        if (next_mask)
            for (uint32_t j = nd.count - 1; j > q; j--) {
                uint32_t k = nd.order[j];
                if (nd.mask[k] && (st = full_push(p, &s, nd.ref[k], nd.mask[k], nd.tmin_k[k])) != RT_TRAV_OK)
                    return st;
            }
        for (;;) {
            if (!next_mask) {
                if (s.depth == 0)
                    return RT_TRAV_OK;
                pentry_t e = full_pop(p, &s);
                next = e.ref;
                next_mask = live_mask(p, e.mask, e.tnear);
                if (!next_mask)
                    continue;
            }
            const uint32_t m = next_mask;
            next_mask = 0;
            if (rt_bvh_ref_is_leaf(next)) {
                if ((st = do_leaf(p, next, m)) != RT_TRAV_OK)
                    return st;
                if ((p->done & p->all) == p->all)
                    return RT_TRAV_OK;
                continue;
            }
            if ((st = fetch_node(p, rt_bvh_ref_node(next), m, &nd)) != RT_TRAV_OK)
                return st;
            break;
        }
    }
}

/* ---- short stack (k entries) and restart trail (k = 0) ---- */

typedef struct {
    rt_trail tr;
    pentry_t ring[RT_TRAV_SHORT_STACK_MAX];
    uint32_t top, used;
} ptrail_t;

static rt_trav_status packet_trail(packet_t *p, uint32_t k)
{
    const uint32_t eb = RT_EXEC_SHORT_ENTRY_BYTES(p->w);
    ptrail_t tr = {0};
    pnode_t nd;
    rt_trav_status st;
    uint32_t level = 0, idx = 0, m = p->all;   /* the node to fetch, its level, its rays */

    for (;;) {
        if (level >= RT_BVH_MAX_DEPTH)
            return RT_TRAV_ERR_DEPTH;
        if ((st = fetch_node(p, idx, m, &nd)) != RT_TRAV_OK)
            return st;
        uint32_t ref = 0, cm = 0, q = nd.count;
        first_child(&nd, tr.tr.pos[level], &ref, &cm, &q);
        int pop_level;
        if (!cm) {
            pop_level = (int)level - 1;
        } else {
            if (q != tr.tr.pos[level])
                rt_trail_clear_below(&tr.tr, level);
            tr.tr.pos[level] = (uint8_t)q;
            uint32_t lastp = q;
            for (uint32_t j = q + 1; j < nd.count; j++)
                if (nd.mask[nd.order[j]])
                    lastp = j;
            tr.tr.last[level] = (uint8_t)(lastp == q);
            if (k > 0)
                for (uint32_t j = nd.count - 1; j > q; j--) {
                    uint32_t s = nd.order[j];
                    if (!nd.mask[s])
                        continue;
                    tr.ring[tr.top] = (pentry_t){nd.ref[s], nd.mask[s], nd.tmin_k[s], (uint8_t)level,
                                                 (uint8_t)j, (uint8_t)(j == lastp)};
                    tr.top = tr.top + 1 == k ? 0 : tr.top + 1;
                    if (tr.used < k)
                        tr.used++;   /* else the oldest entry is overwritten */
                    p->ec->push_bytes += eb;
                    note_depth(p, tr.used);
                }
            if (!rt_bvh_ref_is_leaf(ref)) {
                idx = rt_bvh_ref_node(ref);
                m = cm;
                level++;
                continue;
            }
            if ((st = do_leaf(p, ref, cm)) != RT_TRAV_OK)
                return st;
            if ((p->done & p->all) == p->all)
                return RT_TRAV_OK;
            pop_level = (int)level;
        }

        /* below pop_level all is done, and so is the child taken at pop_level */
        for (;;) {
            if (tr.used > 0) {
                tr.top = (tr.top == 0 ? k : tr.top) - 1;
                tr.used--;
                pentry_t e = tr.ring[tr.top];
                p->ec->pop_bytes += eb;
                tr.tr.pos[e.level] = e.pos;
                tr.tr.last[e.level] = e.last;
                rt_trail_clear_below(&tr.tr, e.level);
                uint32_t em = live_mask(p, e.mask, e.tnear);
                if (!em) {
                    pop_level = e.level;
                    continue;
                }
                if (!rt_bvh_ref_is_leaf(e.ref)) {
                    idx = rt_bvh_ref_node(e.ref);
                    m = em;
                    level = e.level + 1u;
                    break;
                }
                if ((st = do_leaf(p, e.ref, em)) != RT_TRAV_OK)
                    return st;
                if ((p->done & p->all) == p->all)
                    return RT_TRAV_OK;
                pop_level = e.level;
                continue;
            }
            /* ring empty: the deepest level with a child left, from the root */
            if (!rt_trail_restart(&tr.tr, pop_level))
                return RT_TRAV_OK;
            p->ec->restarts++;
            m = p->all & ~p->done;
            for (uint32_t r = 0; r < p->n; r++)
                if (m >> r & 1u)
                    p->ctr[r].restarts++;
            idx = 0;
            level = 0;
            break;
        }
    }
}

int rt_exec_packet_scheme_ok(uint32_t scheme)
{
    return scheme == RT_TRAV_FULL_STACK || scheme == RT_TRAV_SHORT_STACK ||
           scheme == RT_TRAV_RESTART_TRAIL;
}

void rt_traverse_packet(const rt_mem *mem, const rt_trav_cfg *cfg, uint32_t w,
                        uint32_t box_lanes, uint32_t tri_lanes,
                        const rt_ray_prep *rays, uint32_t n, rt_hit *hit,
                        rt_trav_counters *ctr, rt_trav_status *status, rt_exec_counters *ec)
{
    packet_t p;
    p.mem = mem;
    p.cfg = cfg;
    p.w = w;
    p.n = n;
    p.lanes_box = box_lanes ? box_lanes : 1;
    p.lanes_tri = tri_lanes ? tri_lanes : 1;
    p.best = hit;
    p.ctr = ctr;
    p.ec = ec;
    p.all = n >= 32 ? 0xffffffffu : (1u << n) - 1u;
    p.done = 0;
    p.visits = 0;
    p.depth_max = 0;
    for (uint32_t r = 0; r < n; r++) {
        p.ray[r] = rays[r];
        p.tmax_s[r] = rt_fp_mul(rays[r].tmax, RT_BOX_ROBUST_SCALE);
        p.box_fast[r] = rt_box_ray_fast(&rays[r]);
        p.tri_fast[r] = rt_tri_ray_fast(&rays[r]);
        hit[r] = (rt_hit){0, 0xffffffffu, rays[r].tmax, 0, 0};
        ctr[r] = (rt_trav_counters){0};
    }
    ec->packets++;

    rt_trav_status st;
    if (n == 0 || n > w || w > RT_EXEC_PACKET_MAX)
        st = RT_TRAV_ERR_NODE;   /* not a launch the hardware can form */
    else if (cfg->arity != 2 && cfg->arity != 4)
        st = RT_TRAV_ERR_NODE;
    else if (cfg->node_count == 0)
        st = RT_TRAV_ERR_NODE_INDEX;
    else if (cfg->scheme == RT_TRAV_FULL_STACK)
        st = cfg->stack_onchip == 0 ? RT_TRAV_ERR_STACK : packet_full_stack(&p);
    else if (cfg->scheme == RT_TRAV_SHORT_STACK)
        st = cfg->short_k == 0 || cfg->short_k > RT_TRAV_SHORT_STACK_MAX
                 ? RT_TRAV_ERR_STACK : packet_trail(&p, cfg->short_k);
    else if (cfg->scheme == RT_TRAV_RESTART_TRAIL)
        st = packet_trail(&p, 0);
    else
        st = RT_TRAV_ERR_NODE;   /* PARENT_BACKTRACK: refused by the launch */
    if (p.depth_max > ec->max_depth)
        ec->max_depth = p.depth_max;
    for (uint32_t r = 0; r < n; r++) {
        status[r] = st;
        if (st != RT_TRAV_OK)
            hit[r] = (rt_hit){0, 0xffffffffu, rays[r].tmax, 0, 0};
    }
}

/* ---- stencil ---- */

const char *rt_step_kind_name(rt_step_kind k)
{
    static const char *const names[RT_STEP_KINDS] = {"setup", "node", "leaf", "pop"};
    return (unsigned)k < RT_STEP_KINDS ? names[k] : "unknown";
}

rt_sched_cfg rt_sched_stencil(uint32_t slots)
{
    return (rt_sched_cfg){slots, slots, RT_SCHED_RULE_MAJORITY, RT_SCHED_REFILL_LANE};
}

rt_sched_cfg rt_sched_simd(uint32_t slots, uint32_t w, uint32_t rule, uint32_t refill)
{
    while (w > slots && w > 1)
        w >>= 1;
    return (rt_sched_cfg){slots, w, rule, refill};
}

/* The kind a group's pass runs, from the tally of its lanes' tags. */
static uint32_t sched_pick(const uint32_t wait[RT_STEP_KINDS], uint32_t occupied, uint32_t rule)
{
    const int leaf_last = rule == RT_SCHED_RULE_LEAF_LAST;
    if (leaf_last && wait[RT_STEP_LEAF] == occupied)
        return RT_STEP_LEAF;
    uint32_t kind = RT_STEP_SETUP;   /* the first kind, not a leaf */
    for (uint32_t k = kind + 1; k < RT_STEP_KINDS; k++)
        if (!(leaf_last && k == RT_STEP_LEAF) && wait[k] > wait[kind])
            kind = k;
    return kind;
}

int rt_sched_run(const rt_step_trace *trace, uint32_t rays, const rt_sched_cfg *cfg,
                 rt_sched_counters *sc)
{
    enum { NONE = 0xffffffffu };
    const uint32_t slots = cfg->slots, w = cfg->group;
    if (slots == 0 || slots > RT_SCHED_SLOTS_MAX || w == 0 || w > slots ||
        (cfg->rule != RT_SCHED_RULE_MAJORITY && cfg->rule != RT_SCHED_RULE_LEAF_LAST) ||
        (cfg->refill != RT_SCHED_REFILL_LANE && cfg->refill != RT_SCHED_REFILL_GROUP))
        return -1;
    const uint32_t groups = slots / w;
    uint32_t ray[RT_SCHED_SLOTS_MAX], pos[RT_SCHED_SLOTS_MAX];
    for (uint32_t s = 0; s < slots; s++)
        ray[s] = NONE;
    sc->slots = slots;
    sc->group = w;
    uint32_t next = 0;
    for (;;) {
        /* rays into the free lanes, launch order, lowest group and lane first */
        for (uint32_t g = 0; g < groups; g++) {
            uint32_t *r = ray + g * w, *p = pos + g * w, held = 0;
            for (uint32_t l = 0; l < w; l++)
                held += r[l] != NONE;
            if (cfg->refill == RT_SCHED_REFILL_GROUP && held > 0)
                continue;
            for (uint32_t l = 0; l < w && next < rays; l++)
                if (r[l] == NONE) {
                    r[l] = next++;
                    p[l] = 0;
                }
        }
        /* a round: one pass of every group that holds a ray */
        int ran = 0;
        for (uint32_t g = 0; g < groups; g++) {
            uint32_t *r = ray + g * w, *p = pos + g * w;
            uint32_t wait[RT_STEP_KINDS] = {0}, occupied = 0, tag[RT_SCHED_SLOTS_MAX];
            for (uint32_t l = 0; l < w; l++)
                if (r[l] != NONE) {
                    const rt_step_trace *t = &trace[r[l]];
                    tag[l] = p[l] < t->cap ? t->kind[p[l]] : RT_STEP_POP;
                    wait[tag[l]]++;
                    occupied++;
                }
            if (occupied == 0)
                continue;
            ran = 1;
            const uint32_t kind = sched_pick(wait, occupied, cfg->rule);
            sc->passes[kind]++;
            sc->enabled[kind] += wait[kind];
            sc->occupied[kind] += occupied;
            if (next < rays)
                sc->empty_wait += w - occupied;
            else
                sc->empty_done += w - occupied;
            /* the enabled lanes take one step; a lane whose ray ends is free */
            for (uint32_t l = 0; l < w; l++)
                if (r[l] != NONE && tag[l] == kind && ++p[l] == trace[r[l]].len)
                    r[l] = NONE;
        }
        if (!ran)
            return 0;
    }
}
