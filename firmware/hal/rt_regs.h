/*
 * rt_regs.h - the accelerator's control and status registers (CSRs) for the
 * HAL and the platform: byte offsets in the CSR block, bit fields and the
 * ray and hit records in device memory. The RTL's copy is
 * rtl_model/rtl/rt_regs_pkg.sv; tests/check_regmap.sh fails when the two
 * differ (RT_X here is X in CamelCase there). docs/registers.md describes
 * every register.
 */
#ifndef RT_REGS_H
#define RT_REGS_H

#include "rt_pkg_codes.h"   /* rt_pkg.sv's codes, written at build time */

#define RT_REG_ID               0x000u  /* RO "RTAC" */
#define RT_REG_VERSION          0x004u  /* RO */
#define RT_REG_CTRL             0x008u  /* WO start, clear stats, irq ack */
#define RT_REG_STATUS           0x00cu  /* RO busy, done, error */
#define RT_REG_IRQ_ENABLE       0x010u  /* RW */
#define RT_REG_MODE             0x014u  /* RW scheme, k, arity, any hit */
#define RT_REG_NODE_BASE        0x018u
#define RT_REG_NODE_COUNT       0x01cu
#define RT_REG_TRI_BASE         0x020u
#define RT_REG_TRI_COUNT        0x024u
#define RT_REG_RAY_BASE         0x028u
#define RT_REG_RAY_COUNT        0x02cu
#define RT_REG_HIT_BASE         0x030u
#define RT_REG_SPILL_BASE       0x034u
#define RT_REG_SPILL_STRIDE     0x038u
#define RT_REG_STACK_ONCHIP     0x03cu
#define RT_REG_STACK_CAPACITY   0x040u
#define RT_REG_MAX_VISITS       0x044u
#define RT_REG_ERR_STATUS       0x048u  /* RO first error: status code */
#define RT_REG_ERR_RAY          0x04cu  /* RO its ray */
#define RT_REG_ERR_ADDR         0x050u  /* RO first memory error: address */
#define RT_REG_ERR_UNIT         0x054u  /* RO its unit */
#define RT_REG_CYCLES           0x060u  /* RO counters of the last launch */
#define RT_REG_RAYS             0x064u
#define RT_REG_ERRORS           0x068u
#define RT_REG_BOX_BUSY         0x06cu
#define RT_REG_TRI_BUSY         0x070u
#define RT_REG_MEM_REQS         0x074u
#define RT_REG_MEM_READ_BYTES   0x078u
#define RT_REG_MEM_WRITE_BYTES  0x07cu
#define RT_REG_CTR_BASE         0x080u  /* RO the per-ray counter sums, rt_pkg::trav_ctr_t */
#define RT_REG_CTR_COUNT        RT_PKG_TRAV_COUNTERS  /* (a count, not an offset) */
#if RT_PKG_TRAV_COUNTERS > 16
#error "rt_pkg.sv: more than 16 counters (TravCounters) overrun RT_REG_EXEC_NODE_FETCHES"
#endif
#define RT_REG_EXEC_NODE_FETCHES 0x0c0u /* RO execution-scheme counters of the last launch */
#define RT_REG_EXEC_LEAF_VISITS 0x0c4u
#define RT_REG_EXEC_TRI_FETCHES 0x0c8u
#define RT_REG_EXEC_BOX_ISSUES  0x0ccu
#define RT_REG_EXEC_BOX_USEFUL  0x0d0u
#define RT_REG_EXEC_TRI_ISSUES  0x0d4u
#define RT_REG_EXEC_TRI_USEFUL  0x0d8u
#define RT_REG_EXEC_PACKETS     0x0dcu
#define RT_REG_LANES            0x0e0u  /* RO box lanes, triangle lanes, slots */
#define RT_REG_PASS_SWITCH      0x0e4u  /* RW cycles between stencil passes */
#define RT_REG_UNITS            0x0e8u  /* RO the slot array's box and triangle units */
#define RT_REG_STENCIL_BASE     0x100u  /* RO step scheduler: passes, enabled, occupied slots per
                                           pass kind, empty lanes (rays left, none left) */
#define RT_REG_STENCIL_COUNT    0x00eu  /* (a count, not an offset) */
#define RT_REG_SLOTS_BASE       0x140u  /* RO slot-cycles: busy, memory, grant, unit, result, held, idle */
#define RT_REG_SLOTS_COUNT      0x007u  /* (a count, not an offset) */

#define RT_ID_VALUE             0x52544143u
#define RT_VERSION_VALUE        0x00000001u

/* RT_REG_CTRL bits */
#define RT_CTRL_START           0
#define RT_CTRL_CLEAR_STATS     1
#define RT_CTRL_IRQ_ACK         2
/* RT_REG_STATUS bits */
#define RT_STATUS_BUSY          0
#define RT_STATUS_DONE          1
#define RT_STATUS_ERROR         2
/* RT_REG_MODE fields: scheme [1:0], short_k [7:4], arity4 [8], any_hit [9],
 * exec [11:10] (RT_MODE_EXEC_*), packet or simd group width code [13:12]
 * (W = 4 << code), simd rule [14] (RT_PKG_SCHED_RULE_E), simd refill [15]
 * (RT_PKG_SCHED_REFILL_E);
 * their positions are RT_MODE_*_SHIFT and RT_MODE_*_BITS below */
#define RT_MODE(scheme, k, arity4, any_hit) \
    (RT_MODE_PUT(SCHEME, scheme) | RT_MODE_PUT(SHORT_K, k) | RT_MODE_PUT(ARITY4, arity4) | \
     RT_MODE_PUT(ANY_HIT, any_hit))
#define RT_MODE_EXEC(exec, wcode) (RT_MODE_PUT(EXEC, exec) | RT_MODE_PUT(PACKET_WCODE, wcode))
#define RT_MODE_MASK            0xfff3u
#define RT_MODE_EXEC_MIMD       0u
#define RT_MODE_EXEC_PACKET     1u
#define RT_MODE_EXEC_STENCIL    2u
#define RT_MODE_EXEC_SIMD       3u
/* RT_REG_LANES fields: box lanes [7:0], triangle lanes [15:8], slots [23:16],
 * bit 24 slot-cycle counters built */
#define RT_LANES_BOX_SHIFT      0
#define RT_LANES_TRI_SHIFT      8
#define RT_LANES_SLOTS_SHIFT    16
#define RT_LANES_SLOT_STATS     24      /* bit: the slot-cycle counters are built */
/* RT_REG_UNITS fields: box units [7:0], triangle units [15:8] (the slot array's) */
#define RT_UNITS_BOX_SHIFT      0
#define RT_UNITS_TRI_SHIFT      8
/* RT_REG_ERR_UNIT values */
#define RT_UNIT_TRAVERSAL       1u      /* a slot's node, triangle or stack access */
#define RT_UNIT_RAY_FETCH       2u
#define RT_UNIT_HIT_WRITE       3u

/* Ray record (32 bytes): org xyz, dir xyz, tmin, tmax (binary32).
 * Hit record (32 bytes): t, u, v, prim, flags (bit 0 hit, bits 11:8 status),
 * nodes, leaves, triangle tests. */
#define RT_RAY_BYTES            32
#define RT_HIT_BYTES            32

/* ---- BEGIN rt_pkg codes: the codes of rtl_model/rtl/rt_pkg.sv that software
 * reads; tests/check_codes.sh checks this block against rt_pkg (RT_X_Y here is
 * field x_y of a struct there, or an enum value XY), tests/check_regmap.sh
 * leaves it out. */

/* RT_REG_MODE, field by field (rt_pkg::mode_t: SCHEME, SHORT_K, ARITY4,
 * ANY_HIT, EXEC, PACKET_WCODE): field F of a MODE value, and a value v in
 * field F */
#define RT_MODE_GET(mode, F) \
    ((uint32_t)(mode) >> RT_PKG_MODE_T_##F##_LSB & ((1u << RT_PKG_MODE_T_##F##_BITS) - 1u))
#define RT_MODE_PUT(F, v) ((uint32_t)(v) << RT_PKG_MODE_T_##F##_LSB)
/* the bits of field F */
#define RT_MODE_FIELD(F) RT_MODE_PUT(F, (1u << RT_PKG_MODE_T_##F##_BITS) - 1u)

/* Hit record flags word (rt_pkg::HitFlagHit, HitFlagStatus): the hit bit and
 * the ray's rt_trav_status */
#define RT_HIT_FLAG_HIT             RT_PKG_HIT_FLAG_HIT
#define RT_HIT_FLAG_STATUS          RT_PKG_HIT_FLAG_STATUS
#define RT_HIT_FLAG_STATUS_BITS     RT_PKG_TRAV_STATUS_E_BITS
#define RT_HIT_FLAGS(hit, status) \
    ((uint32_t)(hit) << RT_HIT_FLAG_HIT | (uint32_t)(status) << RT_HIT_FLAG_STATUS)
#define RT_HIT_FLAGS_HIT(flags) ((uint32_t)(flags) >> RT_HIT_FLAG_HIT & 1u)
#define RT_HIT_FLAGS_STATUS(flags) \
    ((uint32_t)(flags) >> RT_HIT_FLAG_STATUS & ((1u << RT_HIT_FLAG_STATUS_BITS) - 1u))

/* The slot-cycle classes (rt_pkg::slot_cycle_e): RT_REG_SLOTS_BASE + 4 c holds
 * the slot-cycles of class c */
#define RT_CYC_BUSY                 0u   /* steps, or a request granted in this cycle */
#define RT_CYC_MEM                  1u   /* waits for a memory response */
#define RT_CYC_GRANT                2u   /* waits for a memory or triangle unit grant */
#define RT_CYC_UNIT                 3u   /* waits for box or triangle unit results */
#define RT_CYC_RESULT               4u   /* a result waits for the result port */
#define RT_CYC_HELD                 5u   /* held by the step scheduler */
#define RT_CYC_IDLE                 6u   /* no ray */
/* ---- END rt_pkg codes */

#endif
