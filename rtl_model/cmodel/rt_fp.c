/*
 * rt_fp.c - integer implementation of the datapath's binary32 operations.
 *
 * Each operation forms its exact result as sign * sig * 2^exp with a 64-bit
 * significand (bits shifted out below it are ORed into bit 0, the sticky bit),
 * then rounds it once in round_pack(). With at least 37 bits below the 24-bit
 * result significand the sticky trick gives the correctly rounded answer.
 */
#include "rt_fp.h"

enum fp_class { FP_ZERO, FP_NORMAL, FP_INF, FP_NAN };

typedef struct {
    enum fp_class cls;
    uint32_t sign;   /* 0 or 1 */
    int32_t exp;     /* value = sig * 2^exp for FP_NORMAL */
    uint32_t sig;    /* 24 bits with the hidden one */
} fp_unpacked;

static fp_unpacked unpack(rt_f32 x)
{
    fp_unpacked u;
    uint32_t e = (x >> 23) & 0xffu, f = x & 0x7fffffu;
    u.sign = x >> 31;
    u.exp = 0;
    u.sig = 0;
    if (e == 0) {
        u.cls = FP_ZERO;               /* zero or denormal (DAZ) */
    } else if (e == 0xffu) {
        u.cls = f ? FP_NAN : FP_INF;
    } else {
        u.cls = FP_NORMAL;
        u.exp = (int32_t)e - 127 - 23;
        u.sig = f | 0x800000u;
    }
    return u;
}

static rt_f32 signed_zero(uint32_t sign) { return sign << 31; }
static rt_f32 signed_inf(uint32_t sign) { return (sign << 31) | RT_F32_POS_INF; }

/* x != 0 everywhere it is called. */
static int clz64(uint64_t x)
{
    return __builtin_clzll(x);
}

/* Round sign * sig * 2^exp (sig != 0, bit 0 may hold a sticky bit). */
static rt_f32 round_pack(uint32_t sign, int32_t exp, uint64_t sig)
{
    int lz = clz64(sig);
    sig <<= lz;
    exp -= lz;
    /* value = (sig / 2^63) * 2^(exp + 63) */
    int32_t biased = exp + 63 + 127;
    uint32_t mant = (uint32_t)(sig >> 40);
    uint64_t rest = sig & ((UINT64_C(1) << 40) - 1);
    uint64_t half = UINT64_C(1) << 39;
    if (rest > half || (rest == half && (mant & 1u))) {
        mant++;
        if (mant == (1u << 24)) {
            mant >>= 1;
            biased++;
        }
    }
    if (biased >= 255)
        return signed_inf(sign);
    if (biased <= 0)
        return signed_zero(sign);     /* FTZ after rounding */
    return (sign << 31) | ((uint32_t)biased << 23) | (mant & 0x7fffffu);
}

/* Shift right by n with the shifted-out bits ORed into bit 0. */
static uint64_t shift_right_sticky(uint64_t x, int32_t n)
{
    if (n <= 0)
        return x;
    if (n >= 64)
        return x != 0;
    return (x >> n) | ((x & ((UINT64_C(1) << n) - 1)) != 0);
}

/*
 * Exact sum of two nonzero finite terms sign * sig * 2^exp, rounded once.
 * sig may be up to 48 bits (a product); both are first normalised so that
 * their leading one sits at bit 62, which leaves room for the carry.
 */
static rt_f32 add_terms(uint32_t sa, int32_t ea, uint64_t ma,
                        uint32_t sb, int32_t eb, uint64_t mb)
{
    int la = clz64(ma) - 1, lb = clz64(mb) - 1;
    ma <<= la;
    ea -= la;
    mb <<= lb;
    eb -= lb;
    if (ea < eb || (ea == eb && ma < mb)) {
        uint32_t ts = sa; sa = sb; sb = ts;
        int32_t te = ea; ea = eb; eb = te;
        uint64_t tm = ma; ma = mb; mb = tm;
    }
    mb = shift_right_sticky(mb, ea - eb);
    if (sa == sb)
        return round_pack(sa, ea, ma + mb);
    if (ma == mb)
        return 0;                     /* exact cancellation: +0 */
    return round_pack(sa, ea, ma - mb);
}

rt_f32 rt_fp_add(rt_f32 a, rt_f32 b)
{
    fp_unpacked x = unpack(a), y = unpack(b);
    if (x.cls == FP_NAN || y.cls == FP_NAN)
        return RT_F32_QNAN;
    if (x.cls == FP_INF || y.cls == FP_INF) {
        if (x.cls == FP_INF && y.cls == FP_INF && x.sign != y.sign)
            return RT_F32_QNAN;
        return signed_inf(x.cls == FP_INF ? x.sign : y.sign);
    }
    if (x.cls == FP_ZERO && y.cls == FP_ZERO)
        return signed_zero(x.sign & y.sign);
    if (x.cls == FP_ZERO)
        return b;
    if (y.cls == FP_ZERO)
        return a;
    return add_terms(x.sign, x.exp, x.sig, y.sign, y.exp, y.sig);
}

rt_f32 rt_fp_sub(rt_f32 a, rt_f32 b)
{
    return rt_fp_add(a, b ^ RT_F32_SIGN);
}

/* Class of the exact product x*y: NaN for a NaN operand or 0 * inf (the RTL's
 * rt_fp_prod_class). */
static enum fp_class prod_class(fp_unpacked x, fp_unpacked y)
{
    if (x.cls == FP_NAN || y.cls == FP_NAN)
        return FP_NAN;
    if (x.cls == FP_INF || y.cls == FP_INF)
        return (x.cls == FP_ZERO || y.cls == FP_ZERO) ? FP_NAN : FP_INF;
    if (x.cls == FP_ZERO || y.cls == FP_ZERO)
        return FP_ZERO;
    return FP_NORMAL;
}

rt_f32 rt_fp_mul(rt_f32 a, rt_f32 b)
{
    fp_unpacked x = unpack(a), y = unpack(b);
    uint32_t sign = x.sign ^ y.sign;
    switch (prod_class(x, y)) {
    case FP_NAN: return RT_F32_QNAN;
    case FP_INF: return signed_inf(sign);
    case FP_ZERO: return signed_zero(sign);
    default: return round_pack(sign, x.exp + y.exp, (uint64_t)x.sig * y.sig);
    }
}

rt_f32 rt_fp_div(rt_f32 a, rt_f32 b)
{
    fp_unpacked x = unpack(a), y = unpack(b);
    uint32_t sign = x.sign ^ y.sign;
    if (x.cls == FP_NAN || y.cls == FP_NAN)
        return RT_F32_QNAN;
    if (x.cls == FP_INF)
        return y.cls == FP_INF ? RT_F32_QNAN : signed_inf(sign);
    if (y.cls == FP_INF)
        return signed_zero(sign);
    if (y.cls == FP_ZERO)
        return x.cls == FP_ZERO ? RT_F32_QNAN : signed_inf(sign);
    if (x.cls == FP_ZERO)
        return signed_zero(sign);
    uint64_t num = (uint64_t)x.sig << 39;
    uint64_t q = num / y.sig;
    uint64_t sticky = (num % y.sig) != 0;
    return round_pack(sign, x.exp - y.exp - 39, q | sticky);
}

rt_f32 rt_fp_det2(rt_f32 a, rt_f32 b, rt_f32 c, rt_f32 d)
{
    fp_unpacked ua = unpack(a), ub = unpack(b), uc = unpack(c), ud = unpack(d);
    uint32_t sp = ua.sign ^ ub.sign;          /* sign of a*b */
    uint32_t sq = (uc.sign ^ ud.sign) ^ 1u;   /* sign of -(c*d) */
    enum fp_class p = prod_class(ua, ub), q = prod_class(uc, ud);
    if (p == FP_NAN || q == FP_NAN)
        return RT_F32_QNAN;
    if (p == FP_INF || q == FP_INF) {
        if (p == FP_INF && q == FP_INF && sp != sq)
            return RT_F32_QNAN;
        return signed_inf(p == FP_INF ? sp : sq);
    }
    if (p == FP_ZERO && q == FP_ZERO)
        return signed_zero(sp & sq);
    if (q == FP_ZERO)
        return round_pack(sp, ua.exp + ub.exp, (uint64_t)ua.sig * ub.sig);
    if (p == FP_ZERO)
        return round_pack(sq, uc.exp + ud.exp, (uint64_t)uc.sig * ud.sig);
    return add_terms(sp, ua.exp + ub.exp, (uint64_t)ua.sig * ub.sig,
                     sq, uc.exp + ud.exp, (uint64_t)uc.sig * ud.sig);
}

rt_f32 rt_fp_daz(rt_f32 a)
{
    return ((a >> 23) & 0xffu) == 0 ? (a & RT_F32_SIGN) : a;
}

int rt_fp_is_nan(rt_f32 a)
{
    return (a & 0x7fffffffu) > RT_F32_POS_INF;
}

/* Map a non-NaN, DAZ-flushed pattern to an integer key with the float order
 * (-0 one below +0, so min/max can order them; equality treats them apart). */
static int64_t order_key(rt_f32 a)
{
    int64_t mag = a & 0x7fffffffu;
    return (a & RT_F32_SIGN) ? -mag - 1 : mag;
}

int rt_fp_unordered(rt_f32 a, rt_f32 b)
{
    return rt_fp_is_nan(a) || rt_fp_is_nan(b);
}

int rt_fp_eq(rt_f32 a, rt_f32 b)
{
    if (rt_fp_unordered(a, b))
        return 0;
    a = rt_fp_daz(a);
    b = rt_fp_daz(b);
    return a == b || ((a | b) & 0x7fffffffu) == 0;
}

int rt_fp_lt(rt_f32 a, rt_f32 b)
{
    if (rt_fp_unordered(a, b))
        return 0;
    a = rt_fp_daz(a);
    b = rt_fp_daz(b);
    if (((a | b) & 0x7fffffffu) == 0)
        return 0;                     /* -0 < +0 is false */
    return order_key(a) < order_key(b);
}

int rt_fp_le(rt_f32 a, rt_f32 b)
{
    return rt_fp_lt(a, b) || rt_fp_eq(a, b);
}

/* minimumNumber / maximumNumber: NaN operands are ignored. */
static rt_f32 min_max(rt_f32 a, rt_f32 b, int want_max)
{
    int na = rt_fp_is_nan(a), nb = rt_fp_is_nan(b);
    if (na && nb)
        return RT_F32_QNAN;
    a = rt_fp_daz(a);
    b = rt_fp_daz(b);
    if (na)
        return b;
    if (nb)
        return a;
    int a_first = want_max ? order_key(a) >= order_key(b) : order_key(a) <= order_key(b);
    return a_first ? a : b;
}

rt_f32 rt_fp_min(rt_f32 a, rt_f32 b)
{
    return min_max(a, b, 0);
}

rt_f32 rt_fp_max(rt_f32 a, rt_f32 b)
{
    return min_max(a, b, 1);
}
