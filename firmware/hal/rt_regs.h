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
#define RT_REG_CTR_BASE         0x080u  /* RO 10 per-ray counter sums */
#define RT_REG_CTR_COUNT        0x00au  /* (a count, not an offset) */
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
#define RT_REG_STENCIL_BASE     0x100u  /* RO passes, enabled, occupied slots per pass kind */
#define RT_REG_STENCIL_COUNT    0x00cu  /* (a count, not an offset) */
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
 * exec [11:10] (RT_MODE_EXEC_*), packet width code [13:12] (W = 4 << code) */
#define RT_MODE(scheme, k, arity4, any_hit) \
    ((uint32_t)(scheme) | (uint32_t)(k) << 4 | (uint32_t)(arity4) << 8 | (uint32_t)(any_hit) << 9)
#define RT_MODE_EXEC(exec, wcode) ((uint32_t)(exec) << 10 | (uint32_t)(wcode) << 12)
#define RT_MODE_MASK            0x3ff3u
#define RT_MODE_EXEC_MIMD       0u
#define RT_MODE_EXEC_PACKET     1u
#define RT_MODE_EXEC_STENCIL    2u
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

#endif
