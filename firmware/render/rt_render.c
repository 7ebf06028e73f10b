/*
 * rt_render.c - the wavefront path tracer (rt_render.h, docs/path-tracer.md).
 *
 * Per pass: generate one camera path per pixel, then bounce by bounce
 * extend (closest-hit launch of the live paths' segments), shade (emission,
 * next event estimation with light selection, Russian roulette, BSDF
 * sampling of the next direction) and connect (a launch of the shadow
 * rays), and finally accumulate the paths' radiance into the frame buffer.
 *
 * Determinism: every random number comes from the path's own PCG stream,
 * seeded by (seed, pixel, pass) and drawn in the path's own order, and every
 * per-pixel sum is made in the same order, so compaction and stencil (and
 * every engine and traversal scheme, which return the same hits) give the
 * same image bit for bit.
 */
#include "rt_render.h"

#include <stddef.h>

#include "rt_bvh.h"
#include "rt_bvh_build.h"
#include "rt_hal.h"
#include "rt_launch.h"
#include "rt_regs.h"
#include "rt_sample.h"
#include "rt_trav.h"

#define SPILL_SLOTS 64u       /* spill areas for up to this many accelerator slots */
#define SPILL_STRIDE 2048u    /* 256 entries of 8 bytes per slot */
#define SHADOW_SHORTEN 1e-4f  /* shadow rays stop this fraction short of the light sample */

enum { PATH_ALIVE = 1u, PATH_COUNT_EMISSION = 2u };   /* path flags */
#define PT_NO_PATH 0xffffffffu   /* pt_shadow.path of a stencil lane without a shadow ray */

/* One path's state between kernels, in device memory. */
typedef struct {
    rt_pcg rng;
    rt_vec3 org, dir;        /* the segment to extend (dir unit) */
    float thr[3];            /* throughput */
    float rad[3];            /* radiance gathered in this pass */
    rt_vec3 prev_pos, prev_n;   /* the last scattering vertex, its normal on the path's side */
    float prev_pdf;          /* its BSDF pdf of dir (0: specular) */
    float prev_wsum;         /* its light-selection weight sum (0: no light could be chosen) */
    uint32_t pixel, tile, depth, flags;
} pt_path;

/* A shadow ray's payload. */
typedef struct {
    float contrib[3];        /* what reaches the path's radiance if the light is visible */
    float learn;             /* luminance of L cos / pdf, for learned occlusion */
    uint32_t path, light;
} pt_shadow;

typedef struct {
    uint8_t *mem;
    uint32_t next, end;
} heap_t;

typedef struct {
    rt_fw_scene sc;
    uint8_t *mem;
    const float *tris;
    const uint32_t *mat_ids, *tri_light;
    const rt_fw_material *mats;
    const rt_fw_light *lights;
    uint32_t tiles_x, tiles;
    float *w, *cdf;          /* light weights and their cdf at one shading point */
    float *lo_sum, *lo_w;    /* learned occlusion: per tile and light */
    uint32_t *lo_n, *lo_ready;
    int shadow_closest;      /* sphere lights: shadow rays are closest-hit launches */
    uint32_t light_evals;    /* light weights evaluated for NEE since the last shade mark */
    rt_launch_desc d;
    rt_render_stats *st;
    uint32_t dump_kinds;     /* rt_hal_dump_kinds(): the ray kinds the host dumps */
} pt_ctx;

/* Device memory from the heap, 64-byte aligned; 0 when it is exhausted. */
static uint32_t heap_alloc(heap_t *h, uint64_t bytes)
{
    uint64_t at = ((uint64_t)h->next + 63u) & ~(uint64_t)63u;
    if (at + bytes > h->end)
        return 0;
    h->next = (uint32_t)(at + bytes);
    return (uint32_t)at;
}

static uint32_t f2u(float f)
{
    union {
        float f;
        uint32_t u;
    } c;
    c.f = f;
    return c.u;
}

static float u2f(uint32_t u)
{
    union {
        float f;
        uint32_t u;
    } c;
    c.u = u;
    return c.f;
}

static float ldf(const uint8_t *p) { return u2f(rt_le32(p)); }
static void stf(uint8_t *p, float f) { rt_put_le32(p, f2u(f)); }

/* A ray record (registers.md): origin, direction, tmin = 0, tmax. */
static void write_ray(uint8_t *p, rt_vec3 org, rt_vec3 dir, float tmax)
{
    stf(p, org.x);
    stf(p + 4, org.y);
    stf(p + 8, org.z);
    stf(p + 12, dir.x);
    stf(p + 16, dir.y);
    stf(p + 20, dir.z);
    stf(p + 24, 0.0f);
    stf(p + 28, tmax);
}

/* A masked-off lane under the stencil: every box misses (tmax < tmin). */
static void write_masked_ray(uint8_t *p)
{
    write_ray(p, rt_v3(0.0f, 0.0f, 0.0f), rt_v3(0.0f, 0.0f, 1.0f), -1.0f);
}

static float lum(const float c[3]) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

static float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

static int is_black(const float c[3]) { return !(c[0] > 0.0f || c[1] > 0.0f || c[2] > 0.0f); }

/* A launch of count rays of kind 0 (extend) or 1 (shadow). */
static int launch(pt_ctx *c, uint32_t kind, uint32_t any_hit, uint32_t count, rt_launch_result *r)
{
    rt_render_stats *st = c->st;
    c->d.any_hit = any_hit;
    c->d.ray_count = count;
    if (rt_launch(&c->d, r) != 0) {
        st->status = RT_RENDER_ERR_LAUNCH;
        return -1;
    }
    st->launches++;
    st->rays += r->rays;
    st->cycles += r->cycles;
    st->box_busy += r->box_busy;
    st->tri_busy += r->tri_busy;
    st->mem_reqs += r->mem_reqs;
    st->mem_read_bytes += r->mem_read_bytes;
    st->mem_write_bytes += r->mem_write_bytes;
    for (uint32_t k = 0; k < RT_REG_CTR_COUNT; k++)
        st->ctr[k] += r->ctr[k];
    st->k_rays[kind] += r->rays;
    st->k_node_fetches[kind] += r->node_fetches;
    st->k_tri_fetches[kind] += r->tri_fetches;
    st->k_packets[kind] += r->packets;
    st->k_box_issues[kind] += r->box_issues;
    st->k_box_useful[kind] += r->box_useful;
    st->k_tri_issues[kind] += r->tri_issues;
    st->k_tri_useful[kind] += r->tri_useful;
    st->k_mem_bytes[kind] += (uint64_t)r->mem_read_bytes + r->mem_write_bytes;
    for (uint32_t k = 0; k < RT_REG_STENCIL_COUNT; k++) {
        st->stencil[k] += r->stencil[k];
        st->k_stencil[kind][k] += r->stencil[k];
    }
    for (uint32_t k = 0; k < RT_REG_SLOTS_COUNT; k++)
        st->slots[k] += r->slots[k];
    st->slot_stats = r->lanes >> RT_LANES_SLOT_STATS & 1u;
    st->lanes = r->lanes;
    if (r->status & (1u << RT_STATUS_ERROR)) {
        st->status = RT_RENDER_ERR_ACCEL;
        st->err_status = r->err_status;
        st->err_unit = r->err_unit;
        st->err_addr = r->err_addr;
        st->err_ray = r->err_ray;
        return -1;
    }
    rt_hal_cpu_kernel(RT_CPU_LAUNCH, 1, 0);
    return 0;
}

/* The selection weight of light i at a shading point (p, n) of `tile`:
 * 0 when the light is known to give nothing there, else the learned weight
 * of the tile once it has one, else 1 (uniform) or the light's power. */
static float light_weight(const pt_ctx *c, uint32_t i, rt_vec3 p, rt_vec3 n, uint32_t tile)
{
    const rt_fw_light *l = &c->lights[i];
    if (!rt_light_may_contribute(l, p, n))
        return 0.0f;
    if (c->sc.learned_occlusion && c->lo_ready[tile])
        return c->lo_w[(uint64_t)tile * c->sc.light_count + i];
    return c->sc.light_select == RT_LSEL_POWER ? l->power : 1.0f;
}

/* The learned weights of every tile from the estimates so far: each light's
 * mean unoccluded contribution, floored at occlusion_floor times the tile's
 * largest (so p_i > 0 wherever the light may contribute); a light not yet
 * sampled in the tile gets the largest. Tiles with nothing learned keep the
 * base weights. */
static void learn_update(pt_ctx *c)
{
    const uint32_t nl = c->sc.light_count;
    for (uint32_t t = 0; t < c->tiles; t++) {
        const float *sum = c->lo_sum + (uint64_t)t * nl;
        const uint32_t *n = c->lo_n + (uint64_t)t * nl;
        float *w = c->lo_w + (uint64_t)t * nl;
        float best = 0.0f;
        for (uint32_t i = 0; i < nl; i++)
            if (n[i] && sum[i] / (float)n[i] > best)
                best = sum[i] / (float)n[i];
        c->lo_ready[t] = best > 0.0f;
        if (!c->lo_ready[t])
            continue;
        for (uint32_t i = 0; i < nl; i++) {
            float est = n[i] ? sum[i] / (float)n[i] : best;
            w[i] = est > c->sc.occlusion_floor * best ? est : c->sc.occlusion_floor * best;
        }
    }
}

/* Russian roulette's survival probability at a vertex of albedo `alb`. */
static float rr_survival(const pt_ctx *c, const pt_path *path, const float alb[3])
{
    const float *x = c->sc.rr_of == RT_RR_OF_THROUGHPUT ? path->thr : alb;
    switch (c->sc.rr_policy) {
    case RT_RR_HALF:
        return 0.5f;
    case RT_RR_AVG:
        return clampf((x[0] + x[1] + x[2]) * (1.0f / 3.0f), 0.1f, 0.9f);
    case RT_RR_MAX: {
        float m = x[0] > x[1] ? x[0] : x[1];
        return clampf(m > x[2] ? m : x[2], 0.0f, 1.0f);
    }
    default:
        return 1.0f;
    }
}

static float eps_at(const pt_ctx *c, rt_vec3 p)
{
    float s = 1.0f, a;
    a = p.x < 0 ? -p.x : p.x;
    s = a > s ? a : s;
    a = p.y < 0 ? -p.y : p.y;
    s = a > s ? a : s;
    a = p.z < 0 ? -p.z : p.z;
    s = a > s ? a : s;
    return c->sc.ray_eps * s;
}

/* generate: the camera path of pixel p in pass `pass`. */
static void generate(const pt_ctx *c, pt_path *path, uint32_t p, uint32_t pass)
{
    const rt_fw_scene *sc = &c->sc;
    uint32_t x = p % sc->width, y = p / sc->width;
    rt_pcg_seed(&path->rng, sc->seed, p, pass);
    float sx = (float)x + rt_pcg_float(&path->rng);
    float sy = (float)y + rt_pcg_float(&path->rng);
    rt_vec3 lens = rt_v3(0.0f, 0.0f, 0.0f);
    if (sc->lens_u[0] != 0.0f || sc->lens_u[1] != 0.0f || sc->lens_u[2] != 0.0f) {
        /* a uniform point on the lens disk, by rejection (no trigonometry) */
        float a, b;
        do {
            a = 2.0f * rt_pcg_float(&path->rng) - 1.0f;
            b = 2.0f * rt_pcg_float(&path->rng) - 1.0f;
        } while (a * a + b * b > 1.0f);
        lens = rt_v3(a * sc->lens_u[0] + b * sc->lens_v[0], a * sc->lens_u[1] + b * sc->lens_v[1],
                     a * sc->lens_u[2] + b * sc->lens_v[2]);
    }
    rt_vec3 focus = rt_v3(sc->corner[0] + sx * sc->du[0] + sy * sc->dv[0],
                          sc->corner[1] + sx * sc->du[1] + sy * sc->dv[1],
                          sc->corner[2] + sx * sc->du[2] + sy * sc->dv[2]);
    path->org = rt_add(rt_v3(sc->eye[0], sc->eye[1], sc->eye[2]), lens);
    path->dir = rt_normalize(rt_sub(focus, lens));
    for (int k = 0; k < 3; k++) {
        path->thr[k] = 1.0f;
        path->rad[k] = 0.0f;
    }
    path->prev_pos = path->prev_n = rt_v3(0.0f, 0.0f, 0.0f);
    path->prev_pdf = path->prev_wsum = 0.0f;
    path->pixel = p;
    path->tile = (y / sc->tile_px) * c->tiles_x + x / sc->tile_px;
    path->depth = 0;
    path->flags = PATH_ALIVE | PATH_COUNT_EMISSION;
}

/* shade: path `path` whose segment ended with hit record h. Writes at most
 * one shadow ray (returns 1) into (*ray, *sh); updates or ends the path. */
static int shade(pt_ctx *c, pt_path *path, const uint8_t *h, uint8_t *ray, pt_shadow *sh,
                 uint32_t path_index)
{
    const rt_fw_scene *sc = &c->sc;
    path->depth++;
    uint32_t prim = rt_le32(h + 12);
    if (!RT_HIT_FLAGS_HIT(rt_le32(h + 16)) || prim >= sc->tri_count) {
        path->flags = 0;   /* left the scene: no environment light */
        return 0;
    }
    float t = ldf(h);
    const float *v = c->tris + 9 * (uint64_t)prim;
    rt_vec3 e1 = rt_v3(v[3] - v[0], v[4] - v[1], v[5] - v[2]);
    rt_vec3 e2 = rt_v3(v[6] - v[0], v[7] - v[1], v[8] - v[2]);
    rt_vec3 ng = rt_cross(e1, e2);
    float nl = rt_length(ng);
    if (!(nl > 0.0f)) {
        path->flags = 0;
        return 0;
    }
    ng = rt_scale(ng, 1.0f / nl);
    rt_vec3 pos = rt_add(path->org, rt_scale(path->dir, t));
    rt_vec3 wo = rt_neg(path->dir);
    uint32_t mi = c->mat_ids[prim] < sc->material_count ? c->mat_ids[prim] : 0;
    const rt_fw_material *m = &c->mats[mi];
    int front = rt_dot(ng, wo) > 0.0f;
    rt_vec3 nf = front ? ng : rt_neg(ng);

    /* emission: seen from the eye or through a specular chain always; after
     * a diffuse vertex only what NEE could not have sampled, or its MIS
     * share */
    if (front && !is_black(m->emission)) {
        uint32_t li = c->tri_light[prim];
        float wgt = 1.0f;
        if (!(path->flags & PATH_COUNT_EMISSION) && sc->nee && li < sc->light_count) {
            wgt = 0.0f;
            if (sc->mis && path->prev_wsum > 0.0f) {
                float psel = light_weight(c, li, path->prev_pos, path->prev_n, path->tile) /
                             path->prev_wsum;
                float pl = psel * rt_light_pdf(&c->lights[li], path->prev_pos, path->dir, t,
                                               (int)sc->sphere_mode);
                float pb = path->prev_pdf;
                wgt = pb * pb / (pb * pb + pl * pl);
            } else if (sc->mis) {
                wgt = 1.0f;   /* no light could be chosen there: BSDF sampling alone */
            }
        }
        for (int k = 0; k < 3; k++)
            path->rad[k] += wgt * path->thr[k] * m->emission[k];
    }

    int specular = rt_bsdf_is_specular(m);
    int shadow = 0;
    /* the last vertex: no BSDF-sampled continuation to share the light with */
    int last = (sc->max_depth && path->depth >= sc->max_depth) ||
               path->depth >= RT_PATH_SEGMENTS_MAX;
    if (last && !(sc->max_depth && path->depth >= sc->max_depth))
        c->st->capped++;
    path->prev_wsum = 0.0f;
    /* next event estimation */
    if (sc->nee && !specular && sc->light_count) {
        float wsum = 0.0f;
        for (uint32_t i = 0; i < sc->light_count; i++) {
            c->w[i] = light_weight(c, i, pos, nf, path->tile);
            wsum += c->w[i];
        }
        c->light_evals += sc->light_count;
        float u = rt_pcg_float(&path->rng);
        float u1 = rt_pcg_float(&path->rng), u2 = rt_pcg_float(&path->rng);
        if (wsum > 0.0f && rt_light_cdf_build(c->w, sc->light_count, c->cdf)) {
            path->prev_wsum = wsum;
            float pick_p;
            uint32_t li = rt_light_pick(c->cdf, sc->light_count, u, &pick_p);
            /* w_i / sum, not pick_p: the MIS weight of a BSDF hit on this
             * light recomputes p_i as w_i / sum, so both sides agree exactly */
            float psel = c->w[li] / wsum;
            const rt_fw_light *l = &c->lights[li];
            rt_light_sample ls;
            if (rt_light_sample_one(l, pos, nf, u1, u2, (int)sc->sphere_mode, &ls) && ls.pdf > 0.0f) {
                float f[3];
                rt_bsdf_eval(m, ng, wo, ls.wi, f);
                float cosi = rt_dot(nf, ls.wi);
                if (cosi > 0.0f && !is_black(f)) {
                    float wgt = 1.0f;
                    if (sc->mis && !ls.is_delta && !last) {
                        float pb = rt_bsdf_pdf(m, ng, wo, ls.wi, (int)sc->hemi_mode);
                        float pl = psel * ls.pdf;
                        wgt = pl * pl / (pl * pl + pb * pb);
                    }
                    float s = cosi / (ls.pdf * psel) * wgt;
                    float irr[3];
                    for (int k = 0; k < 3; k++) {
                        sh->contrib[k] = path->thr[k] * f[k] * ls.L[k] * s;
                        irr[k] = ls.L[k] * cosi / ls.pdf;
                    }
                    sh->learn = lum(irr);
                    sh->path = path_index;
                    sh->light = li;
                    /* from the offset origin to the light sample, stopping short of it */
                    rt_vec3 o = rt_add(pos, rt_scale(nf, eps_at(c, pos)));
                    rt_vec3 to = rt_sub(rt_add(pos, rt_scale(ls.wi, ls.dist)), o);
                    float len = rt_length(to);
                    write_ray(ray, o, rt_scale(to, 1.0f / len), len * (1.0f - SHADOW_SHORTEN));
                    shadow = 1;
                }
            }
        }
    }

    /* Russian roulette and the next direction */
    if (last) {
        path->flags = 0;
        return shadow;
    }
    float alb[3];
    rt_bsdf_albedo(m, alb);
    float q = rr_survival(c, path, alb);
    if (q < 1.0f) {
        if (!(rt_pcg_float(&path->rng) < q)) {
            path->flags = 0;
            return shadow;
        }
        for (int k = 0; k < 3; k++)
            path->thr[k] /= q;
    }
    float u1 = rt_pcg_float(&path->rng), u2 = rt_pcg_float(&path->rng);
    float u3 = rt_pcg_float(&path->rng);
    rt_bsdf_sample bs;
    if (!rt_bsdf_sample_dir(m, ng, wo, u1, u2, u3, (int)sc->hemi_mode, &bs)) {
        path->flags = 0;
        return shadow;
    }
    for (int k = 0; k < 3; k++)
        path->thr[k] *= bs.weight[k];
    if (is_black(path->thr)) {
        path->flags = 0;
        return shadow;
    }
    rt_vec3 side = rt_dot(bs.wi, ng) > 0.0f ? ng : rt_neg(ng);
    path->prev_pos = pos;
    path->prev_n = nf;
    path->prev_pdf = bs.specular ? 0.0f : bs.pdf;
    path->flags = PATH_ALIVE | (bs.specular ? PATH_COUNT_EMISSION : 0u);
    path->org = rt_add(pos, rt_scale(side, eps_at(c, pos)));
    path->dir = bs.wi;
    return shadow;
}

/* The histogram bin of a per-ray count (RT_RENDER_HIST_BINS). */
static uint32_t hist_bin(uint32_t v)
{
    uint32_t b = 0;
    while (v != 0 && b + 1 < RT_RENDER_HIST_BINS) {
        v >>= 1;
        b++;
    }
    return b;
}

/* A live ray (hit record h, ray `ray` of the last launch) into the
 * histograms of its kind; returns its cycles from issue to result. */
static uint32_t count_ray(rt_render_stats *st, uint32_t kind, const uint8_t *h, uint32_t ray)
{
    uint32_t cycles = rt_hal_ray_cycles(ray);
    st->hist_nodes[kind][hist_bin(rt_le32(h + 20))]++;
    st->hist_tri_tests[kind][hist_bin(rt_le32(h + 28))]++;
    st->hist_cycles[kind][hist_bin(cycles)]++;
    return cycles;
}

/* The host's ray dump (rt_hal_ray_done) of ray `ray` of the last launch,
 * when it asked for rays of this kind. */
static void dump_ray(const pt_ctx *c, uint32_t kind, uint32_t pass, uint32_t bounce, uint32_t pixel,
                     uint32_t ray, uint32_t rays_addr, uint32_t hits_addr)
{
    if (!(c->dump_kinds >> kind & 1u))
        return;
    rt_hal_ray_info info = {kind, pass, bounce, pixel, c->st->launches - 1u, ray, c->d.any_hit,
                            rays_addr + 32u * ray, hits_addr + 32u * ray};
    rt_hal_ray_done(&info);
}

/* One pass: every pixel's path to its end. */
static int render_pass(pt_ctx *c, uint32_t pass, pt_path *paths, uint32_t *live, uint8_t *rays,
                       uint8_t *hits, uint8_t *srays, uint8_t *shits, pt_shadow *shadows,
                       uint32_t *heat, uint32_t rays_addr, uint32_t hits_addr, uint32_t srays_addr,
                       uint32_t shits_addr)
{
    const rt_fw_scene *sc = &c->sc;
    rt_render_stats *st = c->st;
    const uint32_t npix = sc->width * sc->height;
    const int stencil = sc->wavefront == RT_WAVE_STENCIL;
    rt_launch_result r;

    for (uint32_t p = 0; p < npix; p++) {
        generate(c, &paths[p], p, pass);
        live[p] = p;
    }
    rt_hal_cpu_kernel(RT_CPU_RAYGEN, npix, 0);
    uint32_t nlive = npix;
    for (uint32_t bounce = 0; nlive > 0; bounce++) {
        /* extend */
        uint32_t slots = stencil ? npix : nlive;
        if (stencil) {
            for (uint32_t p = 0; p < npix; p++) {
                if (paths[p].flags & PATH_ALIVE)
                    write_ray(rays + 32ull * p, paths[p].org, paths[p].dir, u2f(0x7f800000u));
                else
                    write_masked_ray(rays + 32ull * p);
                shadows[p].path = PT_NO_PATH;
            }
            rt_hal_cpu_kernel(RT_CPU_STENCIL, npix, 0);
        } else {
            for (uint32_t j = 0; j < nlive; j++)
                write_ray(rays + 32ull * j, paths[live[j]].org, paths[live[j]].dir,
                          u2f(0x7f800000u));
            rt_hal_cpu_kernel(RT_CPU_RAY_RECORDS, nlive, 0);
        }
        c->d.ray_base = rays_addr;
        c->d.hit_base = hits_addr;
        if (launch(c, 0, 0, slots, &r) != 0)
            return -1;
        uint32_t b = bounce < RT_RENDER_BOUNCES ? bounce : RT_RENDER_BOUNCES - 1;
        st->extend_rays += nlive;
        st->masked_rays += slots - nlive;
        st->b_slots[b] += slots;
        st->b_live[b] += nlive;
        st->b_cycles[b] += r.cycles;
        st->b_box_busy[b] += r.box_busy;
        st->b_tri_busy[b] += r.tri_busy;
        st->b_rays[b] += r.rays;
        st->b_node_fetches[b] += r.node_fetches;
        for (uint32_t k = 0; k < RT_PKG_STEP_KINDS; k++) {
            st->b_sched_passes[b] += r.stencil[k];
            st->b_sched_enabled[b] += r.stencil[RT_PKG_STEP_KINDS + k];
        }
        st->b_mem_bytes[b] += (uint64_t)r.mem_read_bytes + r.mem_write_bytes;
        st->b_box_issues[b] += r.box_issues;
        st->b_box_useful[b] += r.box_useful;
        st->b_tri_issues[b] += r.tri_issues;
        st->b_tri_useful[b] += r.tri_useful;
        st->b_nodes[b] += r.ctr[RT_TRAV_CTR_INDEX(nodes)];
        st->b_tri_tests[b] += r.ctr[RT_TRAV_CTR_INDEX(tri_tests)];
        if (bounce + 1 > st->deepest)
            st->deepest = bounce + 1;
        /* the live rays' own counters: histograms, and the camera rays' heatmap */
        for (uint32_t j = 0; j < nlive; j++) {
            uint32_t slot = stencil ? live[j] : j;
            const uint8_t *h = hits + 32ull * slot;
            const uint32_t kind = bounce == 0 ? RT_RAY_CAMERA : RT_RAY_SECONDARY;
            uint32_t cycles = count_ray(st, kind, h, slot);
            dump_ray(c, kind, pass, bounce, paths[live[j]].pixel, slot, rays_addr, hits_addr);
            if (bounce == 0) {
                uint32_t px = paths[live[j]].pixel;
                heat[3ull * px] += rt_le32(h + 20);
                heat[3ull * px + 1] += rt_le32(h + 28);
                heat[3ull * px + 2] += cycles;
            }
        }

        /* shade, in ascending path order under both schemes (the stencil's
         * shadow lanes were marked empty with its ray records) */
        uint32_t nshadow = 0;
        for (uint32_t j = 0; j < nlive; j++) {
            uint32_t pi = live[j];
            uint32_t slot = stencil ? pi : j;
            uint32_t ss = stencil ? pi : nshadow;
            if (shade(c, &paths[pi], hits + 32ull * slot, srays + 32ull * ss, &shadows[ss], pi))
                nshadow++;
        }
        rt_hal_cpu_kernel(RT_CPU_SHADE, nlive, c->light_evals);
        c->light_evals = 0;

        /* connect */
        if (nshadow > 0) {
            uint32_t sslots = stencil ? npix : nshadow;
            if (stencil) {
                for (uint32_t p = 0; p < npix; p++)
                    if (shadows[p].path == PT_NO_PATH)
                        write_masked_ray(srays + 32ull * p);
                rt_hal_cpu_kernel(RT_CPU_STENCIL, npix, 0);
            }
            c->d.ray_base = srays_addr;
            c->d.hit_base = shits_addr;
            if (launch(c, 1, c->shadow_closest ? 0u : 1u, sslots, &r) != 0)
                return -1;
            st->shadow_rays += nshadow;
            st->masked_rays += sslots - nshadow;
            for (uint32_t s = 0; s < sslots; s++) {
                const pt_shadow *sh = &shadows[s];
                if (sh->path == PT_NO_PATH)
                    continue;
                const uint8_t *h = shits + 32ull * s;
                count_ray(st, RT_RAY_SHADOW, h, s);
                dump_ray(c, RT_RAY_SHADOW, pass, bounce, paths[sh->path].pixel, s, srays_addr, shits_addr);
                int visible = !RT_HIT_FLAGS_HIT(rt_le32(h + 16));
                if (!visible && c->shadow_closest) {
                    uint32_t prim = rt_le32(h + 12);
                    visible = prim < sc->tri_count && c->tri_light[prim] == sh->light;
                }
                pt_path *path = &paths[sh->path];
                if (visible)
                    for (int k = 0; k < 3; k++)
                        path->rad[k] += sh->contrib[k];
                if (sc->learned_occlusion) {
                    uint64_t e = (uint64_t)path->tile * sc->light_count + sh->light;
                    c->lo_n[e]++;
                    if (visible)
                        c->lo_sum[e] += sh->learn;
                }
            }
            rt_hal_cpu_kernel(RT_CPU_SHADOW, nshadow, sslots - nshadow);
        }

        /* the live paths of the next bounce */
        uint32_t n = 0;
        for (uint32_t j = 0; j < nlive; j++)
            if (paths[live[j]].flags & PATH_ALIVE)
                live[n++] = live[j];
        rt_hal_cpu_kernel(RT_CPU_COMPACTION, nlive, 0);
        nlive = n;
    }
    return 0;
}

/* The scene's execution fields: only MODE's execution fields, packets of 4,
 * 8 or 16 rays, the other schemes' width code 0 except simd's (4 to 32). */
static int exec_mode_ok(uint32_t m)
{
    const uint32_t fields = RT_MODE_FIELD(EXEC) | RT_MODE_FIELD(PACKET_WCODE) |
                            RT_MODE_FIELD(SIMD_RULE) | RT_MODE_FIELD(SIMD_REFILL);
    const uint32_t exec = RT_MODE_GET(m, EXEC), wcode = RT_MODE_GET(m, PACKET_WCODE);
    if ((m & ~fields) != 0)
        return 0;
    if (exec == RT_MODE_EXEC_SIMD)
        return 1;
    return (exec == RT_MODE_EXEC_PACKET ? wcode <= 2 : wcode == 0) &&
           RT_MODE_GET(m, SIMD_RULE) == 0 && RT_MODE_GET(m, SIMD_REFILL) == 0;
}

int rt_render(uint32_t scene_addr, rt_render_stats *st)
{
    uint8_t *mem = rt_hal_mem();
    uint32_t mem_size = rt_hal_mem_size();
    for (size_t i = 0; i < sizeof *st; i++)
        ((uint8_t *)st)[i] = 0;
    if ((uint64_t)scene_addr + sizeof(rt_fw_scene) > mem_size) {
        st->status = RT_RENDER_ERR_SCENE;
        return -1;
    }
    pt_ctx c;
    for (size_t i = 0; i < sizeof c; i++)
        ((uint8_t *)&c)[i] = 0;
    rt_fw_scene *sc = &c.sc;
    for (size_t i = 0; i < sizeof *sc; i++)
        ((uint8_t *)sc)[i] = mem[scene_addr + i];
    uint64_t npix = (uint64_t)sc->width * sc->height;
    if (sc->magic != RT_SCENE_MAGIC || sc->version != RT_SCENE_VERSION || sc->tri_count == 0 ||
        npix == 0 || npix > RT_RENDER_MAX_PIXELS || sc->spp == 0 || sc->material_count == 0 ||
        sc->tile_px == 0 || !(sc->occlusion_floor > 0.0f && sc->occlusion_floor <= 1.0f) ||
        !(sc->ray_eps >= 0.0f) || !exec_mode_ok(sc->exec_mode) ||
        (uint64_t)sc->tris_addr + 36ull * sc->tri_count > mem_size ||
        (uint64_t)sc->mat_ids_addr + 4ull * sc->tri_count > mem_size ||
        (uint64_t)sc->tri_light_addr + 4ull * sc->tri_count > mem_size ||
        (uint64_t)sc->materials_addr + sizeof(rt_fw_material) * sc->material_count > mem_size ||
        (uint64_t)sc->lights_addr + sizeof(rt_fw_light) * sc->light_count > mem_size ||
        (uint64_t)sc->fb_addr + 12ull * npix > mem_size ||
        (uint64_t)sc->heap_addr + sc->heap_bytes > mem_size) {
        st->status = RT_RENDER_ERR_SCENE;
        return -1;
    }
    heap_t heap = {mem, sc->heap_addr, sc->heap_addr + sc->heap_bytes};
    c.mem = mem;
    c.st = st;
    c.dump_kinds = rt_hal_dump_kinds();

    /* ---- BVH ---- */
    rt_bvh_build_cfg bc;
    rt_bvh_build_cfg_for(&bc, sc->arity, sc->bins, sc->leaf_max);
    size_t scratch_bytes = rt_bvh_build_scratch_bytes(sc->tri_count, &bc);
    size_t image_cap = rt_bvh_image_bytes_max(sc->tri_count, &bc);
    uint32_t image = heap_alloc(&heap, image_cap);
    uint32_t scratch_mark = heap.next;
    uint32_t scratch = heap_alloc(&heap, scratch_bytes);
    if (!image || !scratch) {
        st->status = RT_RENDER_ERR_MEMORY;
        return -1;
    }
    rt_bvh_build_stats bs;
    if (rt_bvh_build((const float *)(const void *)(mem + sc->tris_addr), sc->tri_count, &bc,
                     mem + scratch, scratch_bytes, mem + image, image_cap, &bs) != 0) {
        st->status = RT_RENDER_ERR_BVH;
        return -1;
    }
    heap.next = scratch_mark;   /* the scratch is free again */
    st->bvh_nodes = bs.node_count;
    st->bvh_bytes = (uint32_t)bs.image_bytes;
    rt_hal_cpu_kernel(RT_CPU_BVH_BUILD, sc->tri_count, 0);

    /* ---- buffers ---- */
    c.tiles_x = (sc->width + sc->tile_px - 1) / sc->tile_px;
    c.tiles = c.tiles_x * ((sc->height + sc->tile_px - 1) / sc->tile_px);
    uint64_t lo_entries = sc->learned_occlusion ? (uint64_t)c.tiles * sc->light_count : 0;
    uint32_t paths = heap_alloc(&heap, sizeof(pt_path) * npix);
    uint32_t live = heap_alloc(&heap, 4 * npix);
    uint32_t rays = heap_alloc(&heap, 32 * npix), hits = heap_alloc(&heap, 32 * npix);
    uint32_t srays = heap_alloc(&heap, 32 * npix), shits = heap_alloc(&heap, 32 * npix);
    uint32_t shadows = heap_alloc(&heap, sizeof(pt_shadow) * npix);
    uint32_t w = heap_alloc(&heap, 4ull * sc->light_count + 4);
    uint32_t cdf = heap_alloc(&heap, 4ull * sc->light_count + 4);
    uint32_t lo_sum = heap_alloc(&heap, 4 * lo_entries + 4), lo_w = heap_alloc(&heap, 4 * lo_entries + 4);
    uint32_t lo_n = heap_alloc(&heap, 4 * lo_entries + 4), lo_ready = heap_alloc(&heap, 4ull * c.tiles);
    uint32_t spill = heap_alloc(&heap, SPILL_SLOTS * SPILL_STRIDE);
    uint32_t heat = heap_alloc(&heap, 12 * npix);
    if (!paths || !live || !rays || !hits || !srays || !shits || !shadows || !w || !cdf ||
        !lo_sum || !lo_w || !lo_n || !lo_ready || !spill || !heat) {
        st->status = RT_RENDER_ERR_MEMORY;
        return -1;
    }
    c.tris = (const float *)(const void *)(mem + sc->tris_addr);
    c.mat_ids = (const uint32_t *)(const void *)(mem + sc->mat_ids_addr);
    c.tri_light = (const uint32_t *)(const void *)(mem + sc->tri_light_addr);
    c.mats = (const rt_fw_material *)(const void *)(mem + sc->materials_addr);
    c.lights = (const rt_fw_light *)(const void *)(mem + sc->lights_addr);
    c.w = (float *)(void *)(mem + w);
    c.cdf = (float *)(void *)(mem + cdf);
    c.lo_sum = (float *)(void *)(mem + lo_sum);
    c.lo_w = (float *)(void *)(mem + lo_w);
    c.lo_n = (uint32_t *)(void *)(mem + lo_n);
    c.lo_ready = (uint32_t *)(void *)(mem + lo_ready);
    for (uint64_t i = 0; i < lo_entries; i++) {
        c.lo_sum[i] = 0.0f;
        c.lo_w[i] = 0.0f;
        c.lo_n[i] = 0;
    }
    for (uint32_t t = 0; t < c.tiles; t++)
        c.lo_ready[t] = 0;
    for (uint32_t i = 0; i < sc->light_count; i++)
        if (c.lights[i].type == RT_LIGHT_SPHERE)
            c.shadow_closest = 1;
    uint8_t *fb = mem + sc->fb_addr;
    for (uint64_t i = 0; i < 3 * npix; i++)
        stf(fb + 4 * i, 0.0f);
    uint32_t *heat_px = (uint32_t *)(void *)(mem + heat);
    for (uint64_t i = 0; i < 3 * npix; i++)
        heat_px[i] = 0;
    st->heat_addr = heat;

    rt_launch_desc *d = &c.d;
    d->scheme = sc->scheme;
    d->short_k = sc->short_k;
    d->arity = sc->arity;
    d->node_base = image + rt_le32(mem + image + 20);    /* header: node_offset */
    d->node_count = rt_le32(mem + image + 12);
    d->tri_base = image + rt_le32(mem + image + 24);     /* header: tri_offset */
    d->tri_count = rt_le32(mem + image + 16);
    d->spill_base = spill;
    d->spill_stride = SPILL_STRIDE;
    d->stack_onchip = sc->stack_onchip;
    d->stack_capacity = sc->stack_capacity;
    d->max_visits = sc->max_visits;
    d->exec_mode = sc->exec_mode;
    d->pass_switch = sc->pass_switch;

    pt_path *pp = (pt_path *)(void *)(mem + paths);
    rt_hal_cpu_kernel(RT_CPU_SETUP, (uint32_t)npix,
                      (uint32_t)(sc->light_count + c.tiles + lo_entries));
    for (uint32_t pass = 0; pass < sc->spp; pass++) {
        if (render_pass(&c, pass, pp, (uint32_t *)(void *)(mem + live), mem + rays, mem + hits,
                        mem + srays, mem + shits, (pt_shadow *)(void *)(mem + shadows), heat_px,
                        rays, hits, srays, shits) != 0)
            return -1;
        /* accumulate */
        for (uint64_t p = 0; p < npix; p++)
            for (int k = 0; k < 3; k++)
                stf(fb + 12 * p + 4 * k, ldf(fb + 12 * p + 4 * k) + pp[p].rad[k]);
        st->passes = pass + 1;
        if (sc->learned_occlusion)
            learn_update(&c);
        rt_hal_cpu_kernel(RT_CPU_ACCUMULATE, (uint32_t)npix, (uint32_t)lo_entries);
        if (rt_hal_pass_done(st->passes) != 0)
            break;
    }
    return 0;
}
