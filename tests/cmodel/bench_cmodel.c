/*
 * bench_cmodel - throughput of the bit-exact C model: each FP operation and
 * the box and triangle tests, as the median of R runs (make bench). The
 * tests run on the intersection families of rt_testgen.c (a sixth of them
 * raw bit patterns, which the host fast path leaves to the op-by-op path),
 * then on scene-like rays and geometry (Cornell box scale, all in the fast
 * path's domain), then op by op on the integer reference for comparison.
 *
 * usage: bench_cmodel [operations]   (per FP operation, 5 to 2,000,000, the
 *                                     default; a fifth as many tests)
 */
#include <stdio.h>
#include <stdlib.h>

#include "rt_isect.h"
#include "rt_testgen.h"

#define N_OPS 2000000
#define N_ISECT 400000
#define RUNS 5

static uint32_t ops_a[N_OPS], ops_b[N_OPS];
static rt_ray_prep rays[N_ISECT];
static rt_box boxes[N_ISECT];
static rt_tri tris[N_ISECT];
static rt_ray_prep scene_rays[N_ISECT];
static rt_box scene_boxes[N_ISECT];
static rt_tri scene_tris[N_ISECT];
static volatile uint32_t sink;
static int n_ops = N_OPS, n_isect = N_ISECT;   /* the cases timed */

static double run_op(int op)
{
    double t0 = rt_seconds();
    uint32_t acc = 0;
    for (int i = 0; i < n_ops; i++) {
        switch (op) {
        case 0: acc ^= rt_fp_add(ops_a[i], ops_b[i]); break;
        case 1: acc ^= rt_fp_mul(ops_a[i], ops_b[i]); break;
        case 2: acc ^= rt_fp_div(ops_a[i], ops_b[i]); break;
        case 3: acc ^= rt_fp_det2(ops_a[i], ops_b[i], ops_b[i], ops_a[i ^ 1]); break;
        default: acc ^= rt_fp_min(ops_a[i], ops_b[i]); break;
        }
    }
    sink = acc;
    return rt_seconds() - t0;
}

/* kind: 0 box, 1 triangle (families); 2, 3 the same scene-like; 4, 5 the
 * scene-like cases on the integer reference */
static double run_isect(int kind)
{
    const rt_ray_prep *r = kind < 2 ? rays : scene_rays;
    const rt_box *b = kind < 2 ? boxes : scene_boxes;
    const rt_tri *t = kind < 2 ? tris : scene_tris;
    double t0 = rt_seconds();
    uint32_t acc = 0;
    for (int i = 0; i < n_isect; i++) {
        switch (kind) {
        case 0: case 2: acc += (uint32_t)rt_box_test(&r[i], &b[i]).hit; break;
        case 1: case 3: acc += (uint32_t)rt_tri_test(&r[i], &t[i]).hit; break;
        case 4: acc += (uint32_t)rt_box_test_ref(&r[i], &b[i]).hit; break;
        default: acc += (uint32_t)rt_tri_test_ref(&r[i], &t[i]).hit; break;
        }
    }
    sink = acc;
    return rt_seconds() - t0;
}

/* Cornell box scale: millimetre coordinates, unit directions, triangles
 * aimed at. */
static void scene_case(rt_rng *r, int i)
{
    rt_ray ray;
    float target[3] = {0, 0, 0}, v[3][3], o[3];
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) {
            v[j][k] = rt_rng_float(r, 0.0f, 560.0f);
            target[k] += v[j][k] / 3.0f;
            scene_tris[i].v[j][k] = rt_float_to_bits(v[j][k]);
        }
    for (int k = 0; k < 3; k++) {
        float a = rt_rng_float(r, 0.0f, 560.0f), c = rt_rng_float(r, 0.0f, 560.0f);
        scene_boxes[i].lo[k] = rt_float_to_bits(a < c ? a : c);
        scene_boxes[i].hi[k] = rt_float_to_bits(a < c ? c : a);
        o[k] = rt_rng_float(r, 0.0f, 560.0f);
        ray.org[k] = rt_float_to_bits(o[k]);
        ray.dir[k] = rt_float_to_bits((target[k] - o[k]) / 560.0f);
    }
    ray.tmin = 0;
    ray.tmax = RT_F32_POS_INF;
    scene_rays[i] = rt_ray_setup(&ray);
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        char *end;
        long n = strtol(argv[1], &end, 10);
        if (*end != '\0' || n < 5 || n > N_OPS) {
            fprintf(stderr, "bench_cmodel: operations '%s' is not a count from 5 to %d\n", argv[1], N_OPS);
            return 2;
        }
        n_ops = (int)n;
        n_isect = n_ops / 5;
    }
    rt_rng r;
    rt_rng_seed(&r, 42);
    for (int i = 0; i < n_ops; i++)
        rt_gen_pair(&r, (uint64_t)i, &ops_a[i], &ops_b[i]);
    for (int i = 0; i < n_isect; i++) {
        rt_ray ray;
        rt_gen_box_case(&r, (uint64_t)i, &ray, &boxes[i]);
        rt_gen_tri_case(&r, (uint64_t)i, &ray, &tris[i]);
        rays[i] = rt_ray_setup(&ray);
        scene_case(&r, i);
    }
    static const char *names[] = {"add", "mul", "div", "det2", "min", "box test", "tri test",
                                  "box test, scene-like", "tri test, scene-like",
                                  "box test, scene-like, integer reference",
                                  "tri test, scene-like, integer reference"};
    printf("C model throughput, median of %d runs of %d operations or %d tests (one core)\n", RUNS, n_ops,
           n_isect);
    for (int k = 0; k < 11; k++) {
        double t[RUNS];
        for (int j = 0; j < RUNS; j++)
            t[j] = k < 5 ? run_op(k) : run_isect(k - 5);
        double n = k < 5 ? n_ops : n_isect;
        printf("  %-40s %8.1f M/s\n", names[k], n / rt_median(t, RUNS) / 1e6);
    }
    return 0;
}
