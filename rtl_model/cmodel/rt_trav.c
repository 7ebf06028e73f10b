/*
 * rt_trav.c - the four traversal schemes of the accelerator, bit-exact.
 *
 * Each step here is a step of the RTL slot's state machine
 * (rtl_model/rtl/rt_trav_core.sv): a node fetch with the box tests of its
 * children, a leaf with its triangle tests, a push, a pop, a restart. The
 * counters are incremented at the same steps, so they match the RTL's.
 */
#include "rt_trav.h"
#include "rt_exec.h"
#include "rt_trav_node.h"

#define MAX_STACK 512u    /* the C model's own bound on FULL_STACK entries */

typedef struct {
    uint32_t count, parent, meta;
    uint32_t ref[4];
    uint8_t hit[4];
    rt_f32 tnear[4];
    uint8_t order[4];     /* slot visited j-th */
} node_t;

typedef struct {
    uint32_t ref;
    rt_f32 tnear;
    uint8_t level, pos, last;
} entry_t;

typedef struct {
    const rt_mem *mem;
    const rt_trav_cfg *cfg;
    rt_ray_prep ray;      /* ray.tmax is the current closest distance */
    rt_f32 tmax_s;        /* ray.tmax * RT_BOX_ROBUST_SCALE */
    int box_fast, tri_fast;   /* rt_box_ray_fast(), rt_tri_ray_fast() of the ray at
                                 the start; still right when tmax becomes a hit's t,
                                 which is never a NaN or a denormal */
    rt_hit best;
    rt_trav_counters *ctr;
    uint32_t visits;
    int done;             /* any hit found */
    rt_step_trace *trace; /* the steps, for the stencil schedule; NULL: not kept */
} trav_t;

static void step(trav_t *t, rt_step_kind k)
{
    rt_step_trace *tr = t->trace;
    if (!tr)
        return;
    if (tr->len < tr->cap)
        tr->kind[tr->len] = (uint8_t)k;
    tr->len++;
}

static int mem_ok(const trav_t *t, uint32_t addr, uint32_t bytes)
{
    if ((uint64_t)addr + bytes <= t->mem->size)
        return 1;
    t->ctr->fault_addr = addr;
    return 0;
}

static uint32_t rd(const trav_t *t, uint32_t addr)
{
    return rt_le32(t->mem->base + addr);
}

static rt_trav_status count_visit(trav_t *t)
{
    t->visits++;
    return t->visits > t->cfg->max_visits ? RT_TRAV_ERR_VISITS : RT_TRAV_OK;
}

static void sort_by_distance(node_t *n)
{
    if (n->count == 2) {
        /* the rank rule below for two children, without a branch */
        uint32_t second_first = (uint32_t)rt_fp_lt(n->tnear[1], n->tnear[0]);
        n->order[0] = (uint8_t)second_first;
        n->order[1] = (uint8_t)(second_first ^ 1u);
        return;
    }
    /* rank = number of children that come first: nearer, or as near and in
     * a lower slot. tnear is never NaN (docs/traversal.md). */
    for (uint32_t i = 0; i < n->count; i++) {
        uint32_t rank = 0;
        for (uint32_t j = 0; j < n->count; j++) {
            if (j == i)
                continue;
            if (rt_fp_lt(n->tnear[j], n->tnear[i]) ||
                (j < i && rt_fp_eq(n->tnear[j], n->tnear[i])))
                rank++;
        }
        n->order[rank] = (uint8_t)i;
    }
}

/* Fetch node idx (already known to be < node_count), check it and test the
 * boxes of its children against the current tmax. */
static rt_trav_status fetch_node(trav_t *t, uint32_t idx, node_t *n, int sign_order)
{
    const rt_trav_cfg *c = t->cfg;
    const uint32_t arity = c->arity;
    uint32_t nb = RT_BVH_NODE_BYTES(arity);
    uint32_t addr = c->node_base + idx * nb;
    step(t, RT_STEP_NODE);
    rt_trav_status st = count_visit(t);
    if (st != RT_TRAV_OK)
        return st;
    if (!mem_ok(t, addr, nb))
        return RT_TRAV_ERR_MEM;
    t->ctr->nodes++;
    const uint8_t *p = t->mem->base + addr;
    n->parent = rt_le32(p + RT_BVH_PARENT_OFF(arity));
    if ((st = rt_node_decode(c, p, &n->meta, &n->count, n->ref)) != RT_TRAV_OK)
        return st;
    if (sign_order && !rt_node_sign_order(arity, t->ray.inv_dir, p, n->meta, n->count, n->order))
        return RT_TRAV_ERR_NODE;
    const uint32_t count = n->count;
    /* the children's boxes are consecutive from byte 0 (RT_BVH_BOX_OFF) */
    rt_box_test_stored(&t->ray, t->box_fast, p + RT_BVH_BOX_OFF(arity, 0), count, n->hit, n->tnear);
    t->ctr->box_tests += count;
    if (!sign_order)
        sort_by_distance(n);
    return RT_TRAV_OK;
}

/* Test every triangle of a leaf against the tmax in force at its start. */
static rt_trav_status do_leaf(trav_t *t, uint32_t ref)
{
    const rt_trav_cfg *c = t->cfg;
    step(t, RT_STEP_LEAF);
    rt_trav_status st = count_visit(t);
    if (st != RT_TRAV_OK)
        return st;
    t->ctr->leaves++;
    rt_hit leaf_best = t->best;
    int found = 0;
    uint32_t first = rt_bvh_ref_first(ref), count = rt_bvh_ref_count(ref);
    for (uint32_t i = 0; i < count; i++) {
        uint32_t addr = c->tri_base + (first + i) * RT_BVH_TRI_BYTES;
        if (!mem_ok(t, addr, RT_BVH_TRI_BYTES))
            return RT_TRAV_ERR_MEM;
        uint32_t prim = rd(t, addr + 36u);
        rt_tri_result r;
        rt_tri_test_stored(&t->ray, t->tri_fast, t->mem->base + addr, &r);
        t->ctr->tri_tests++;
        if (r.hit && rt_hit_better(r.t, prim, leaf_best.t, leaf_best.prim)) {
            leaf_best.hit = 1;
            leaf_best.prim = prim;
            leaf_best.t = r.t;
            leaf_best.u = r.u;
            leaf_best.v = r.v;
            found = 1;
        }
    }
    if (found) {
        t->best = leaf_best;
        t->ray.tmax = leaf_best.t;
        t->tmax_s = rt_fp_mul(leaf_best.t, RT_BOX_ROBUST_SCALE);
        if (c->any_hit)
            t->done = 1;
    }
    return RT_TRAV_OK;
}

/* A deferred child is still worth visiting. */
static int live(const trav_t *t, rt_f32 tnear)
{
    return rt_fp_le(tnear, t->tmax_s);
}

/* ---- FULL_STACK ---- */

typedef struct {
    entry_t e[MAX_STACK];
    uint32_t depth;       /* entries in all */
    uint32_t window;      /* entries on chip */
} full_stack_t;

static rt_trav_status full_push(trav_t *t, full_stack_t *s, uint32_t ref, rt_f32 tnear)
{
    const rt_trav_cfg *c = t->cfg;
    if (s->depth >= c->stack_capacity || s->depth >= MAX_STACK)
        return RT_TRAV_ERR_STACK;
    if (s->window == c->stack_onchip) {
        /* The oldest on-chip entry goes to device memory. */
        t->ctr->spill_bytes += RT_TRAV_FULL_ENTRY_BYTES;
        s->window--;
    }
    s->e[s->depth].ref = ref;
    s->e[s->depth].tnear = tnear;
    s->depth++;
    s->window++;
    t->ctr->push_bytes += RT_TRAV_FULL_ENTRY_BYTES;
    if (s->depth > t->ctr->max_depth)
        t->ctr->max_depth = s->depth;
    return RT_TRAV_OK;
}

static entry_t full_pop(trav_t *t, full_stack_t *s)
{
    if (s->window == 0) {
        /* Refill the on-chip top from device memory. */
        t->ctr->fill_bytes += RT_TRAV_FULL_ENTRY_BYTES;
        s->window++;
    }
    s->window--;
    s->depth--;
    t->ctr->pop_bytes += RT_TRAV_FULL_ENTRY_BYTES;
    return s->e[s->depth];
}

static rt_trav_status trav_full_stack(trav_t *t)
{
    full_stack_t s;
    node_t n;
    rt_trav_status st;
    s.depth = 0;
    s.window = 0;
    if ((st = fetch_node(t, 0, &n, 0)) != RT_TRAV_OK)
        return st;
    for (;;) {
        /* n is fetched: take its nearest hit child, defer the others. */
        uint32_t h[4], m = 0;
        for (uint32_t p = 0; p < n.count; p++)
            if (n.hit[n.order[p]])
                h[m++] = n.order[p];
        uint32_t next = 0;
        int have = 0;
        if (m > 0) {
            for (uint32_t i = m - 1; i >= 1; i--)
                if ((st = full_push(t, &s, n.ref[h[i]], n.tnear[h[i]])) != RT_TRAV_OK)
                    return st;
            next = n.ref[h[0]];
            have = 1;
        }
        for (;;) {
            if (!have) {
                step(t, RT_STEP_POP);   /* the pop step finds the stack empty, too */
                if (s.depth == 0)
                    return RT_TRAV_OK;
                entry_t e = full_pop(t, &s);
                if (!live(t, e.tnear))
                    continue;
                next = e.ref;
            }
            have = 0;
            if (rt_bvh_ref_is_leaf(next)) {
                if ((st = do_leaf(t, next)) != RT_TRAV_OK)
                    return st;
                if (t->done)
                    return RT_TRAV_OK;
                continue;
            }
            if ((st = fetch_node(t, rt_bvh_ref_node(next), &n, 0)) != RT_TRAV_OK)
                return st;
            break;
        }
    }
}

/* ---- SHORT_STACK(k) and RESTART_TRAIL (k = 0) ---- */

typedef struct {
    rt_trail tr;                     /* position taken and last bit at each level */
    entry_t ring[RT_TRAV_SHORT_STACK_MAX];
    uint32_t top, used;              /* ring: next free slot, entries held */
} trail_t;

static rt_trav_status trav_trail(trav_t *t, uint32_t k)
{
    trail_t tr = {0};
    node_t n;
    rt_trav_status st;
    uint32_t level = 0, idx = 0;   /* the node to fetch next and its level */

    for (;;) {
        /* Descend into node idx at level `level`. */
        if (level >= RT_BVH_MAX_DEPTH)
            return RT_TRAV_ERR_DEPTH;
        if ((st = fetch_node(t, idx, &n, 0)) != RT_TRAV_OK)
            return st;
        uint32_t q = n.count;
        for (uint32_t p = tr.tr.pos[level]; p < n.count; p++)
            if (n.hit[n.order[p]]) {
                q = p;
                break;
            }
        int pop_level;             /* levels deeper than this are finished */
        if (q == n.count) {
            pop_level = (int)level - 1;
        } else {
            if (q != tr.tr.pos[level])
                rt_trail_clear_below(&tr.tr, level);
            tr.tr.pos[level] = (uint8_t)q;
            uint32_t lastp = q;
            for (uint32_t p = q + 1; p < n.count; p++)
                if (n.hit[n.order[p]])
                    lastp = p;
            tr.tr.last[level] = (uint8_t)(lastp == q);
            if (k > 0) {
                for (uint32_t p = n.count - 1; p > q; p--) {
                    uint32_t s = n.order[p];
                    if (!n.hit[s])
                        continue;
                    entry_t *e = &tr.ring[tr.top];
                    e->ref = n.ref[s];
                    e->tnear = n.tnear[s];
                    e->level = (uint8_t)level;
                    e->pos = (uint8_t)p;
                    e->last = (uint8_t)(p == lastp);
                    tr.top = tr.top + 1 == k ? 0 : tr.top + 1;
                    if (tr.used < k)
                        tr.used++;   /* else the oldest entry is overwritten */
                    t->ctr->push_bytes += RT_TRAV_SHORT_ENTRY_BYTES;
                    if (tr.used > t->ctr->max_depth)
                        t->ctr->max_depth = tr.used;
                }
            }
            uint32_t ref = n.ref[n.order[q]];
            if (!rt_bvh_ref_is_leaf(ref)) {
                idx = rt_bvh_ref_node(ref);
                level++;
                continue;
            }
            if ((st = do_leaf(t, ref)) != RT_TRAV_OK)
                return st;
            if (t->done)
                return RT_TRAV_OK;
            pop_level = (int)level;
        }

        /* Everything below pop_level is done, and so is the child taken at
         * pop_level: find the next child to visit. */
        for (;;) {
            step(t, RT_STEP_POP);
            if (tr.used > 0) {
                tr.top = (tr.top == 0 ? k : tr.top) - 1;
                tr.used--;
                entry_t e = tr.ring[tr.top];
                t->ctr->pop_bytes += RT_TRAV_SHORT_ENTRY_BYTES;
                tr.tr.pos[e.level] = e.pos;
                tr.tr.last[e.level] = e.last;
                rt_trail_clear_below(&tr.tr, e.level);
                if (!live(t, e.tnear)) {
                    pop_level = e.level;
                    continue;
                }
                if (!rt_bvh_ref_is_leaf(e.ref)) {
                    idx = rt_bvh_ref_node(e.ref);
                    level = e.level + 1u;
                    break;
                }
                if ((st = do_leaf(t, e.ref)) != RT_TRAV_OK)
                    return st;
                if (t->done)
                    return RT_TRAV_OK;
                pop_level = e.level;
                continue;
            }
            /* Stack empty: the deepest level with a child left, from the
             * root again. */
            if (!rt_trail_restart(&tr.tr, pop_level))
                return RT_TRAV_OK;
            t->ctr->restarts++;
            idx = 0;
            level = 0;
            break;
        }
    }
}

/* ---- PARENT_BACKTRACK ---- */

static rt_trav_status trav_parent(trav_t *t)
{
    node_t n;
    rt_trav_status st;
    uint32_t idx = 0, level = 0, next = 0;   /* next position in n's order */
    if ((st = fetch_node(t, 0, &n, 1)) != RT_TRAV_OK)
        return st;
    for (;;) {
        uint32_t p = next;
        while (p < n.count && !(n.hit[n.order[p]] && live(t, n.tnear[n.order[p]])))
            p++;
        if (p < n.count) {
            /* fromParent / fromSibling: enter the child at position p. */
            uint32_t ref = n.ref[n.order[p]];
            next = p + 1;
            if (rt_bvh_ref_is_leaf(ref)) {
                if ((st = do_leaf(t, ref)) != RT_TRAV_OK)
                    return st;
                if (t->done)
                    return RT_TRAV_OK;
                continue;
            }
            if (level + 1 >= RT_BVH_MAX_DEPTH)
                return RT_TRAV_ERR_DEPTH;
            idx = rt_bvh_ref_node(ref);
            level++;
            if ((st = fetch_node(t, idx, &n, 1)) != RT_TRAV_OK)
                return st;
            next = 0;
            continue;
        }
        /* fromChild: back to the parent, then on to the next sibling. */
        step(t, RT_STEP_POP);
        if (n.parent == RT_BVH_NO_PARENT)
            return level == 0 && idx == 0 ? RT_TRAV_OK : RT_TRAV_ERR_PARENT;
        if (level == 0)
            return RT_TRAV_ERR_PARENT;
        if (n.parent >= t->cfg->node_count)
            return RT_TRAV_ERR_NODE_INDEX;
        uint32_t child = idx;
        idx = n.parent;
        level--;
        if ((st = fetch_node(t, idx, &n, 1)) != RT_TRAV_OK)
            return st;
        uint32_t q = n.count;
        for (uint32_t j = 0; j < n.count; j++)
            if (n.ref[n.order[j]] == child)
                q = j;
        if (q == n.count)
            return RT_TRAV_ERR_PARENT;
        next = q + 1;
    }
}

rt_trav_status rt_traverse(const rt_mem *mem, const rt_trav_cfg *cfg,
                           const rt_ray_prep *ray, rt_hit *hit,
                           rt_trav_counters *ctr)
{
    return rt_traverse_steps(mem, cfg, ray, hit, ctr, NULL);
}

rt_trav_status rt_traverse_steps(const rt_mem *mem, const rt_trav_cfg *cfg,
                                 const rt_ray_prep *ray, rt_hit *hit,
                                 rt_trav_counters *ctr, rt_step_trace *trace)
{
    trav_t t;
    t.trace = trace;
    if (trace)
        trace->len = 0;
    step(&t, RT_STEP_SETUP);
    t.mem = mem;
    t.cfg = cfg;
    t.ray = *ray;
    t.tmax_s = rt_fp_mul(ray->tmax, RT_BOX_ROBUST_SCALE);
    t.box_fast = rt_box_ray_fast(ray);
    t.tri_fast = rt_tri_ray_fast(ray);
    t.best.hit = 0;
    t.best.prim = 0xffffffffu;
    t.best.t = ray->tmax;
    t.best.u = 0;
    t.best.v = 0;
    t.ctr = ctr;
    t.visits = 0;
    t.done = 0;
    *ctr = (rt_trav_counters){0};

    rt_trav_status st;
    if (cfg->arity != 2 && cfg->arity != 4)
        st = RT_TRAV_ERR_NODE;
    else if (cfg->node_count == 0)
        st = RT_TRAV_ERR_NODE_INDEX;
    else if (cfg->scheme == RT_TRAV_FULL_STACK)
        st = cfg->stack_onchip == 0 ? RT_TRAV_ERR_STACK : trav_full_stack(&t);
    else if (cfg->scheme == RT_TRAV_SHORT_STACK)
        st = cfg->short_k == 0 || cfg->short_k > RT_TRAV_SHORT_STACK_MAX
                 ? RT_TRAV_ERR_STACK : trav_trail(&t, cfg->short_k);
    else if (cfg->scheme == RT_TRAV_RESTART_TRAIL)
        st = trav_trail(&t, 0);
    else
        st = trav_parent(&t);

    if (st != RT_TRAV_OK) {
        t.best.hit = 0;
        t.best.prim = 0xffffffffu;
        t.best.t = ray->tmax;
        t.best.u = 0;
        t.best.v = 0;
    }
    *hit = t.best;
    return st;
}

void rt_brute_force(const rt_mem *mem, const rt_trav_cfg *cfg,
                    const rt_ray_prep *ray, rt_hit *hit)
{
    hit->hit = 0;
    hit->prim = 0xffffffffu;
    hit->t = ray->tmax;
    hit->u = 0;
    hit->v = 0;
    for (uint32_t i = 0; i < cfg->tri_count; i++) {
        uint32_t addr = cfg->tri_base + i * RT_BVH_TRI_BYTES;
        if ((uint64_t)addr + RT_BVH_TRI_BYTES > mem->size)
            break;
        const uint8_t *p = mem->base + addr;
        rt_tri tri;
        for (int v = 0; v < 3; v++)
            for (int a = 0; a < 3; a++)
                tri.v[v][a] = rt_le32(p + 12 * v + 4 * a);
        uint32_t prim = rt_le32(p + 36);
        rt_tri_result r = rt_tri_test(ray, &tri);
        if (r.hit && rt_hit_better(r.t, prim, hit->t, hit->prim)) {
            hit->hit = 1;
            hit->prim = prim;
            hit->t = r.t;
            hit->u = r.u;
            hit->v = r.v;
        }
    }
}

void rt_trav_cfg_from_header(rt_trav_cfg *cfg, const rt_bvh_header *hdr, uint32_t image_addr)
{
    cfg->node_base = image_addr + hdr->node_offset;
    cfg->tri_base = image_addr + hdr->tri_offset;
    cfg->node_count = hdr->node_count;
    cfg->tri_count = hdr->tri_count;
    cfg->arity = hdr->arity;
    cfg->scheme = RT_TRAV_FULL_STACK;
    cfg->short_k = RT_TRAV_SHORT_STACK_MAX;
    cfg->stack_onchip = 8;
    cfg->stack_capacity = 256;
    cfg->any_hit = 0;
    cfg->max_visits = 1u << 24;
}

const char *rt_trav_status_name(rt_trav_status s)
{
    static const char *const names[] = {
        "ok", "memory address out of range", "bad child count",
        "child node index out of range", "leaf triangle range out of range",
        "tree deeper than 64 levels", "stack overflow", "node is not a child of its parent",
        "visit limit exceeded",
    };
    return (unsigned)s < sizeof names / sizeof names[0] ? names[s] : "unknown status";
}

const char *rt_trav_scheme_name(rt_trav_scheme s)
{
    switch (s) {
#define RT_TRAV_SCHEME_NAME(name, code, cli_name, note) case RT_TRAV_##name: return cli_name;
        RT_PKG_TRAV_SCHEME_E(RT_TRAV_SCHEME_NAME)
#undef RT_TRAV_SCHEME_NAME
    }
    return "unknown";
}

/* The bits of traversal state a ray slot keeps on chip under each scheme
 * (docs/traversal.md, State per ray): FULL_STACK, StackDepth = 8 entries of
 * child reference and distance, depth and spilled count; SHORT_STACK, k
 * entries of 73 bits (rt_pkg::stack_entry_t) and the restart trail of 64
 * levels x 3 bits; RESTART_TRAIL, the trail; PARENT_BACKTRACK, level, next
 * position, child climbed from. A switch without default: a new scheme does
 * not build until it is here. */
uint32_t rt_trav_state_bits(rt_trav_scheme s, uint32_t short_k)
{
    switch (s) {
    case RT_TRAV_FULL_STACK: return 8 * 64 + 32;
    case RT_TRAV_SHORT_STACK: return 73 * short_k + 192;
    case RT_TRAV_RESTART_TRAIL: return 192;
    case RT_TRAV_PARENT_BACKTRACK: return 42;
    }
    return 0;
}

_Static_assert(RT_PKG_TRAV_COUNTERS * 32u == RT_PKG_TRAV_CTR_T_BITS,
               "rt_pkg.sv: TravCounters is not trav_ctr_t's count of 32-bit fields");
