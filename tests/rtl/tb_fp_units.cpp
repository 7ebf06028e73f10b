// tb_fp_units - one FP unit of the datapath against the C model, bit for bit:
// every pair of the directed corner values, then N random pairs (uniform bit
// patterns, short significands for exact ties, boundary exponents, close
// magnitudes for cancellation). Built once per unit with -DTB_UNIT_<NAME>.
#include <cstdio>

#include "rt_fp.h"
#include "rt_testgen.h"
#include "tb_pipe.h"

#if defined(TB_UNIT_ADD)
#include "Vrt_fp_add.h"
using Model = Vrt_fp_add;
#define UNIT_NAME "rtl-fp-add"
#elif defined(TB_UNIT_MUL)
#include "Vrt_fp_mul.h"
using Model = Vrt_fp_mul;
#define UNIT_NAME "rtl-fp-mul"
#elif defined(TB_UNIT_DIV)
#include "Vrt_fp_div.h"
using Model = Vrt_fp_div;
#define UNIT_NAME "rtl-fp-div"
#elif defined(TB_UNIT_DET2)
#include "Vrt_fp_det2.h"
using Model = Vrt_fp_det2;
#define UNIT_NAME "rtl-fp-det2"
#elif defined(TB_UNIT_CMP)
#include "Vrt_fp_cmp.h"
using Model = Vrt_fp_cmp;
#define UNIT_NAME "rtl-fp-cmp"
#else
#error "define TB_UNIT_ADD, _MUL, _DIV, _DET2 or _CMP"
#endif

struct FpCase {
    uint32_t op[4];
    uint32_t sub;
};

int main(int argc, char **argv)
{
    const uint64_t random_pairs = tb_arg_count(argc, argv, 1000000);
    const uint64_t corner_pairs = (uint64_t)rt_corner_count * rt_corner_count;
#if defined(TB_UNIT_ADD)
    const uint64_t passes = 2;          // add, then sub
#else
    const uint64_t passes = 1;
#endif
    const uint64_t per_pass = corner_pairs + random_pairs;
    rt_suite s;
    rt_suite_begin(&s, UNIT_NAME);
    rt_rng rng;
    rt_rng_seed(&rng, 0xfade);
    Model m;

    auto next = [&](uint64_t i, FpCase &c) {
        if (i >= passes * per_pass)
            return false;
        uint64_t k = i % per_pass;
        c.sub = (uint32_t)(i / per_pass);
        if (k < corner_pairs) {
            c.op[0] = rt_corner_values[k / rt_corner_count];
            c.op[1] = rt_corner_values[k % rt_corner_count];
            c.op[2] = rt_corner_values[(k * 7 + 3) % rt_corner_count];
            c.op[3] = rt_corner_values[(k * 13 + 5) % rt_corner_count];
        } else {
            rt_gen_pair(&rng, k, &c.op[0], &c.op[1]);
            if (k % 3 == 0) {   // det2: products of close magnitude
                c.op[2] = rt_gen_close(&rng, c.op[0]);
                c.op[3] = rt_gen_close(&rng, c.op[1]);
            } else {
                rt_gen_pair(&rng, k + 1, &c.op[2], &c.op[3]);
            }
        }
        return true;
    };

#if defined(TB_UNIT_DET2)
    auto drive = [](Model &u, const FpCase &c) {
        u.a_i = c.op[0];
        u.b_i = c.op[1];
        u.c_i = c.op[2];
        u.d_i = c.op[3];
    };
#else
    auto drive = [](Model &u, const FpCase &c) {
        u.a_i = c.op[0];
        u.b_i = c.op[1];
#if defined(TB_UNIT_ADD)
        u.sub_i = c.sub;
#endif
    };
#endif

#if defined(TB_UNIT_CMP)
    const unsigned latency = 1;
    auto check = [](Model &u, const FpCase &c, rt_suite *st) {
        uint32_t a = c.op[0], b = c.op[1];
        unsigned lt = rt_fp_lt(a, b), le = rt_fp_le(a, b), eq = rt_fp_eq(a, b),
                 un = rt_fp_unordered(a, b);
        uint32_t mn = rt_fp_min(a, b), mx = rt_fp_max(a, b);
        rt_check(st, u.lt_o == lt && u.le_o == le && u.eq_o == eq && u.unordered_o == un &&
                         u.min_o == mn && u.max_o == mx,
                 "cmp(%08x, %08x): rtl lt%u le%u eq%u un%u min %08x max %08x; "
                 "model lt%u le%u eq%u un%u min %08x max %08x",
                 a, b, u.lt_o, u.le_o, u.eq_o, u.unordered_o, u.min_o, u.max_o, lt, le, eq, un,
                 mn, mx);
    };
#else
#if defined(TB_UNIT_ADD)
    const unsigned latency = 3;
#elif defined(TB_UNIT_MUL)
    const unsigned latency = 2;
#elif defined(TB_UNIT_DIV)
    const unsigned latency = 15;
#else
    const unsigned latency = 4;
#endif
    auto check = [](Model &u, const FpCase &c, rt_suite *st) {
#if defined(TB_UNIT_ADD)
        uint32_t want = c.sub ? rt_fp_sub(c.op[0], c.op[1]) : rt_fp_add(c.op[0], c.op[1]);
        const char *name = c.sub ? "sub" : "add";
#elif defined(TB_UNIT_MUL)
        uint32_t want = rt_fp_mul(c.op[0], c.op[1]);
        const char *name = "mul";
#elif defined(TB_UNIT_DIV)
        uint32_t want = rt_fp_div(c.op[0], c.op[1]);
        const char *name = "div";
#else
        uint32_t want = rt_fp_det2(c.op[0], c.op[1], c.op[2], c.op[3]);
        const char *name = "det2";
#endif
#if defined(TB_UNIT_DET2)
        rt_check(st, u.result_o == want, "%s(%08x, %08x, %08x, %08x): rtl %08x model %08x", name,
                 c.op[0], c.op[1], c.op[2], c.op[3], u.result_o, want);
#else
        rt_check(st, u.result_o == want, "%s(%08x, %08x): rtl %08x model %08x", name, c.op[0],
                 c.op[1], u.result_o, want);
#endif
    };
#endif

    tb_run_pipe<Model, FpCase>(&s, m, latency, next, drive, check);
    std::printf("%s: %llu operations (%llu corner pairs and %llu random pairs per operation)\n",
                UNIT_NAME, (unsigned long long)(passes * per_pass),
                (unsigned long long)corner_pairs, (unsigned long long)random_pairs);
    m.final();
    return rt_suite_end(&s);
}
