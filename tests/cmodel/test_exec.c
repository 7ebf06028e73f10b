/*
 * test_exec - the C model's execution schemes (rt_exec.c) against mimd
 * (rt_traverse, itself checked against brute force by test_trav).
 *
 * Scenes: the Cornell-like room (338 triangles) and a closed icosphere of
 * 5,120 triangles; BVH2 and BVH4 from the builder. Rays: 5,184 coherent
 * (a 72 x 72 pinhole camera) and 5,184 incoherent (random points of the
 * scene box, uniformly random directions) per scene, plus shadow rays for
 * any hit. For packet:W (W = 4, 8, 16) under full stack (4 entries on chip,
 * so packets spill), short stack (k = 2) and restart trail, with 1 lane and
 * with W lanes per unit issue, closest and any hit:
 *   - status ok; closest hits equal mimd's bit for bit (flag, prim, t, u, v);
 *     any hit: the same flag as mimd, and the reported occluder is a real
 *     hit of that triangle at that distance;
 *   - lane counters: useful <= issued lane slots (lanes x issues), equal
 *     with one lane; useful box / triangle tests equal the sums of the
 *     per-ray counters; node fetches at most the rays' node visits; stack
 *     bytes whole entries of the packet entry size, spills only beyond the
 *     on-chip entries;
 *   - a packet of W copies of one ray fetches exactly the nodes of a packet
 *     holding it alone, every lane returns mimd's hit, simd efficiency 1;
 *   - directions: with 8 lanes, packet:8 simd efficiency is higher on
 *     camera rays than on random rays, and packets fetch fewer nodes per
 *     ray than mimd on camera rays.
 * Stencil, under each traversal scheme: the step trace of every ray matches
 * its counters (one set-up step, a node step per fetch, a leaf step per
 * leaf) and leaves the hit unchanged; the schedule executes every step
 * exactly once, enables at most the occupied slots, with one slot enables
 * every pass fully, and on the incoherent launch the enabled fraction is
 * below 1.
 * simd:W (W = 4 .. 32), while-while and if-if, with group and lane
 * (+persistent) refill, on the same traces: every step once; the lanes of
 * the passes (useful, idle on divergence, empty) sum to W x passes;
 * while-while's leaf passes enable every lane with a ray; under group refill
 * the counters equal a group-by-group reference (each batch of W consecutive
 * rays alone) with one group and with four, so they do not depend on how the
 * groups interleave; no lane waits with rays left under lane refill;
 * directions: simd:8 while-while more efficient on camera than random rays,
 * and if-if+persistent more than if-if on random rays.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rt_bvh.h"
#include "rt_exec.h"
#include "rt_scenes.h"
#include "rt_testgen.h"
#include "rt_trav.h"

static rt_suite S;

#define NRAYS (72u * 72u)

typedef struct {
    const char *name;
    uint8_t *img;
    size_t bytes;
    rt_mem mem;
    rt_trav_cfg cfg;
    uint32_t *prim_rec;   /* primitive -> triangle record */
    uint32_t prims;
} image_t;

typedef struct {
    const char *name;
    rt_ray_prep *prep;
    uint32_t n;
    int any;              /* traced as any hit */
} rayset_t;

static int same_hit(const rt_hit *a, const rt_hit *b)
{
    return a->hit == b->hit && a->prim == b->prim && a->t == b->t && a->u == b->u && a->v == b->v;
}

static int build(image_t *im, const rt_scene *s, uint32_t arity, const char *name)
{
    im->name = name;
    if (rt_scene_build_image(s, arity, 0, 0, &im->img, &im->bytes) != 0)
        return -1;
    rt_bvh_header hdr;
    memcpy(&hdr, im->img, sizeof hdr);
    im->mem.base = im->img;
    im->mem.size = im->bytes;
    rt_trav_cfg_from_header(&im->cfg, &hdr, 0);
    im->cfg.stack_onchip = 4;
    im->cfg.stack_capacity = 256;
    im->prims = hdr.tri_count;
    im->prim_rec = malloc(hdr.tri_count * sizeof *im->prim_rec);
    if (!im->prim_rec)
        return -1;
    for (uint32_t i = 0; i < hdr.tri_count; i++) {
        uint32_t prim = rt_le32(im->img + im->cfg.tri_base + i * RT_BVH_TRI_BYTES + 36u);
        if (prim < hdr.tri_count)
            im->prim_rec[prim] = i;
    }
    return 0;
}

/* The triangle record of prim, tested alone, gives exactly this hit. */
static int real_hit(const image_t *im, const rt_ray_prep *ray, const rt_hit *h)
{
    if (h->prim >= im->prims)
        return 0;
    const uint8_t *p = im->img + im->cfg.tri_base + im->prim_rec[h->prim] * RT_BVH_TRI_BYTES;
    rt_tri tri;
    for (int v = 0; v < 3; v++)
        for (int a = 0; a < 3; a++)
            tri.v[v][a] = rt_le32(p + 12 * v + 4 * a);
    rt_tri_result r = rt_tri_test(ray, &tri);
    return r.hit && r.t == h->t && r.u == h->u && r.v == h->v;
}

typedef struct {
    rt_exec_counters ec;
    uint64_t ray_nodes, ray_box, ray_tri;
} packet_sums;

/* Run the whole ray set as packets of w; compare with mimd. */
static void run_packets(const image_t *im, const rayset_t *rs, const rt_hit *ref, uint32_t scheme,
                        uint32_t w, uint32_t lanes, packet_sums *out)
{
    rt_trav_cfg cfg = im->cfg;
    cfg.scheme = scheme;
    cfg.short_k = 2;
    cfg.any_hit = (uint32_t)rs->any;
    static const char *const sn[] = {"full-stack", "short-stack:2", "restart-trail"};
    char tag[128];
    snprintf(tag, sizeof tag, "%s BVH%u %s%s %s packet:%u lanes %u", im->name, cfg.arity, rs->name,
             rs->any ? " any-hit" : "", sn[scheme], w, lanes);
    memset(out, 0, sizeof *out);
    uint32_t bad = 0;
    for (uint32_t i0 = 0; i0 < rs->n; i0 += w) {
        uint32_t n = rs->n - i0 < w ? rs->n - i0 : w;
        rt_hit h[RT_EXEC_PACKET_MAX];
        rt_trav_counters c[RT_EXEC_PACKET_MAX];
        rt_trav_status st[RT_EXEC_PACKET_MAX];
        rt_traverse_packet(&im->mem, &cfg, w, lanes, lanes, rs->prep + i0, n, h, c, st, &out->ec);
        for (uint32_t r = 0; r < n; r++) {
            const rt_hit *want = &ref[i0 + r];
            int ok = st[r] == RT_TRAV_OK &&
                     (rs->any ? h[r].hit == want->hit && (!h[r].hit || real_hit(im, &rs->prep[i0 + r], &h[r]))
                              : same_hit(&h[r], want));
            if (!ok && bad++ < 3)
                rt_check(&S, 0, "%s ray %u: status %s hit %u prim %u t %08x, mimd hit %u prim %u t %08x",
                         tag, i0 + r, rt_trav_status_name(st[r]), h[r].hit, h[r].prim, h[r].t,
                         want->hit, want->prim, want->t);
            else
                S.checks++;
            out->ray_nodes += c[r].nodes;
            out->ray_box += c[r].box_tests;
            out->ray_tri += c[r].tri_tests;
        }
    }
    const rt_exec_counters *e = &out->ec;
    const uint32_t eb = scheme == RT_TRAV_FULL_STACK ? RT_EXEC_FULL_ENTRY_BYTES(w) : RT_EXEC_SHORT_ENTRY_BYTES(w);
    rt_check(&S, bad == 0, "%s: %u rays differ from mimd", tag, bad);
    rt_check(&S, e->packets == (rs->n + w - 1) / w, "%s: %llu packets", tag, (unsigned long long)e->packets);
    rt_check(&S, e->box_useful <= lanes * e->box_issues && e->tri_useful <= lanes * e->tri_issues,
             "%s: useful lane slots above issued", tag);
    rt_check(&S, lanes > 1 || (e->box_useful == e->box_issues && e->tri_useful == e->tri_issues),
             "%s: one lane, but useful != issued", tag);
    rt_check(&S, e->box_useful == out->ray_box && e->tri_useful == out->ray_tri,
             "%s: useful tests %llu / %llu, per-ray sums %llu / %llu", tag,
             (unsigned long long)e->box_useful, (unsigned long long)e->tri_useful,
             (unsigned long long)out->ray_box, (unsigned long long)out->ray_tri);
    rt_check(&S, e->node_fetches <= out->ray_nodes && e->node_fetches >= e->packets,
             "%s: %llu node fetches for %llu ray visits", tag, (unsigned long long)e->node_fetches,
             (unsigned long long)out->ray_nodes);
    rt_check(&S, e->push_bytes % eb == 0 && e->pop_bytes % eb == 0 && e->pop_bytes <= e->push_bytes,
             "%s: stack bytes %llu / %llu not whole %u-byte entries", tag,
             (unsigned long long)e->push_bytes, (unsigned long long)e->pop_bytes, eb);
    rt_check(&S, e->spill_bytes == eb * e->spill_entries && e->fill_entries <= e->spill_entries &&
                     (scheme == RT_TRAV_FULL_STACK || e->spill_bytes == 0) &&
                     (e->max_depth > cfg.stack_onchip || e->spill_bytes == 0),
             "%s: spills %llu entries with a deepest stack of %llu", tag,
             (unsigned long long)e->spill_entries, (unsigned long long)e->max_depth);
    rt_check(&S, scheme != RT_TRAV_FULL_STACK || e->restarts == 0, "%s: full stack restarted", tag);
}

/* W copies of one ray: the nodes of the ray alone, every lane its hit. */
static void copies(const image_t *im, const rayset_t *rs, const rt_hit *ref)
{
    rt_trav_cfg cfg = im->cfg;
    cfg.any_hit = (uint32_t)rs->any;
    for (uint32_t i = 0; i < rs->n; i += 97) {
        rt_ray_prep same[RT_EXEC_PACKET_MAX];
        for (uint32_t r = 0; r < RT_EXEC_PACKET_MAX; r++)
            same[r] = rs->prep[i];
        for (uint32_t w = 4; w <= 16; w *= 2) {
            rt_hit h[RT_EXEC_PACKET_MAX], h1;
            rt_trav_counters c[RT_EXEC_PACKET_MAX], c1;
            rt_trav_status st[RT_EXEC_PACKET_MAX], st1;
            rt_exec_counters e = {0}, e1 = {0};
            rt_traverse_packet(&im->mem, &cfg, w, w, w, same, w, h, c, st, &e);
            rt_traverse_packet(&im->mem, &cfg, w, w, w, same, 1, &h1, &c1, &st1, &e1);
            int ok = e.node_fetches == e1.node_fetches && e.leaf_visits == e1.leaf_visits &&
                     e.tri_fetches == e1.tri_fetches && e.box_issues == e1.box_issues &&
                     e.box_useful == w * e.box_issues && e.tri_useful == w * e.tri_issues;
            for (uint32_t r = 0; r < w; r++)
                ok = ok && st[r] == RT_TRAV_OK && same_hit(&h[r], &h1) &&
                     (rs->any ? h[r].hit == ref[i].hit : same_hit(&h[r], &ref[i]));
            rt_check(&S, ok, "%s BVH%u %s ray %u: %u copies fetch %llu nodes, alone %llu (or a lane's hit differs)",
                     im->name, cfg.arity, rs->name, i, w, (unsigned long long)e.node_fetches,
                     (unsigned long long)e1.node_fetches);
        }
    }
}

static double simd_eff(const rt_exec_counters *e, uint32_t lanes)
{
    uint64_t issued = lanes * (e->box_issues + e->tri_issues);
    return issued ? (double)(e->box_useful + e->tri_useful) / (double)issued : 0.0;
}

/* The lockstep of one group holding rays r0 .. r0 + n - 1 until all are
 * done, by the definition of docs/execution-schemes.md (the reference for
 * group refill): per kind, passes, enabled and occupied lanes; the empty
 * lanes of its passes. */
static void one_group(const rt_step_trace *tr, uint32_t r0, uint32_t n, uint32_t w, uint32_t rule,
                      uint64_t passes[RT_STEP_KINDS], uint64_t en[RT_STEP_KINDS],
                      uint64_t occ[RT_STEP_KINDS], uint64_t *empty)
{
    uint32_t pos[32] = {0};
    for (;;) {
        uint32_t at[RT_STEP_KINDS] = {0}, live = 0;
        for (uint32_t l = 0; l < n; l++)
            if (pos[l] < tr[r0 + l].len) {
                at[tr[r0 + l].kind[pos[l]]]++;
                live++;
            }
        if (!live)
            return;
        uint32_t pick = RT_STEP_KINDS;
        if (rule == RT_SCHED_RULE_LEAF_LAST && at[RT_STEP_LEAF] == live) {
            pick = RT_STEP_LEAF;
        } else {
            uint32_t best = 0;
            for (uint32_t k = 0; k < RT_STEP_KINDS; k++)
                if ((rule != RT_SCHED_RULE_LEAF_LAST || k != RT_STEP_LEAF) && at[k] > best) {
                    best = at[k];
                    pick = k;
                }
        }
        passes[pick]++;
        en[pick] += at[pick];
        occ[pick] += live;
        *empty += w - live;
        for (uint32_t l = 0; l < n; l++)
            if (pos[l] < tr[r0 + l].len && tr[r0 + l].kind[pos[l]] == pick)
                pos[l]++;
    }
}

static double lock_eff(const rt_sched_counters *sc)
{
    uint64_t en = 0, passes = 0;
    for (int k = 0; k < RT_STEP_KINDS; k++) {
        en += sc->enabled[k];
        passes += sc->passes[k];
    }
    return passes ? (double)en / ((double)passes * sc->group) : 0.0;
}

/* simd:W on a launch's traces: every variant x W in 4 .. 32 */
static double g_cam_eff[2][2][RT_TRAV_SCHEMES];   /* camera rays, simd:8 while-while: [image][arity4][scheme] */
static void lockstep(const image_t *im, const rayset_t *rs, uint32_t si, const rt_trav_cfg *cfg,
                     const rt_step_trace *tr, uint64_t steps, uint32_t img)
{
    double eff[2][2] = {{0}};   /* simd:8 [rule][refill] */
    for (uint32_t w = 4; w <= 32; w *= 2)
        for (uint32_t rule = 0; rule < 2; rule++)
            for (uint32_t refill = 0; refill < 2; refill++) {
                const char *rn = rule == RT_SCHED_RULE_LEAF_LAST ? "while-while" : "if-if";
                const char *fn = refill == RT_SCHED_REFILL_LANE ? "+persistent" : "";
                rt_sched_counters sc = {0}, one = {0};
                const rt_sched_cfg c4 = {4 * w > 64 ? 64 : 4 * w, w, rule, refill}, c1 = {w, w, rule, refill};
                int rc = rt_sched_run(tr, rs->n, &c4, &sc);
                rc |= rt_sched_run(tr, rs->n, &c1, &one);
                uint64_t en = 0, passes = 0, occ = 0;
                for (int k = 0; k < RT_STEP_KINDS; k++) {
                    en += sc.enabled[k];
                    passes += sc.passes[k];
                    occ += sc.occupied[k];
                }
                rt_check(&S, rc == 0 && en == steps && occ + sc.empty_wait + sc.empty_done == passes * w,
                         "%s BVH%u %s %s simd:%u:%s%s: %llu steps of %llu, %llu + %llu + %llu lanes of %llu passes",
                         im->name, cfg->arity, rt_trav_scheme_name(cfg->scheme), rs->name, w, rn, fn,
                         (unsigned long long)en, (unsigned long long)steps, (unsigned long long)occ,
                         (unsigned long long)sc.empty_wait, (unsigned long long)sc.empty_done,
                         (unsigned long long)passes);
                if (rule == RT_SCHED_RULE_LEAF_LAST)
                    rt_check(&S, sc.enabled[RT_STEP_LEAF] == sc.occupied[RT_STEP_LEAF],
                             "%s simd:%u while-while: a leaf pass with %llu of %llu lanes at a leaf", rs->name, w,
                             (unsigned long long)sc.enabled[RT_STEP_LEAF],
                             (unsigned long long)sc.occupied[RT_STEP_LEAF]);
                if (refill == RT_SCHED_REFILL_GROUP) {
                    /* each group's passes are its batch's: against batch by batch, whatever the groups */
                    uint64_t p[RT_STEP_KINDS] = {0}, e[RT_STEP_KINDS] = {0}, o[RT_STEP_KINDS] = {0}, empty = 0;
                    for (uint32_t r0 = 0; r0 < rs->n; r0 += w)
                        one_group(tr, r0, rs->n - r0 < w ? rs->n - r0 : w, w, rule, p, e, o, &empty);
                    int same = sc.empty_wait + sc.empty_done == empty && one.empty_wait + one.empty_done == empty;
                    for (int k = 0; k < RT_STEP_KINDS; k++)
                        same = same && sc.passes[k] == p[k] && sc.enabled[k] == e[k] && sc.occupied[k] == o[k] &&
                               one.passes[k] == p[k] && one.enabled[k] == e[k] && one.occupied[k] == o[k];
                    rt_check(&S, same, "%s BVH%u %s %s simd:%u:%s: the groups' passes differ from the batches'",
                             im->name, cfg->arity, rt_trav_scheme_name(cfg->scheme), rs->name, w, rn);
                } else {
                    rt_check(&S, sc.empty_wait == 0,
                             "%s simd:%u+persistent: %llu empty lanes with rays left", rs->name, w,
                             (unsigned long long)sc.empty_wait);
                }
                if (w == 8)
                    eff[rule][refill] = lock_eff(&sc);
            }
    const uint32_t a4 = cfg->arity == 4;
    if (si == 0)
        g_cam_eff[img][a4][cfg->scheme] = eff[RT_SCHED_RULE_LEAF_LAST][RT_SCHED_REFILL_GROUP];
    if (si == 1) {
        /* incoherent rays: below the camera rays. +persistent under if-if
         * idles less (no lane waits for its group); under while-while it
         * goes either way (docs/execution-schemes.md): fresh rays at the
         * root keep the group's lanes from reaching leaves together */
        const double ww = eff[RT_SCHED_RULE_LEAF_LAST][RT_SCHED_REFILL_GROUP];
        rt_check(&S, g_cam_eff[img][a4][cfg->scheme] > ww,
                 "%s BVH%u %s simd:8: efficiency on camera rays %.3f not above random rays' %.3f", im->name,
                 cfg->arity, rt_trav_scheme_name(cfg->scheme), g_cam_eff[img][a4][cfg->scheme], ww);
        const double ii = eff[RT_SCHED_RULE_MAJORITY][RT_SCHED_REFILL_GROUP];
        const double iip = eff[RT_SCHED_RULE_MAJORITY][RT_SCHED_REFILL_LANE];
        rt_check(&S, iip > ii, "%s BVH%u %s random simd:8:if-if: +persistent %.3f not above %.3f", im->name,
                 cfg->arity, rt_trav_scheme_name(cfg->scheme), iip, ii);
        if (rs->any == 0)
            printf("  %s BVH%u %s random simd:8: while-while %.3f (+persistent %.3f), if-if %.3f (%.3f)\n",
                   im->name, cfg->arity, rt_trav_scheme_name(cfg->scheme), ww,
                   eff[RT_SCHED_RULE_LEAF_LAST][RT_SCHED_REFILL_LANE], ii, iip);
    }
}

/* Step traces of a launch under each traversal scheme; the stencil
 * schedule and the simd lockstep of them. */
static void stencil(const image_t *im, const rayset_t *rs, const rt_hit *ref, uint32_t si, uint32_t img)
{
    const int diverged = si == 1;
    rt_step_trace *tr = calloc(rs->n, sizeof *tr);
    uint8_t *buf = malloc((size_t)rs->n * 1024);
    if (!tr || !buf) {
        rt_check(&S, 0, "out of memory");
        return;
    }
    for (uint32_t scheme = 0; scheme < RT_TRAV_SCHEMES; scheme++) {
        rt_trav_cfg cfg = im->cfg;
        cfg.any_hit = (uint32_t)rs->any;
        cfg.scheme = scheme;
        cfg.short_k = 8;
        uint64_t steps = 0, bad = 0;
        for (uint32_t i = 0; i < rs->n; i++) {
            tr[i].kind = buf + (size_t)i * 1024;
            tr[i].cap = 1024;
            rt_hit h, hm;
            rt_trav_counters c, cm;
            rt_trav_status st = rt_traverse_steps(&im->mem, &cfg, &rs->prep[i], &h, &c, &tr[i]);
            rt_traverse(&im->mem, &cfg, &rs->prep[i], &hm, &cm);
            uint32_t n[RT_STEP_KINDS] = {0};
            for (uint32_t k = 0; k < tr[i].len && k < tr[i].cap; k++)
                n[tr[i].kind[k]]++;
            int ok = st == RT_TRAV_OK && tr[i].len <= tr[i].cap && tr[i].kind[0] == RT_STEP_SETUP &&
                     n[RT_STEP_SETUP] == 1 && n[RT_STEP_NODE] == c.nodes && n[RT_STEP_LEAF] == c.leaves &&
                     same_hit(&h, &hm) && memcmp(&c, &cm, sizeof c) == 0 &&
                     (rs->any ? h.hit == ref[i].hit : same_hit(&h, &ref[i]));
            if (!ok && bad++ < 3)
                rt_check(&S, 0, "%s BVH%u %s %s ray %u: trace of %u steps (%u node, %u leaf) for %u nodes, %u leaves",
                         im->name, cfg.arity, rt_trav_scheme_name(scheme), rs->name, i, tr[i].len, n[1], n[2],
                         c.nodes, c.leaves);
            else
                S.checks++;
            steps += tr[i].len;
        }
        for (uint32_t slots = 1; slots <= 64; slots *= 4) {
            rt_sched_counters sc = {0};
            const rt_sched_cfg sched = rt_sched_stencil(slots);
            int rc = rt_sched_run(tr, rs->n, &sched, &sc);
            uint64_t en = 0, passes = 0, occ = 0;
            int ok = rc == 0 && sc.slots == slots && sc.group == slots;
            for (int k = 0; k < RT_STEP_KINDS; k++) {
                en += sc.enabled[k];
                passes += sc.passes[k];
                occ += sc.occupied[k];
                ok = ok && sc.enabled[k] <= sc.occupied[k] && sc.occupied[k] <= sc.passes[k] * slots &&
                     sc.enabled[k] >= sc.passes[k];
            }
            rt_check(&S, ok && en == steps && occ + sc.empty_wait + sc.empty_done == passes * slots,
                     "%s BVH%u %s %s stencil %u slots: %llu steps executed of %llu", im->name, cfg.arity,
                     rt_trav_scheme_name(scheme), rs->name, slots, (unsigned long long)en,
                     (unsigned long long)steps);
            if (slots == 1)
                rt_check(&S, passes == steps, "%s: one slot, %llu passes for %llu steps", rs->name,
                         (unsigned long long)passes, (unsigned long long)steps);
            if (slots == 16 && diverged)
                rt_check(&S, en < passes * slots, "%s BVH%u %s stencil: every pass fully enabled (%llu of %llu)",
                         im->name, cfg.arity, rs->name, (unsigned long long)en,
                         (unsigned long long)(passes * slots));
        }
        lockstep(im, rs, si, &cfg, tr, steps, img);
    }
    free(buf);
    free(tr);
}

static void test_image(const image_t *im, rayset_t *sets, uint32_t nsets, uint32_t img, double *eff_coh,
                       double *eff_inc, double *nodes_pkt, double *nodes_mimd)
{
    for (uint32_t si = 0; si < nsets; si++) {
        const rayset_t *rs = &sets[si];
        rt_hit *ref = malloc(rs->n * sizeof *ref);
        if (!ref) {
            rt_check(&S, 0, "out of memory");
            return;
        }
        rt_trav_cfg cfg = im->cfg;
        cfg.any_hit = (uint32_t)rs->any;
        uint64_t mimd_nodes = 0;
        for (uint32_t i = 0; i < rs->n; i++) {
            rt_trav_counters c;
            rt_check(&S, rt_traverse(&im->mem, &cfg, &rs->prep[i], &ref[i], &c) == RT_TRAV_OK,
                     "%s mimd ray %u failed", im->name, i);
            mimd_nodes += c.nodes;
        }
        for (uint32_t scheme = 0; scheme < 3; scheme++)
            for (uint32_t w = 4; w <= 16; w *= 2)
                for (uint32_t lanes = 1; lanes <= w; lanes *= w) {
                    packet_sums ps;
                    run_packets(im, rs, ref, scheme, w, lanes, &ps);
                    if (w == 8 && lanes == 8 && scheme == RT_TRAV_FULL_STACK && !rs->any) {
                        if (si == 0) {
                            *eff_coh = simd_eff(&ps.ec, 8);
                            *nodes_pkt = (double)ps.ec.node_fetches / rs->n;
                            *nodes_mimd = (double)mimd_nodes / rs->n;
                        } else if (si == 1) {
                            *eff_inc = simd_eff(&ps.ec, 8);
                        }
                    }
                }
        copies(im, rs, ref);
        stencil(im, rs, ref, si, img);
        free(ref);
    }
}

int main(void)
{
    rt_suite_begin(&S, "cmodel-exec");
    rt_scene scenes[2];
    if (rt_scene_cornell(&scenes[0]) != 0) {
        fprintf(stderr, "test_exec: scene failed\n");
        return 1;
    }
    const float centre[3] = {0, 0, 0};
    if (rt_scene_icosphere(&scenes[1], 4, centre, 4.0f) != 0)
        return 1;
    const rt_camera room = {{4, 4, -9}, {4, 4, 8}, {0, 1, 0}, 0.75f};
    const rt_camera front = {{1, 2, -14}, {0, 0, 0}, {0, 1, 0}, 0.7f};
    const char *names[2] = {"cornell", "icosphere-5120"};
    rt_check(&S, scenes[1].count >= 3000, "icosphere has %u triangles", scenes[1].count);

    rt_ray *rays = malloc(NRAYS * sizeof *rays);
    rayset_t sets[3];
    for (int k = 0; k < 3; k++)
        sets[k].prep = malloc(NRAYS * sizeof(rt_ray_prep));
    if (!rays || !sets[0].prep || !sets[1].prep || !sets[2].prep)
        return 1;
    for (int sc = 0; sc < 2; sc++) {
        rt_scene *s = &scenes[sc];
        rt_rng rng;
        rt_rng_seed(&rng, 1234 + sc);
        rt_rays_primary(sc == 0 ? &room : &front, 72, 72, rays);
        for (uint32_t i = 0; i < NRAYS; i++)
            sets[0].prep[i] = rt_ray_setup(&rays[i]);
        sets[0] = (rayset_t){"camera", sets[0].prep, NRAYS, 0};
        float lo[3], hi[3];
        for (int a = 0; a < 3; a++) {
            lo[a] = s->lo[a];
            hi[a] = s->hi[a];
        }
        rt_rays_from_region(&rng, lo, hi, NRAYS, rays);
        for (uint32_t i = 0; i < NRAYS; i++)
            sets[1].prep[i] = rt_ray_setup(&rays[i]);
        sets[1] = (rayset_t){"random", sets[1].prep, NRAYS, 0};
        rt_rays_shadow(s, &rng, NRAYS, rays);
        for (uint32_t i = 0; i < NRAYS; i++)
            sets[2].prep[i] = rt_ray_setup(&rays[i]);
        sets[2] = (rayset_t){"shadow", sets[2].prep, NRAYS, 1};
        for (uint32_t arity = 2; arity <= 4; arity += 2) {
            image_t im;
            if (build(&im, s, arity, names[sc]) != 0) {
                rt_check(&S, 0, "%s BVH%u: build failed", names[sc], arity);
                continue;
            }
            double ec = 0, ei = 0, np = 0, nm = 0;
            /* closest hit on camera and random rays, then both as any hit, and shadow rays */
            test_image(&im, sets, 3, (uint32_t)sc, &ec, &ei, &np, &nm);
            sets[0].any = sets[1].any = 1;
            sets[2].any = 0;
            double d0, d1, d2, d3;
            test_image(&im, sets, 3, (uint32_t)sc, &d0, &d1, &d2, &d3);
            sets[0].any = sets[1].any = 0;
            sets[2].any = 1;
            printf("  %s BVH%u: packet:8, 8 lanes: simd efficiency camera %.3f, random %.3f; "
                   "node fetches/ray %.2f (mimd %.2f)\n", names[sc], arity, ec, ei, np, nm);
            rt_check(&S, ec > ei, "%s BVH%u: simd efficiency camera %.3f <= random %.3f", names[sc],
                     arity, ec, ei);
            rt_check(&S, np < nm, "%s BVH%u: packet node fetches per camera ray %.2f >= mimd %.2f",
                     names[sc], arity, np, nm);
            free(im.img);
            free(im.prim_rec);
        }
    }
    /* a parent-backtrack packet is not formed: every ray reports it */
    {
        image_t im;
        if (build(&im, &scenes[0], 2, "cornell") == 0) {
            rt_trav_cfg cfg = im.cfg;
            cfg.scheme = RT_TRAV_PARENT_BACKTRACK;
            rt_hit h[4];
            rt_trav_counters c[4];
            rt_trav_status st[4];
            rt_exec_counters e = {0};
            rt_traverse_packet(&im.mem, &cfg, 4, 1, 1, sets[0].prep, 4, h, c, st, &e);
            rt_check(&S, !rt_exec_packet_scheme_ok(RT_TRAV_PARENT_BACKTRACK) && st[0] != RT_TRAV_OK &&
                             st[3] != RT_TRAV_OK && !h[0].hit && e.node_fetches == 0,
                     "parent-backtrack packet ran (status %s)", rt_trav_status_name(st[0]));
            free(im.img);
            free(im.prim_rec);
        }
    }
    for (int k = 0; k < 3; k++)
        free(sets[k].prep);
    free(rays);
    rt_scene_free(&scenes[0]);
    rt_scene_free(&scenes[1]);
    return rt_suite_end(&S);
}
