/*
 * test_isect - the C model's intersection units are correct intersectors,
 * not merely self-consistent:
 *   - watertight: rays through the shared edge of two triangles, and rays
 *     from inside closed meshes aimed at their edges and vertices, never
 *     slip through;
 *   - degenerate (zero-area) triangles never hit;
 *   - the box test is conservative against a double-precision slab test and
 *     handles axis-parallel rays, origins inside and grazing rays;
 *   - the triangle test agrees with a double-precision reference wherever
 *     the answer is not within rounding of an edge;
 *   - the box test never culls a triangle's hit: the bounding box of a hit
 *     triangle, tested with tmax = the hit's t, hits with tnear <= t (also
 *     for rays that start just off the plane of a large triangle, where t is
 *     least accurate).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rt_isect.h"
#include "rt_testgen.h"

static uint32_t fb(float f) { return rt_float_to_bits(f); }
static float bf(uint32_t u) { return rt_bits_to_float(u); }

static rt_ray make_ray(const float org[3], const float dir[3])
{
    rt_ray r;
    for (int k = 0; k < 3; k++) {
        r.org[k] = fb(org[k]);
        r.dir[k] = fb(dir[k]);
    }
    r.tmin = 0;
    r.tmax = RT_F32_POS_INF;
    return r;
}

static rt_tri make_tri(const float *a, const float *b, const float *c)
{
    rt_tri t;
    for (int k = 0; k < 3; k++) {
        t.v[0][k] = fb(a[k]);
        t.v[1][k] = fb(b[k]);
        t.v[2][k] = fb(c[k]);
    }
    return t;
}

static int hits(const rt_ray_prep *p, const float *a, const float *b, const float *c)
{
    rt_tri t = make_tri(a, b, c);
    return rt_tri_test(p, &t).hit;
}

static void lerp3(const float *a, const float *b, float s, float *out)
{
    for (int k = 0; k < 3; k++)
        out[k] = a[k] + (b[k] - a[k]) * s;
}

/* Two triangles of a parallelogram share the diagonal v0-v2; rays from the
 * front aimed at points of that diagonal must hit one of them. */
static void test_shared_edge(rt_suite *s, rt_rng *r, int n)
{
    for (int i = 0; i < n; i++) {
        float p[3], a[3], b[3], v1[3], v2[3], v3[3], nrm[3], org[3], dir[3], target[3];
        for (int k = 0; k < 3; k++) {
            p[k] = rt_rng_float(r, -2, 2);
            a[k] = rt_rng_float(r, -1, 1);
            b[k] = rt_rng_float(r, -1, 1);
        }
        for (int k = 0; k < 3; k++) {
            v1[k] = p[k] + a[k];
            v3[k] = p[k] + b[k];
            v2[k] = p[k] + a[k] + b[k];
        }
        nrm[0] = a[1] * b[2] - a[2] * b[1];
        nrm[1] = a[2] * b[0] - a[0] * b[2];
        nrm[2] = a[0] * b[1] - a[1] * b[0];
        float len = sqrtf(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (len < 0.05f)
            continue;   /* nearly degenerate parallelogram */
        lerp3(p, v2, rt_rng_float(r, 0.02f, 0.98f), target);
        float side = rt_rng_below(r, 2) ? 1.0f : -1.0f;
        for (int k = 0; k < 3; k++) {
            org[k] = target[k] + side * nrm[k] / len * 3.0f + rt_rng_float(r, -1, 1);
            dir[k] = target[k] - org[k];
        }
        rt_ray ray = make_ray(org, dir);
        rt_ray_prep prep = rt_ray_setup(&ray);
        int h = hits(&prep, p, v1, v2) + hits(&prep, p, v2, v3);
        rt_check(s, h >= 1, "shared edge: ray org %a %a %a dir %a %a %a slipped through", org[0],
                 org[1], org[2], dir[0], dir[1], dir[2]);
    }
}

/* Closed meshes: from a point inside, every ray leaves through at least one
 * face, also when aimed exactly at a vertex or along to an edge point. */
static const int tet_faces[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
static const int oct_faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

static void test_closed_mesh(rt_suite *s, rt_rng *r, int n, int octa)
{
    for (int i = 0; i < n; i++) {
        float v[6][3], org[3] = {0, 0, 0}, dir[3], target[3];
        int nv = octa ? 6 : 4, nf = octa ? 8 : 4;
        const int(*faces)[3] = octa ? oct_faces : tet_faces;
        float c[3];
        for (int k = 0; k < 3; k++)
            c[k] = rt_rng_float(r, -2, 2);
        if (octa) {
            /* a jittered octahedron: +-x, +-y, +-z around c */
            for (int j = 0; j < 6; j++)
                for (int k = 0; k < 3; k++)
                    v[j][k] = c[k] + ((j / 2 == k) ? ((j % 2) ? -1.0f : 1.0f) : 0.0f) *
                                         rt_rng_float(r, 0.5f, 1.5f) +
                              rt_rng_float(r, -0.1f, 0.1f);
        } else {
            static const float base[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
            for (int j = 0; j < 4; j++)
                for (int k = 0; k < 3; k++)
                    v[j][k] = c[k] + base[j][k] * rt_rng_float(r, 0.5f, 1.5f);
        }
        /* origin: a convex combination with weights well away from 0 */
        float wsum = 0, w[6];
        for (int j = 0; j < nv; j++)
            wsum += (w[j] = rt_rng_float(r, 0.2f, 1.0f));
        for (int j = 0; j < nv; j++)
            for (int k = 0; k < 3; k++)
                org[k] += v[j][k] * (w[j] / wsum);
        int kind = (int)rt_rng_below(r, 3);
        int f = (int)rt_rng_below(r, (uint32_t)nf), e = (int)rt_rng_below(r, 3);
        const float *va = v[faces[f][e]], *vb = v[faces[f][(e + 1) % 3]];
        if (kind == 0)
            lerp3(va, va, 0, target);                       /* a vertex */
        else if (kind == 1)
            lerp3(va, vb, rt_rng_float(r, 0, 1), target);   /* an edge point */
        else
            for (int k = 0; k < 3; k++)                      /* anywhere */
                target[k] = org[k] + rt_rng_float(r, -1, 1);
        for (int k = 0; k < 3; k++)
            dir[k] = target[k] - org[k];
        rt_ray ray = make_ray(org, dir);
        rt_ray_prep prep = rt_ray_setup(&ray);
        int h = 0;
        for (int j = 0; j < nf; j++)
            h += hits(&prep, v[faces[j][0]], v[faces[j][1]], v[faces[j][2]]);
        rt_check(s, h >= 1, "%s (aim kind %d): ray org %a %a %a dir %a %a %a escaped",
                 octa ? "octahedron" : "tetrahedron", kind, org[0], org[1], org[2], dir[0], dir[1],
                 dir[2]);
    }
}

/* Zero-area triangles: repeated vertices, or three points on one line with
 * exactly representable coordinates; rays aimed at them never hit. */
static void test_degenerate(rt_suite *s, rt_rng *r, int n)
{
    for (int i = 0; i < n; i++) {
        float p[3], d[3], a[3], b[3], c[3], target[3], org[3], dir[3];
        for (int k = 0; k < 3; k++) {
            p[k] = (float)((int)rt_rng_below(r, 64) - 32) / 8.0f;
            d[k] = (float)((int)rt_rng_below(r, 32) - 16) / 16.0f;
        }
        int kind = i % 3;
        for (int k = 0; k < 3; k++) {
            a[k] = p[k];
            b[k] = kind == 0 ? p[k] : p[k] + d[k];           /* kind 0: a == b */
            c[k] = kind == 2 ? p[k] : p[k] + 2.0f * d[k];    /* kind 2: a == b + ... collinear */
            if (kind == 2)
                b[k] = p[k];                                 /* all three equal */
        }
        lerp3(a, c, rt_rng_float(r, 0, 1), target);
        for (int k = 0; k < 3; k++) {
            org[k] = rt_rng_float(r, -4, 4);
            dir[k] = target[k] - org[k];
        }
        rt_ray ray = make_ray(org, dir);
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_check(s, !hits(&prep, a, b, c) && !hits(&prep, c, b, a),
                 "degenerate kind %d hit: v %a %a %a / %a %a %a / %a %a %a", kind, a[0], a[1], a[2],
                 b[0], b[1], b[2], c[0], c[1], c[2]);
    }
}

/* Double-precision slab test on the exact reciprocal; a ray in a slab plane
 * is unconstrained on that axis, as in the model. */
static int ref_box_hit(const rt_ray *ray, const rt_box *box)
{
    double tn = bf(ray->tmin), tf = bf(ray->tmax);
    for (int k = 0; k < 3; k++) {
        double o = bf(ray->org[k]), d = bf(ray->dir[k]);
        double lo = bf(box->lo[k]), hi = bf(box->hi[k]);
        if (d == 0.0) {
            if (o < lo || o > hi)
                return 0;
            continue;
        }
        double t0 = (lo - o) / d, t1 = (hi - o) / d;
        tn = fmax(tn, fmin(t0, t1));
        tf = fmin(tf, fmax(t0, t1));
    }
    return tn <= tf;
}

static void test_box(rt_suite *s, rt_rng *r, int n, uint64_t *conservative, uint64_t *exact_miss)
{
    for (int i = 0; i < n; i++) {
        rt_ray ray;
        rt_box box;
        rt_gen_box_case(r, (uint64_t)i % (RT_BOX_FAMILIES - 1), &ray, &box); /* finite families */
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_box_result got = rt_box_test(&prep, &box);
        if (ref_box_hit(&ray, &box)) {
            (*conservative)++;
            rt_check(s, got.hit, "box miss where the exact test hits: org %08x %08x %08x dir "
                     "%08x %08x %08x", ray.org[0], ray.org[1], ray.org[2], ray.dir[0],
                     ray.dir[1], ray.dir[2]);
        } else {
            /* a clear miss (shrink the box by 1e-3 of its size) must be a miss */
            rt_box grown = box;
            for (int k = 0; k < 3; k++) {
                float lo = bf(box.lo[k]), hi = bf(box.hi[k]), m = 1e-3f * (hi - lo) + 1e-3f;
                grown.lo[k] = fb(lo - m);
                grown.hi[k] = fb(hi + m);
            }
            if (!ref_box_hit(&ray, &grown)) {
                (*exact_miss)++;
                rt_check(s, !got.hit, "box hit where the exact test clearly misses: org %08x "
                         "%08x %08x dir %08x %08x %08x", ray.org[0], ray.org[1], ray.org[2],
                         ray.dir[0], ray.dir[1], ray.dir[2]);
            }
        }
    }
}

static void test_box_directed(rt_suite *s)
{
    const float lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    rt_box box;
    for (int k = 0; k < 3; k++) {
        box.lo[k] = fb(lo[k]);
        box.hi[k] = fb(hi[k]);
    }
    struct {
        const char *what;
        float org[3], dir[3];
        int hit;
        float tnear;
    } cases[] = {
        {"parallel to x and y slabs, inside them", {0.5f, -0.5f, -5}, {0, 0, 1}, 1, 4},
        {"parallel to x and y slabs, -0 components", {0.5f, -0.5f, -5}, {-0.0f, -0.0f, 1}, 1, 4},
        {"parallel to the x slab, outside it", {1.5f, 0, -5}, {0, 0, 1}, 0, 0},
        {"parallel to the x slab, outside it, -0", {-1.5f, 0, -5}, {-0.0f, 0, 1}, 0, 0},
        {"origin inside", {0.25f, 0.5f, -0.75f}, {0.3f, -0.2f, 0.9f}, 1, 0},
        {"origin inside, axis-parallel", {0.25f, 0.5f, -0.75f}, {0, 0, -1}, 1, 0},
        {"origin on the lo face, moving in", {-1, 0, 0}, {1, 0, 0}, 1, 0},
        {"origin on the hi face, moving out", {1, 0, 0}, {1, 0, 0}, 1, 0},
        {"grazing the top face (origin in its plane)", {-5, 1, 0.5f}, {1, 0, 0}, 1, 4},
        {"grazing the bottom face", {0.5f, -1, -7}, {0, 0, 1}, 1, 6},
        {"along an edge of the box", {-5, 1, 1}, {1, 0, 0}, 1, 4},
        {"through a corner", {-2, -2, -2}, {1, 1, 1}, 1, 1},
        {"just past a corner (entry through the x and y faces)", {-2, -2, -2}, {1, 1, 1.01f}, 1, 1},
        {"box behind the ray", {0, 0, 5}, {0, 0, 1}, 0, 0},
        {"missing diagonally", {-2, 2.5f, 0}, {1, 0.2f, 0}, 0, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rt_ray ray = make_ray(cases[i].org, cases[i].dir);
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_box_result got = rt_box_test(&prep, &box);
        int ok = got.hit == cases[i].hit;
        /* The entry distance is that of the box grown by 2^-18 of its largest
         * offset from the origin (at most 7 here): below the exact entry, by
         * less than 2^-12. */
        if (ok && cases[i].hit)
            ok = bf(got.tnear) <= cases[i].tnear && bf(got.tnear) >= cases[i].tnear - 0x1p-12f;
        rt_check(s, ok, "box: %s: hit %d tnear %.9g (expected %d, %g)", cases[i].what, got.hit,
                 bf(got.tnear), cases[i].hit, cases[i].tnear);
    }
}

/* Moller-Trumbore in double: barycentrics (b1, b2) and t. */
static int ref_tri(const rt_ray *ray, const rt_tri *tri, double *t, double *b1, double *b2,
                   double *bmin, double *cond)
{
    double o[3], d[3], v[3][3], e1[3], e2[3], pv[3], tv[3], qv[3];
    for (int k = 0; k < 3; k++) {
        o[k] = bf(ray->org[k]);
        d[k] = bf(ray->dir[k]);
        for (int j = 0; j < 3; j++)
            v[j][k] = bf(tri->v[j][k]);
    }
    for (int k = 0; k < 3; k++) {
        e1[k] = v[1][k] - v[0][k];
        e2[k] = v[2][k] - v[0][k];
        tv[k] = o[k] - v[0][k];
    }
    pv[0] = d[1] * e2[2] - d[2] * e2[1];
    pv[1] = d[2] * e2[0] - d[0] * e2[2];
    pv[2] = d[0] * e2[1] - d[1] * e2[0];
    double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
    if (fabs(det) < 1e-9)
        return 0;
    *b1 = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) / det;
    qv[0] = tv[1] * e1[2] - tv[2] * e1[1];
    qv[1] = tv[2] * e1[0] - tv[0] * e1[2];
    qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
    *b2 = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
    *t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
    *bmin = fmin(fmin(*b1, *b2), 1.0 - *b1 - *b2);
    /* conditioning: |det| relative to |e1| |e2| |d| (thin or grazing triangles
     * lose precision in binary32; their hit/miss answer is still checked) */
    double n1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    double n2 = sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
    double nd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    *cond = fabs(det) / (n1 * n2 * nd);
    return 1;
}

static void test_tri_reference(rt_suite *s, rt_rng *r, int n, uint64_t *inside, uint64_t *outside)
{
    for (int i = 0; i < n; i++) {
        rt_ray ray;
        rt_tri tri;
        rt_gen_tri_case(r, (uint64_t)(i % 2), &ray, &tri); /* inside-aimed and random */
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_tri_result got = rt_tri_test(&prep, &tri);
        double t, b1, b2, bmin, cond;
        if (!ref_tri(&ray, &tri, &t, &b1, &b2, &bmin, &cond))
            continue;
        double tmin = bf(ray.tmin), tmax = bf(ray.tmax);
        const double m = 1e-4;
        if (bmin > m && t > tmin + m && t < tmax - m) {
            (*inside)++;
            double tol = cond > 1e-2 ? 1e-4 : 1e-2;
            int ok = got.hit && fabs(bf(got.t) - t) <= tol * fabs(t) + 1e-6 &&
                     fabs(bf(got.u) - b1) <= tol && fabs(bf(got.v) - b2) <= tol;
            rt_check(s, ok, "tri: expected hit t %.9g u %.9g v %.9g, got hit %d t %.9g u %.9g v %.9g",
                     t, b1, b2, got.hit, bf(got.t), bf(got.u), bf(got.v));
        } else if (bmin < -m || t < tmin - m || t > tmax + m) {
            (*outside)++;
            rt_check(s, !got.hit, "tri: expected miss (bmin %.3g, t %.6g), got hit t %.9g", bmin, t,
                     bf(got.t));
        }
    }
}

static void test_tri_directed(rt_suite *s)
{
    const float a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
    struct {
        const char *what;
        float org[3], dir[3];
        int hit;
    } cases[] = {
        {"through the interior", {0.25f, 0.25f, 1}, {0, 0, -1}, 1},
        {"from behind (two-sided)", {0.25f, 0.25f, -1}, {0, 0, 1}, 1},
        {"through vertex a", {0, 0, 1}, {0, 0, -1}, 1},
        {"through vertex b", {1, 0, 1}, {0, 0, -1}, 1},
        {"through the midpoint of edge bc", {0.5f, 0.5f, 1}, {0, 0, -1}, 1},
        {"through edge ab, oblique", {0.5f, -1, 1}, {0, 1, -1}, 1},
        {"just outside edge bc", {0.5f, 0.5000001f, 1}, {0, 0, -1}, 0},
        {"in the triangle's plane (grazing)", {-1, 0.25f, 0}, {1, 0, 0}, 0},
        {"pointing away", {0.25f, 0.25f, 1}, {0, 0, 1}, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rt_ray ray = make_ray(cases[i].org, cases[i].dir);
        rt_ray_prep prep = rt_ray_setup(&ray);
        int h = hits(&prep, a, b, c);
        rt_check(s, h == cases[i].hit, "tri: %s: hit %d, expected %d", cases[i].what, h,
                 cases[i].hit);
    }
    /* hit point and barycentrics on an exact case */
    rt_ray ray = make_ray((float[3]){0.25f, 0.5f, 2}, (float[3]){0, 0, -1});
    rt_ray_prep prep = rt_ray_setup(&ray);
    rt_tri tri = make_tri(a, b, c);
    rt_tri_result res = rt_tri_test(&prep, &tri);
    rt_check(s, res.hit && res.t == fb(2.0f) && res.u == fb(0.25f) && res.v == fb(0.5f),
             "tri: exact case t %g u %g v %g", bf(res.t), bf(res.u), bf(res.v));
}

/* The box of a hit triangle, tested with tmax = t, must hit, entry <= t. */
static void test_box_bounds_tri(rt_suite *s, rt_rng *r, int n, uint64_t *hits_checked)
{
    for (int i = 0; i < n; i++) {
        rt_ray ray;
        rt_tri tri;
        if (i % 2 == 0) {
            rt_gen_tri_case(r, (uint64_t)i / 2, &ray, &tri);
        } else {
            /* A large triangle in a random plane and an origin a little off
             * it, aimed at a point of the triangle at a shallow angle. */
            float c[3], e1[3], e2[3], nrm[3], p[3], o[3], d[3];
            for (int k = 0; k < 3; k++) {
                c[k] = rt_rng_float(r, -4, 4);
                e1[k] = rt_rng_float(r, -2, 2);
                e2[k] = rt_rng_float(r, -2, 2);
            }
            nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
            nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
            nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
            float len = sqrtf(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
            if (len < 1e-3f)
                continue;
            float a = rt_rng_float(r, 0, 1), b = rt_rng_float(r, 0, 1 - a);
            float q = rt_rng_float(r, 0, 1), w = rt_rng_float(r, 0, 1 - q);
            float h = powf(10.0f, rt_rng_float(r, -5, -1));
            for (int k = 0; k < 3; k++) {
                p[k] = c[k] + a * e1[k] + b * e2[k];
                o[k] = c[k] + q * e1[k] + w * e2[k] + h * nrm[k] / len;
                d[k] = p[k] - o[k];
            }
            ray = make_ray(o, d);
            float v1[3], v2[3];
            for (int k = 0; k < 3; k++) {
                v1[k] = c[k] + e1[k];
                v2[k] = c[k] + e2[k];
            }
            tri = make_tri(c, v1, v2);
        }
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_tri_result tr = rt_tri_test(&prep, &tri);
        if (!tr.hit)
            continue;
        rt_box box;
        for (int k = 0; k < 3; k++) {
            float lo = bf(tri.v[0][k]), hi = lo;
            for (int v = 1; v < 3; v++) {
                lo = fminf(lo, bf(tri.v[v][k]));
                hi = fmaxf(hi, bf(tri.v[v][k]));
            }
            box.lo[k] = fb(lo);
            box.hi[k] = fb(hi);
        }
        prep.tmax = tr.t;
        rt_box_result br = rt_box_test(&prep, &box);
        rt_check(s, br.hit && rt_fp_le(br.tnear, tr.t),
                 "box of a hit triangle (case %d): box hit %d tnear %08x, triangle t %08x", i,
                 br.hit, br.tnear, tr.t);
        (*hits_checked)++;
    }
}

/* The scene loader's domain (sim/scene/rt_scene_loader.h): edges of at most
 * 2^31 along each axis, coordinates of at most 2^53. Random triangles with
 * edges up to 2^31 per axis (after rounding), vertices and ray origins
 * within 2^53: a quarter anywhere, a quarter in one corner region, a quarter
 * with the origin in the opposite one, a quarter in a plane near +-2^53 on
 * one axis (where binary32 holds no two values 2^31 apart: the plane's
 * triangles are the large coordinates' only non-degenerate ones) with the
 * origin across; each ray aimed at a point inside its triangle; on the
 * integer reference. Every hit's t must be finite, within 2^-10 of the
 * distance plus twice the triangle's size, and its box must hit with
 * tnear <= t. Returns the hits checked. */
static uint64_t test_scene_domain(rt_suite *s, rt_rng *r, int n)
{
    const double c = ldexp(1.0, 53), e = ldexp(1.0, 31);
    uint64_t hits_checked = 0;
    for (int i = 0; i < n; i++) {
        const int mode = i % 4, plane = (int)rt_rng_below(r, 3);
        double ctr[3], o[3];
        float v[3][3], od[3], d[3];
        for (int k = 0; k < 3; k++) {
            const double side = rt_rng_float(r, -1, 1) < 0 ? -1.0 : 1.0;
            const double far = side * (c - e) * rt_rng_float(r, 0.9f, 1);
            ctr[k] = mode == 0 ? (c - e) * rt_rng_float(r, -1, 1)
                     : mode == 3 && k != plane ? ldexp((c - e) * rt_rng_float(r, -1, 1), -(int)rt_rng_below(r, 40))
                                               : far;
            o[k] = mode >= 2 ? -side * c * rt_rng_float(r, 0.9f, 1) : c * rt_rng_float(r, -1, 1);
            od[k] = (float)o[k];
        }
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                v[j][k] = (float)(ctr[k] + e * 0.5 * rt_rng_float(r, -1, 1));
        int in_domain = 1;
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++)
                in_domain = in_domain && fabs((double)v[j][k] - v[(j + 1) % 3][k]) <= e && fabs(v[j][k]) <= c;
        double a = rt_rng_float(r, 0, 1), b = rt_rng_float(r, 0, 1), dist = 0;
        if (a + b > 1) {
            a = 1 - a;
            b = 1 - b;
        }
        double dd[3];
        for (int k = 0; k < 3; k++) {
            dd[k] = (1 - a - b) * v[0][k] + a * v[1][k] + b * v[2][k] - od[k];
            dist += dd[k] * dd[k];
        }
        dist = sqrt(dist);
        if (!in_domain || !(dist > 0))
            continue;
        for (int k = 0; k < 3; k++)
            d[k] = (float)(dd[k] / dist);
        rt_ray ray = make_ray(od, d);
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_tri tri = make_tri(v[0], v[1], v[2]);
        rt_tri_result tr = rt_tri_test_ref(&prep, &tri);
        if (!tr.hit)
            continue;
        const float t = bf(tr.t);
        rt_check(s, isfinite(t) && fabs(t - dist) <= ldexp(dist, -10) + 2 * e,
                 "scene domain (case %d): t %08x for a distance of %g", i, tr.t, dist);
        rt_box box;
        for (int k = 0; k < 3; k++) {
            box.lo[k] = fb(fminf(fminf(v[0][k], v[1][k]), v[2][k]));
            box.hi[k] = fb(fmaxf(fmaxf(v[0][k], v[1][k]), v[2][k]));
        }
        prep.tmax = tr.t;
        rt_box_result br = rt_box_test_ref(&prep, &box);
        rt_check(s, br.hit && rt_fp_le(br.tnear, tr.t),
                 "scene domain (case %d): box hit %d tnear %08x, triangle t %08x", i, br.hit, br.tnear, tr.t);
        hits_checked++;
    }
    /* Beyond the limit: a triangle with edges of 2^31 in the plane
     * y = -1.96 x 2^59, from an origin near (2^60, 2^60, 2^60) (found by the
     * same generator at 2^60): the ray hits it with T, hence t, infinite. */
    const float o[3] = {0x1.eb5e6ep+59f, 0x1.d55a08p+59f, 0x1.e9acdep+59f};
    const float dir[3] = {-0x1.ab5726p-2f, -0x1.9f724ap-1f, -0x1.a303b4p-2f};
    const float v0[3] = {-0x1.012b1ep+54f, -0x1.f5a8dcp+59f, -0x1.c057fap+37f};
    const float v1[3] = {-0x1.012b2p+54f, -0x1.f5a8dcp+59f, -0x1.bfb084p+37f};
    const float v2[3] = {-0x1.012b2p+54f, -0x1.f5a8dcp+59f, -0x1.c00812p+37f};
    rt_ray ray = make_ray(o, dir);
    rt_ray_prep prep = rt_ray_setup(&ray);
    rt_tri tri = make_tri(v0, v1, v2);
    rt_tri_result tr = rt_tri_test_ref(&prep, &tri), tf = rt_tri_test(&prep, &tri);
    rt_check(s, tr.hit && tr.t == RT_F32_POS_INF && tf.hit == tr.hit && tf.t == tr.t,
             "scene domain: the triangle at 2^60 gives hit %d t %08x (fast path: %d %08x), want an infinite t",
             tr.hit, tr.t, tf.hit, tf.t);
    return hits_checked;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 200000;
    rt_suite s;
    rt_suite_begin(&s, "cmodel-isect");
    rt_rng r;
    rt_rng_seed(&r, 0x15ec7);
    uint64_t box_cons = 0, box_miss = 0, tri_in = 0, tri_out = 0;

    test_shared_edge(&s, &r, n);
    test_closed_mesh(&s, &r, n, 0);
    test_closed_mesh(&s, &r, n, 1);
    test_degenerate(&s, &r, n);
    test_box_directed(&s);
    test_box(&s, &r, n, &box_cons, &box_miss);
    test_tri_directed(&s);
    test_tri_reference(&s, &r, n, &tri_in, &tri_out);
    uint64_t bounded = 0;
    test_box_bounds_tri(&s, &r, n, &bounded);
    printf("box of a hit triangle: %llu hits checked, none culled\n", (unsigned long long)bounded);
    const uint64_t in_domain = test_scene_domain(&s, &r, n);
    printf("scene domain (edges to 2^31, coordinates to 2^53): %llu hits checked\n",
           (unsigned long long)in_domain);
    rt_check(&s, in_domain > (uint64_t)n / 20, "scene domain: too few hits");
    printf("box vs double reference: %llu exact hits kept, %llu clear misses; "
           "triangle vs double reference: %llu clear hits, %llu clear misses\n",
           (unsigned long long)box_cons, (unsigned long long)box_miss,
           (unsigned long long)tri_in, (unsigned long long)tri_out);
    rt_check(&s, box_cons > (uint64_t)n / 20 && box_miss > (uint64_t)n / 20 &&
                     tri_in > (uint64_t)n / 20 && tri_out > (uint64_t)n / 20,
             "too few reference cases");
    return rt_suite_end(&s);
}
