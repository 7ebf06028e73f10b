/*
 * test_fp_ieee - the C model's arithmetic equals the host's IEEE binary32
 * arithmetic wherever the operands and the exact result are normal numbers,
 * and follows the documented DAZ/FTZ/NaN rules everywhere else.
 *
 * Build with -ffp-contract=off; the host's default rounding mode (nearest
 * even) and gradual underflow are the reference.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "rt_fp.h"
#include "rt_testgen.h"

#define MIN_NORMAL 0x00800000u

static int is_denormal(uint32_t x) { return ((x >> 23) & 0xffu) == 0 && (x & 0x7fffffu); }
static int is_nan_bits(uint32_t x) { return (x & 0x7fffffffu) > 0x7f800000u; }

/* A host result that is normal (or zero from normal operands, or infinite
 * from finite operands by overflow) is the exactly rounded IEEE answer that
 * the model must reproduce. */
static int comparable(uint32_t a, uint32_t b, uint32_t host)
{
    if (is_denormal(a) || is_denormal(b) || is_nan_bits(a) || is_nan_bits(b))
        return 0;
    uint32_t mag = host & 0x7fffffffu;
    if (is_nan_bits(host))
        return 1;
    if (mag == 0)
        return 1;
    return mag > MIN_NORMAL;    /* the min normal itself may be a rounded-up tiny */
}

static volatile float sink_a, sink_b;

static uint32_t host_op(int op, uint32_t a, uint32_t b)
{
    sink_a = rt_bits_to_float(a);
    sink_b = rt_bits_to_float(b);
    float r = 0;
    switch (op) {
    case 0: r = sink_a + sink_b; break;
    case 1: r = sink_a - sink_b; break;
    case 2: r = sink_a * sink_b; break;
    case 3: r = sink_a / sink_b; break;
    }
    return rt_float_to_bits(r);
}

static uint32_t model_op(int op, uint32_t a, uint32_t b)
{
    switch (op) {
    case 0: return rt_fp_add(a, b);
    case 1: return rt_fp_sub(a, b);
    case 2: return rt_fp_mul(a, b);
    default: return rt_fp_div(a, b);
    }
}

static const char *op_name[] = {"add", "sub", "mul", "div"};

static void check_arith(rt_suite *s, int op, uint32_t a, uint32_t b, uint64_t *in_range)
{
    uint32_t h = host_op(op, a, b), m = model_op(op, a, b);
    if (!comparable(a, b, h))
        return;
    (*in_range)++;
    int ok = is_nan_bits(h) ? m == RT_F32_QNAN : m == h;
    rt_check(s, ok, "%s(%08x, %08x): model %08x host %08x", op_name[op], a, b, m, h);
}

/* det2 = a*b - c*d: the host computes the exact products in double; when
 * their difference is exact in double (checked by TwoSum), converting it to
 * float is the single correct rounding. */
static void check_det2(rt_suite *s, uint32_t a, uint32_t b, uint32_t c, uint32_t d,
                       uint64_t *in_range)
{
    uint32_t ops[4] = {a, b, c, d};
    for (int i = 0; i < 4; i++)
        if (is_denormal(ops[i]) || is_nan_bits(ops[i]) || (ops[i] & 0x7fffffffu) == 0x7f800000u)
            return;
    volatile double p = (double)rt_bits_to_float(a) * (double)rt_bits_to_float(b);
    volatile double q = (double)rt_bits_to_float(c) * (double)rt_bits_to_float(d);
    volatile double diff = p - q;
    volatile double bb = diff - p;
    volatile double err = (p - (diff - bb)) + (-q - bb);
    if (err != 0.0)
        return;
    uint32_t h = rt_float_to_bits((float)diff);
    uint32_t mag = h & 0x7fffffffu;
    if (mag != 0 && mag <= MIN_NORMAL)
        return;
    (*in_range)++;
    uint32_t m = rt_fp_det2(a, b, c, d);
    rt_check(s, m == h, "det2(%08x, %08x, %08x, %08x): model %08x host %08x", a, b, c, d, m, h);
}

static void check_compare(rt_suite *s, uint32_t a, uint32_t b, uint64_t *in_range)
{
    if (is_denormal(a) || is_denormal(b))
        return;
    (*in_range)++;
    float x = rt_bits_to_float(a), y = rt_bits_to_float(b);
    rt_check(s, rt_fp_lt(a, b) == (x < y), "lt(%08x, %08x) = %d", a, b, rt_fp_lt(a, b));
    rt_check(s, rt_fp_le(a, b) == (x <= y), "le(%08x, %08x) = %d", a, b, rt_fp_le(a, b));
    rt_check(s, rt_fp_eq(a, b) == (x == y), "eq(%08x, %08x) = %d", a, b, rt_fp_eq(a, b));
    rt_check(s, rt_fp_unordered(a, b) == (isnan(x) || isnan(y)), "unordered(%08x, %08x) = %d",
             a, b, rt_fp_unordered(a, b));
    uint32_t mn = rt_fp_min(a, b), mx = rt_fp_max(a, b);
    if (isnan(x) && isnan(y)) {
        rt_check(s, mn == RT_F32_QNAN && mx == RT_F32_QNAN, "min/max(%08x, %08x) = %08x/%08x",
                 a, b, mn, mx);
    } else if (isnan(x) || isnan(y)) {
        /* minimumNumber/maximumNumber: every NaN, signalling too, is ignored */
        uint32_t other = isnan(x) ? b : a;
        rt_check(s, mn == other && mx == other, "min/max(%08x, %08x) = %08x/%08x", a, b, mn, mx);
    } else if (x == 0 && y == 0) {
        /* -0 orders below +0 */
        uint32_t neg = (a | b) & RT_F32_SIGN, pos = a & b & RT_F32_SIGN;
        rt_check(s, mn == neg && mx == pos, "min/max(%08x, %08x) = %08x/%08x", a, b, mn, mx);
    } else {
        rt_check(s, mn == rt_float_to_bits(fminf(x, y)), "min(%08x, %08x) = %08x", a, b, mn);
        rt_check(s, mx == rt_float_to_bits(fmaxf(x, y)), "max(%08x, %08x) = %08x", a, b, mx);
    }
}

/* Results the host cannot give: the flush and NaN rules, spelled out. */
struct directed {
    const char *what;
    int op; /* 0 add 1 sub 2 mul 3 div 4 min 5 max */
    uint32_t a, b, expect;
};

static const struct directed directed[] = {
    {"denormal + 0 reads as +0", 0, 0x00000001u, 0x00000000u, 0x00000000u},
    {"-denormal + -0 is -0", 0, 0x80000001u, 0x80000000u, 0x80000000u},
    {"denormal + 1 is 1", 0, 0x007fffffu, 0x3f800000u, 0x3f800000u},
    {"1 - 1 is +0", 1, 0x3f800000u, 0x3f800000u, 0x00000000u},
    {"-0 - +0 is -0", 1, 0x80000000u, 0x00000000u, 0x80000000u},
    {"+0 - +0 is +0", 1, 0x00000000u, 0x00000000u, 0x00000000u},
    {"min normal - next normal flushes to -0", 1, 0x00800000u, 0x00800001u, 0x80000000u},
    {"next normal - min normal flushes to +0", 1, 0x00800001u, 0x00800000u, 0x00000000u},
    {"min normal * 0.5 flushes to +0", 2, 0x00800000u, 0x3f000000u, 0x00000000u},
    {"-min normal * 0.5 flushes to -0", 2, 0x80800000u, 0x3f000000u, 0x80000000u},
    {"(1 - 2^-46) * 2^-126 rounds up to the min normal", 2, 0x1ffffffeu, 0x20000001u, 0x00800000u},
    {"-(1 - 2^-46) * 2^-126 rounds up to -min normal", 2, 0x9ffffffeu, 0x20000001u, 0x80800000u},
    {"(1 - 2^-24) * 2^-126 is exact but tiny: +0", 2, 0x3f7fffffu, 0x00800000u, 0x00000000u},
    {"denormal * inf is NaN (denormal reads as 0)", 2, 0x00000001u, 0x7f800000u, RT_F32_QNAN},
    {"0 * inf is NaN", 2, 0x00000000u, 0xff800000u, RT_F32_QNAN},
    {"max * 2 overflows to inf", 2, 0x7f7fffffu, 0x40000000u, 0x7f800000u},
    {"-max - max overflows to -inf", 1, 0xff7fffffu, 0x7f7fffffu, 0xff800000u},
    {"inf - inf is NaN", 1, 0x7f800000u, 0x7f800000u, RT_F32_QNAN},
    {"-inf + inf is NaN", 0, 0xff800000u, 0x7f800000u, RT_F32_QNAN},
    {"NaN payload is not propagated", 0, 0x7f812345u, 0x3f800000u, RT_F32_QNAN},
    {"negative NaN gives the canonical NaN", 2, 0xffc00001u, 0x3f800000u, RT_F32_QNAN},
    {"1 / 0 is inf", 3, 0x3f800000u, 0x00000000u, 0x7f800000u},
    {"1 / -0 is -inf", 3, 0x3f800000u, 0x80000000u, 0xff800000u},
    {"1 / denormal is inf (DAZ)", 3, 0x3f800000u, 0x00000001u, 0x7f800000u},
    {"-1 / -denormal is inf (DAZ)", 3, 0xbf800000u, 0x80000001u, 0x7f800000u},
    {"0 / 0 is NaN", 3, 0x00000000u, 0x80000000u, RT_F32_QNAN},
    {"inf / inf is NaN", 3, 0x7f800000u, 0xff800000u, RT_F32_QNAN},
    {"1 / max flushes to +0", 3, 0x3f800000u, 0x7f7fffffu, 0x00000000u},
    {"min normal / 2 flushes to +0", 3, 0x00800000u, 0x40000000u, 0x00000000u},
    {"max / 0.5 overflows", 3, 0x7f7fffffu, 0x3f000000u, 0x7f800000u},
    {"min(NaN, 1) is 1", 4, RT_F32_QNAN, 0x3f800000u, 0x3f800000u},
    {"max(1, NaN) is 1", 5, 0x3f800000u, 0x7f800001u, 0x3f800000u},
    {"min(NaN, NaN) is canonical NaN", 4, 0xffc00000u, 0x7f800001u, RT_F32_QNAN},
    {"min(-0, +0) is -0", 4, 0x00000000u, 0x80000000u, 0x80000000u},
    {"max(-0, +0) is +0", 5, 0x80000000u, 0x00000000u, 0x00000000u},
    {"min(denormal, 1) is +0", 4, 0x00000005u, 0x3f800000u, 0x00000000u},
    {"max(-denormal, -1) is -0", 5, 0x80000005u, 0xbf800000u, 0x80000000u},
    {"min(NaN, inf) is inf (slab test: 0 x inf)", 4, RT_F32_QNAN, 0x7f800000u, 0x7f800000u},
};

int main(int argc, char **argv)
{
    uint64_t n = argc > 1 ? strtoull(argv[1], NULL, 0) : 2000000;
    rt_suite s;
    rt_suite_begin(&s, "cmodel-fp-vs-host-ieee");
    rt_rng rng;
    rt_rng_seed(&rng, 0x1ee7);

    uint64_t in_range[6] = {0};
    for (int op = 0; op < 4; op++) {
        for (unsigned i = 0; i < rt_corner_count; i++)
            for (unsigned j = 0; j < rt_corner_count; j++)
                check_arith(&s, op, rt_corner_values[i], rt_corner_values[j], &in_range[op]);
        for (uint64_t i = 0; i < n; i++) {
            uint32_t a, b;
            rt_gen_pair(&rng, i, &a, &b);
            check_arith(&s, op, a, b, &in_range[op]);
        }
    }
    for (uint64_t i = 0; i < n; i++) {
        uint32_t a, b, c, d;
        rt_gen_pair(&rng, i, &a, &b);
        if (i % 3 == 0) {
            /* products of close magnitude: deep cancellation */
            c = rt_gen_close(&rng, a);
            d = rt_gen_close(&rng, b);
        } else {
            rt_gen_pair(&rng, i + 1, &c, &d);
        }
        check_det2(&s, a, b, c, d, &in_range[4]);
    }
    for (unsigned i = 0; i < rt_corner_count; i++)
        for (unsigned j = 0; j < rt_corner_count; j++)
            check_compare(&s, rt_corner_values[i], rt_corner_values[j], &in_range[5]);
    for (uint64_t i = 0; i < n; i++) {
        uint32_t a, b;
        rt_gen_pair(&rng, i, &a, &b);
        check_compare(&s, a, b, &in_range[5]);
    }

    for (size_t i = 0; i < sizeof directed / sizeof directed[0]; i++) {
        const struct directed *d = &directed[i];
        uint32_t got;
        switch (d->op) {
        case 4: got = rt_fp_min(d->a, d->b); break;
        case 5: got = rt_fp_max(d->a, d->b); break;
        default: got = model_op(d->op, d->a, d->b); break;
        }
        rt_check(&s, got == d->expect, "%s: op%d(%08x, %08x) = %08x, expected %08x", d->what,
                 d->op, d->a, d->b, got, d->expect);
    }

    printf("compared with the host: add %llu, sub %llu, mul %llu, div %llu, det2 %llu, "
           "compare/min/max %llu cases\n",
           (unsigned long long)in_range[0], (unsigned long long)in_range[1],
           (unsigned long long)in_range[2], (unsigned long long)in_range[3],
           (unsigned long long)in_range[4], (unsigned long long)in_range[5]);
    int minimum_ok = 1;
    for (int k = 0; k < 6; k++)
        minimum_ok &= in_range[k] > n / 4;
    rt_check(&s, minimum_ok, "too few cases fell in the comparable range");
    return rt_suite_end(&s);
}
