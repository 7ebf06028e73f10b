/*
 * rt_fp.h - bit-exact binary32 arithmetic of the rtsim accelerator datapath.
 *
 * Every function takes and returns raw IEEE binary32 bit patterns (rt_f32) and
 * works on integers only, so the result does not depend on the host's FPU, its
 * control register or the compiler's floating-point options. The RTL units in
 * rtl_model/rtl/ compute the same bits; docs/datapath.md states the rules:
 *   - round to nearest, ties to even;
 *   - denormal inputs read as zero of the same sign (DAZ);
 *   - a result whose rounded magnitude is below 2^-126 becomes zero of the
 *     result's sign (FTZ, tininess after rounding);
 *   - overflow gives infinity of the result's sign;
 *   - every NaN result is the canonical quiet NaN 0x7fc00000.
 */
#ifndef RT_FP_H
#define RT_FP_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef uint32_t rt_f32;

#define RT_F32_QNAN     0x7fc00000u
#define RT_F32_POS_INF  0x7f800000u
#define RT_F32_NEG_INF  0xff800000u
#define RT_F32_ONE      0x3f800000u
#define RT_F32_SIGN     0x80000000u

/* a + b, a - b, a * b, a / b: correctly rounded under the rules above. */
rt_f32 rt_fp_add(rt_f32 a, rt_f32 b);
rt_f32 rt_fp_sub(rt_f32 a, rt_f32 b);
rt_f32 rt_fp_mul(rt_f32 a, rt_f32 b);
rt_f32 rt_fp_div(rt_f32 a, rt_f32 b);

/* a*b - c*d with exact products and a single rounding (the 2x2 determinant
 * of the watertight triangle test: its sign is always exact). */
rt_f32 rt_fp_det2(rt_f32 a, rt_f32 b, rt_f32 c, rt_f32 d);

/* Comparisons after DAZ: -0 == +0; any NaN operand makes lt/le/eq false and
 * unordered true. */
int rt_fp_lt(rt_f32 a, rt_f32 b);
int rt_fp_le(rt_f32 a, rt_f32 b);
int rt_fp_eq(rt_f32 a, rt_f32 b);
int rt_fp_unordered(rt_f32 a, rt_f32 b);

/* min/max (IEEE 754-2008 minNum/maxNum): a NaN operand is ignored and the
 * other operand returned; both NaN gives the canonical NaN. -0 orders below
 * +0. The result is DAZ-flushed (a denormal operand comes back as zero). */
rt_f32 rt_fp_min(rt_f32 a, rt_f32 b);
rt_f32 rt_fp_max(rt_f32 a, rt_f32 b);

/* Flush a denormal to zero of the same sign; other values unchanged. */
rt_f32 rt_fp_daz(rt_f32 a);
int rt_fp_is_nan(rt_f32 a);

#ifdef __cplusplus
}
#endif

#endif
