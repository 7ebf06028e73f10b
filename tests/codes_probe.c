/* codes_probe.c - prints the codes the C side compiles with, as "NAME value"
 * lines, for tests/check_codes.sh to hold against its own reading of
 * rtl_model/rtl/rt_pkg.sv: the C model's, the HAL's and the generated
 * header's codes as the compiler sees them, not as a header spells them. */
#include <stddef.h>
#include <stdio.h>

#include "rt_exec.h"
#include "rt_regs.h"
#include "rt_trav.h"

/* The lowest set bit of v (v != 0). */
static unsigned lsb_of(unsigned v)
{
    unsigned i = 0;
    while (!(v >> i & 1u))
        i++;
    return i;
}

int main(void)
{
    /* the traversal schemes: enum rt_trav_scheme and their command-line names */
#define SCHEME(name, code, cli_name, note) \
    printf("scheme RT_TRAV_" #name " %d %s\n", (int)RT_TRAV_##name, rt_trav_scheme_name(RT_TRAV_##name));
    RT_PKG_TRAV_SCHEME_E(SCHEME)
#undef SCHEME
    printf("count RT_TRAV_SCHEMES %u\n", (unsigned)RT_TRAV_SCHEMES);

    /* MODE's fields through the HAL's accessors: position and width */
#define MODE_FIELD(F)                                                                     \
    printf("mode RT_MODE_" #F " %u %u\n", lsb_of(RT_MODE_PUT(F, 1u)),                      \
           (unsigned)__builtin_popcount(RT_MODE_GET(0xffffffffu, F)));                     \
    if (RT_MODE_GET(RT_MODE_PUT(F, 1u), F) != 1u)                                          \
        printf("mode RT_MODE_" #F " GET does not read what PUT wrote\n");
    MODE_FIELD(SCHEME)
    MODE_FIELD(SHORT_K)
    MODE_FIELD(ARITY4)
    MODE_FIELD(ANY_HIT)
    MODE_FIELD(EXEC)
    MODE_FIELD(PACKET_WCODE)
    MODE_FIELD(SIMD_RULE)
    MODE_FIELD(SIMD_REFILL)
#undef MODE_FIELD

    /* the hit record's flags word */
    printf("flag RT_HIT_FLAG_HIT %u\n", lsb_of(RT_HIT_FLAGS(1u, 0u)));
    printf("flag RT_HIT_FLAG_STATUS %u\n", lsb_of(RT_HIT_FLAGS(0u, 1u)));
    printf("flag RT_HIT_FLAG_STATUS_BITS %u\n", (unsigned)__builtin_popcount(RT_HIT_FLAGS_STATUS(0xffffffffu)));

    /* the per-ray counters: rt_trav_counters' fields by position, and the counts */
#define COUNTER(field, lsb, bits, note)                                                     \
    printf("counter %u " #field " %u\n", (unsigned)(offsetof(rt_trav_counters, field) / 4u), \
           (unsigned)(8u * sizeof(((rt_trav_counters *)0)->field)));
    RT_PKG_TRAV_CTR_T(COUNTER)
#undef COUNTER
    printf("count RT_TRAV_COUNTER_FIELDS %d\n", RT_TRAV_COUNTER_FIELDS);
    printf("count RT_REG_CTR_COUNT %u\n", (unsigned)RT_REG_CTR_COUNT);
    printf("count fault_addr_index %u\n", (unsigned)(offsetof(rt_trav_counters, fault_addr) / 4u));
    printf("count RT_STEP_KINDS %d\n", (int)RT_STEP_KINDS);
    printf("count RT_REG_SLOTS_COUNT %u\n", (unsigned)RT_REG_SLOTS_COUNT);
    printf("count RT_REG_STENCIL_COUNT %u\n", (unsigned)RT_REG_STENCIL_COUNT);
    return 0;
}
