// rt_pkg: types and parameters shared by the accelerator's RTL.
// Refer to items as rt_pkg::name (Debian's yosys reads no import statements).
package rt_pkg;

  // Canonical quiet NaN produced by every unit.
  localparam logic [31:0] F32QNaN    = 32'h7fc0_0000;
  localparam logic [31:0] F32PosInf  = 32'h7f80_0000;
  localparam logic [31:0] F32NegInf  = 32'hff80_0000;
  localparam logic [31:0] F32One     = 32'h3f80_0000;
  // Far-distance widening of the slab test: 1 + 2^-21 (see docs/datapath.md).
  localparam logic [31:0] BoxRobustScale = 32'h3f80_0004;
  // Box growth: 2^-18 of the box's largest offset from the ray origin.
  localparam logic [31:0] BoxGrow = 32'h3680_0000;

  // Latencies in cycles from valid_i to valid_o; each unit accepts one
  // operation per cycle.
  localparam int unsigned FpAddLatency  = 3;
  localparam int unsigned FpMulLatency  = 2;
  localparam int unsigned FpDet2Latency = 4;
  localparam int unsigned FpCmpLatency  = 1;
  localparam int unsigned FpDivBitsPerStage = 2;
  localparam int unsigned FpDivQuotBits = 26;   // 24 result bits, a round bit, one for normalisation
  localparam int unsigned FpDivLatency  = FpDivQuotBits / FpDivBitsPerStage + 2;
  localparam int unsigned RaySetupLatency = FpDivLatency;
  localparam int unsigned BoxLatency    = FpAddLatency + (3 * FpCmpLatency + FpMulLatency
                                          + FpAddLatency) + FpMulLatency + 5 * FpCmpLatency
                                          + FpMulLatency;
  // Cycles after a box test enters the box unit at which its stages read
  // the ray's inverse direction, tmin and tmax (rt_box_unit's LateRay).
  localparam int unsigned BoxInvDelay  = 2 * FpAddLatency + 3 * FpCmpLatency + FpMulLatency;
  localparam int unsigned BoxTminDelay = BoxInvDelay + FpMulLatency + FpCmpLatency;
  localparam int unsigned BoxTmaxDelay = BoxTminDelay + 2 * FpCmpLatency;
  localparam int unsigned TriLatency    = 2 * FpAddLatency + FpMulLatency + FpDet2Latency
                                          + 2 * FpAddLatency + FpDivLatency + FpMulLatency
                                          + FpCmpLatency;

  // ---- BEGIN codes shared with software
  // The C model, firmware/hal and sim take the codes below from
  // rt_pkg_codes.h, which rtl_model/rt_pkg_codes.awk writes from this section
  // at build time (its header says what each item becomes); the suite `codes`
  // (tests/check_codes.sh) checks the C side against this section.

  // Traversal scheme, MODE[1:0] (rt_trav_scheme in rtl_model/cmodel/rt_trav.h)
  typedef enum logic [1:0] {
    TravFullStack       = 2'd0,
    TravShortStack      = 2'd1,   // k entries, restart-trail fallback
    TravRestartTrail    = 2'd2,   // stackless (Laine 2010)
    TravParentBacktrack = 2'd3    // stackless (Hapala et al. 2011)
  } trav_scheme_e;

  // A ray's status, hit record flags[11:8] (rt_trav_status)
  typedef enum logic [3:0] {
    StatusOk        = 4'd0,
    StatusMem       = 4'd1,   // a fetch or spill outside device memory
    StatusNode      = 4'd2,   // child count 0 or above the arity
    StatusNodeIndex = 4'd3,   // interior child index >= node_count
    StatusTriIndex  = 4'd4,   // leaf range past tri_count
    StatusDepth     = 4'd5,   // deeper than MaxDepth levels
    StatusStack     = 4'd6,   // full stack past its spill capacity
    StatusParent    = 4'd7,   // a node is not a child of its parent
    StatusVisits    = 4'd8    // more node and leaf visits than max_visits
  } trav_status_e;

  // The kind of step a slot is at: the stencil's tag (rt_step_kind in
  // rtl_model/cmodel/rt_exec.h)
  typedef enum logic [1:0] {
    StepSetup = 2'd0,   // ray set-up and its first tmax product
    StepNode  = 2'd1,   // node fetch, box tests, order, pushes
    StepLeaf  = 2'd2,   // a leaf's triangle tests
    StepPop   = 2'd3    // a pop, fill, restart or climb
  } step_kind_e;
  localparam int unsigned StepKinds = 4;

  // The step scheduler's policy (rt_step_sched): which slots may issue
  typedef enum logic [0:0] {
    SchedMimd    = 1'b0,   // every slot
    SchedStencil = 1'b1    // per group, the slots at the step kind its rule picks
  } sched_policy_e;
  // How a group of the step scheduler picks the kind of its next pass;
  // under exec simd, MODE simd_rule
  typedef enum logic [0:0] {
    RuleMajority = 1'b0,   // if-if and the stencil: the kind most of its slots wait for; the lower kind on a tie
    RuleLeafLast = 1'b1    // while-while: a leaf only when every slot with a ray waits for one; else RuleMajority over the other kinds
  } sched_rule_e;
  // When the slots of a group take new rays; under exec simd, MODE simd_refill
  typedef enum logic [0:0] {
    RefillGroup = 1'b0,    // simd: the group takes its next W rays when every slot of it is done
    RefillLane  = 1'b1     // the stencil and simd+persistent: a slot whose ray ended takes the next ray
  } sched_refill_e;

  // Execution scheme, MODE[11:10] (RT_MODE_EXEC_* in firmware/hal/rt_regs.h)
  typedef enum logic [1:0] {
    ExecMimd    = 2'd0,   // independent slots
    ExecPacket  = 2'd1,   // ray packets on the packet engine
    ExecStencil = 2'd2,   // stencil multipass over the slot array
    ExecSimd    = 2'd3    // SIMD lockstep groups of W slots
  } exec_mode_e;

  // The MODE register (rt_regs_pkg::RegMode), field by field
  typedef struct packed {
    logic [15:0]  reserved_hi;   // [31:16]
    sched_refill_e simd_refill;  // [15] simd: when lanes take new rays
    sched_rule_e  simd_rule;     // [14] simd: the pass rule (while-while, if-if)
    logic [1:0]   packet_wcode;  // [13:12] packet width, or simd group width, 4 << code
    exec_mode_e   exec;          // [11:10]
    logic         any_hit;       // [9]
    logic         arity4;        // [8] BVH4 (else BVH2)
    logic [3:0]   short_k;       // [7:4] short-stack entries
    logic [1:0]   reserved_lo;   // [3:2]
    trav_scheme_e scheme;        // [1:0]
  } mode_t;

  // Hit record flags word: bit 0 hit, bits 11:8 status
  localparam int unsigned HitFlagHit    = 0;
  localparam int unsigned HitFlagStatus = 8;
  function automatic logic [31:0] hit_flags(input logic hit, input trav_status_e status);
    hit_flags = '0;
    hit_flags[HitFlagHit] = hit;
    hit_flags[HitFlagStatus +: 4] = status;
  endfunction

  // A ray's counters (rt_trav_counters, same names and order; the launch counters
  // sum them): 32 bits each, nodes at bits 31:0; a new one goes at the top,
  // TravCounters (at most 16) one more
  localparam int unsigned TravCounters = 10;
  typedef struct packed {
    logic [31:0] fill_bytes;    // full stack: bytes read back
    logic [31:0] spill_bytes;   // full stack: bytes written to device memory
    logic [31:0] pop_bytes;     // stack bytes popped (on chip)
    logic [31:0] push_bytes;    // stack bytes pushed (on chip)
    logic [31:0] max_depth;     // most stack entries held at once
    logic [31:0] restarts;      // returns to the root (trail schemes)
    logic [31:0] tri_tests;     // triangle tests
    logic [31:0] box_tests;     // box tests, one per child of a fetched node
    logic [31:0] leaves;        // leaves whose triangles were tested
    logic [31:0] nodes;         // interior node fetches
  } trav_ctr_t;

  // The slot-cycle counters' classes (stats slots.*, RegSlotsBase + 4 c):
  // every slot in every launch cycle is in exactly one
  typedef enum logic [2:0] {
    CycBusy   = 3'd0,   // steps, or a request granted in this cycle
    CycMem    = 3'd1,   // waits for a memory response
    CycGrant  = 3'd2,   // waits for a memory or triangle unit grant
    CycUnit   = 3'd3,   // waits for box or triangle unit results
    CycResult = 3'd4,   // a result waits for the result port
    CycHeld   = 3'd5,   // held by the step scheduler
    CycIdle   = 3'd6    // no ray
  } slot_cycle_e;
  localparam int unsigned SlotCycleClasses = 7;
  // ---- END codes shared with software

  // A ray slot's stack entry (rt_trav_stack): the child to enter, its entry
  // distance and, for the short stack, where it sits in the trail
  typedef struct packed {
    logic        last;    // the last child of its node that needed a visit
    logic [1:0]  pos;     // its position in the node's order
    logic [5:0]  level;   // the node's level
    logic [31:0] tnear;
    logic [31:0] cref;    // child reference
  } stack_entry_t;
  // its width, for parameters (yosys 0.23 takes no $bits of a type; the
  // slot checks the two agree)
  localparam int unsigned StackEntryBits = 1 + 2 + 6 + 32 + 32;

  // What a traversal slot's memory request reads or writes (rt_trav_core
  // forms the address): a BVH node, a triangle record, a stack entry.
  typedef enum logic [1:0] {
    MemNode  = 2'd0,
    MemTri   = 2'd1,
    MemStack = 2'd2
  } mem_kind_e;

  // What a traversal slot does in a cycle (rt_trav_slot's activity_o)
  typedef enum logic [2:0] {
    SlotBusy   = 3'd0,  // its state machine steps
    SlotMem    = 3'd1,  // waits for a memory response
    SlotMemReq = 3'd2,  // a memory request, granted or waiting
    SlotTriReq = 3'd3,  // a triangle unit request
    SlotUnit   = 3'd4,  // waits for box or triangle unit results
    SlotResult = 3'd5,  // a result waits for the result port
    SlotIdle   = 3'd6   // no ray
  } slot_activity_e;


  // Exponent of a term inside the units: the biased exponent of the
  // significand's leading one, wide and signed so that products and
  // cancellations cannot wrap.
  localparam int unsigned ExpW = 12;

  typedef enum logic [1:0] {
    FpZero   = 2'd0,   // zero, or a denormal read as zero
    FpNormal = 2'd1,
    FpInf    = 2'd2,
    FpNaN    = 2'd3
  } fp_class_e;

  // ---- helpers of the units' pipeline stages ----
  // The units compute each stage inside its clocked process, only for a
  // valid operation, so that a simulator skips the stages that hold no work
  // (synthesis gives enable flops); these functions are those stages' parts.

  // Class of a binary32 operand from its exponent and fraction fields;
  // denormals read as zero (DAZ).
  function automatic fp_class_e fp_class(input logic [30:0] x);
    if (x[30:23] == 8'd0) begin
      fp_class = rt_pkg::FpZero;
    end else if (x[30:23] == 8'hff) begin
      fp_class = (x[22:0] != 23'd0) ? rt_pkg::FpNaN : rt_pkg::FpInf;
    end else begin
      fp_class = rt_pkg::FpNormal;
    end
  endfunction

  // Class of the exact product of two classified operands: NaN for a NaN
  // operand or 0 * inf, else inf, zero or normal.
  function automatic fp_class_e prod_class(input fp_class_e x, input fp_class_e y);
    if (x == rt_pkg::FpNaN || y == rt_pkg::FpNaN) begin
      prod_class = rt_pkg::FpNaN;
    end else if (x == rt_pkg::FpInf || y == rt_pkg::FpInf) begin
      prod_class = (x == rt_pkg::FpZero || y == rt_pkg::FpZero) ? rt_pkg::FpNaN : rt_pkg::FpInf;
    end else if (x == rt_pkg::FpZero || y == rt_pkg::FpZero) begin
      prod_class = rt_pkg::FpZero;
    end else begin
      prod_class = rt_pkg::FpNormal;
    end
  endfunction

  // Count of leading zeros of x (64 when x is zero), by halving: each step
  // tests the upper half of what is left and shifts it out when it is zero.
  // Written with selects rather than if statements, so that a simulator
  // compiles it without data-dependent branches.
  function automatic logic [6:0] lzc64(input logic [63:0] x);
    logic [63:0] v0, v1, v2, v3;
    /* verilator lint_off UNUSEDSIGNAL */
    logic [63:0] v4;   // only its top two bits are read
    /* verilator lint_on UNUSEDSIGNAL */
    logic [5:0]  z;
    z[5] = x[63:32] == 32'd0;
    v0   = z[5] ? {x[31:0], 32'd0} : x;
    z[4] = v0[63:48] == 16'd0;
    v1   = z[4] ? {v0[47:0], 16'd0} : v0;
    z[3] = v1[63:56] == 8'd0;
    v2   = z[3] ? {v1[55:0], 8'd0} : v1;
    z[2] = v2[63:60] == 4'd0;
    v3   = z[2] ? {v2[59:0], 4'd0} : v2;
    z[1] = v3[63:62] == 2'd0;
    v4   = z[1] ? {v3[61:0], 2'd0} : v3;
    z[0] = !v4[63];
    // a zero x leaves v4[62] zero as well: one more count
    lzc64 = {1'b0, z} + {6'd0, z[0] && !v4[62]};
  endfunction

  // Index of the lowest set bit of x (0 when x is zero), by halving: four
  // selects instead of a loop over the bits.
  function automatic logic [3:0] lowest16(input logic [15:0] x);
    logic [15:0] v;
    v = x;
    lowest16[3] = v[7:0] == 8'd0;
    v = lowest16[3] ? {8'd0, v[15:8]} : v;
    lowest16[2] = v[3:0] == 4'd0;
    v = lowest16[2] ? {4'd0, v[15:4]} : v;
    lowest16[1] = v[1:0] == 2'd0;
    v = lowest16[1] ? {2'd0, v[15:2]} : v;
    lowest16[0] = !v[0];
  endfunction

  // A binary32 with these exponent and fraction fields is a NaN (quiet or
  // signalling).
  function automatic logic fp_is_nan(input logic [30:0] x);
    fp_is_nan = (x[30:23] == 8'hff) && (x[22:0] != 23'd0);
  endfunction

  // binary32 a < b and a == b as rt_fp_lt / rt_fp_eq of the C model:
  // denormals read as zero, -0 == +0, a NaN operand unordered (both false).
  // Combinational, for the traversal slots, the ray set-up and rt_fp_cmp.
  function automatic logic fp_lt(input logic [31:0] a_in, input logic [31:0] b_in);
    logic [31:0] a, b;
    logic        mag_lt;
    a = (a_in[30:23] == 8'h00) ? {a_in[31], 31'b0} : a_in;
    b = (b_in[30:23] == 8'h00) ? {b_in[31], 31'b0} : b_in;
    // same signs: compare magnitudes (reversed for negatives); -0 < +0 is false
    mag_lt = a[31] ? (a[30:0] > b[30:0]) : (a[30:0] < b[30:0]);
    fp_lt  = !fp_is_nan(a_in[30:0]) &&
             !fp_is_nan(b_in[30:0]) &&
             !(a[30:0] == 31'd0 && b[30:0] == 31'd0) && ((a[31] != b[31]) ? a[31] : mag_lt);
  endfunction
  function automatic logic fp_eq(input logic [31:0] a_in, input logic [31:0] b_in);
    logic [31:0] a, b;
    a     = (a_in[30:23] == 8'h00) ? {a_in[31], 31'b0} : a_in;
    b     = (b_in[30:23] == 8'h00) ? {b_in[31], 31'b0} : b_in;
    fp_eq = !fp_is_nan(a_in[30:0]) &&
            !fp_is_nan(b_in[30:0]) &&
            ((a == b) || (a[30:0] == 31'd0 && b[30:0] == 31'd0));
  endfunction

  // Round a normalised significand to binary32, nearest-even. The value is
  // sig / 2^63 * 2^(exp - 127) (sig[63] = 1, callers align narrower
  // significands to bit 63), plus a sticky bit for anything below sig.
  // Overflow gives infinity; a rounded result below 2^-126 becomes zero of
  // the same sign (FTZ).
  function automatic logic [31:0] fp_round(input logic sign, input logic signed [ExpW-1:0] exp,
                                           input logic [63:0] sig, input logic sticky);
    logic                   inc;
    // The hidden one of mant_r (bit 23) is implied by the exponent field.
    /* verilator lint_off UNUSEDSIGNAL */
    logic [24:0]            mant_r;
    /* verilator lint_on UNUSEDSIGNAL */
    logic signed [ExpW-1:0] exp_r;
    inc    = sig[39] & ((|sig[38:0]) | sticky | sig[40]);
    mant_r = {1'b0, sig[63:40]} + {24'd0, inc};
    // On a carry mant_r is 2^24: its low 23 bits are already the zero fraction.
    exp_r  = exp + {{(ExpW-1){1'b0}}, mant_r[24]};
    if (exp_r >= 255) begin
      fp_round = {sign, 8'hff, 23'd0};
    end else if (exp_r <= 0) begin
      fp_round = {sign, 31'd0};
    end else begin
      fp_round = {sign, exp_r[7:0], mant_r[22:0]};
    end
  endfunction

  // A fetched node as the traversal cores read it (docs/memory-formats.md:
  // boxes at 192 k; BVH2 references at 384, parent 448, meta 480; BVH4
  // references at 768, parent 896, meta 928 and the octant orders at 960),
  // with the checks of the C model's rt_node_decode() and
  // rt_node_sign_order() (rtl_model/cmodel/rt_trav_node.h).
  typedef struct packed {
    logic [2:0]   cnt;        // children
    logic [127:0] refs;       // reference k at 32 k
    logic [31:0]  parent;
    logic [7:0]   sord;       // the ray's sign order: the slot at position j at 2 j
    trav_status_e err;        // of the count and reference checks
    logic         order_ok;   // the sign order names each child once
  } node_dec_t;
  // its width (yosys 0.23 takes no $bits of a type; trav_status_e is 4 bits)
  localparam int unsigned NodeDecBits = 3 + 128 + 32 + 8 + 4 + 1;

  // signs: the sign bits {z, y, x} of the ray's inverse direction. The
  // lowest failing child decides the status, as in the C model: StatusNode for
  // a count outside 1 .. arity, StatusNodeIndex for an interior child at or
  // past node_count, StatusTriIndex for a leaf range past tri_count.
  // BVH2: slot 0 first when the sign on the split axis is clear (no order
  // for axis 3); BVH4: the order byte of the ray's octant. The result is
  // node_dec_t's bits (a plain vector: yosys 0.23 infers a latch for a
  // struct-valued function called under a condition in a combinational
  // block).
  function automatic logic [NodeDecBits-1:0] node_decode(input logic [1023:0] d, input logic arity4,
                                                         input logic [2:0] signs,
                                                         input logic [31:0] node_count,
                                                         input logic [31:0] tri_count);
    /* verilator lint_off UNUSEDSIGNAL */
    logic [31:0] meta;   // count and axis; the other bits are reserved
    /* verilator lint_on UNUSEDSIGNAL */
    logic [1:0] axis;
    logic [7:0] obyte;
    logic [3:0] seen;
    logic       first;
    logic [2:0]   cnt;
    logic [127:0] refs;
    logic [31:0]  parent;
    logic [7:0]   sord;
    trav_status_e err;
    logic         order_ok;
    meta     = arity4 ? d[928 +: 32] : d[480 +: 32];
    parent = arity4 ? d[896 +: 32] : d[448 +: 32];
    cnt    = meta[2:0];
    axis     = meta[5:4];
    for (int k = 0; k < 4; k++) refs[32*k +: 32] = arity4 ? d[768 + 32*k +: 32] : d[384 + 32*k +: 32];
    err = rt_pkg::StatusOk;
    if (cnt == 3'd0 || cnt > (arity4 ? 3'd4 : 3'd2)) begin
      err = rt_pkg::StatusNode;
    end else begin
      for (int k = 3; k >= 0; k--) begin
        if (3'(k) < cnt) begin
          if (!refs[32*k+31] && {1'b0, refs[32*k +: 31]} >= node_count) err = rt_pkg::StatusNodeIndex;
          if (refs[32*k+31] &&
              ({5'b0, refs[32*k+4 +: 27]} + {28'b0, refs[32*k +: 4]} + 32'd1) > tri_count)
            err = rt_pkg::StatusTriIndex;
        end
      end
    end
    seen = '0;
    if (arity4) begin
      obyte  = d[960 + 8*signs +: 8];
      sord = obyte;
      for (int j = 0; j < 4; j++) begin
        if (3'(j) < cnt) seen[obyte[2*j +: 2]] = 1'b1;
      end
    end else begin
      obyte  = '0;
      first  = (cnt == 3'd2 && axis != 2'd3) ? signs[axis] : 1'b0;
      sord = {5'b0, !first, 1'b0, first};
      seen   = (axis == 2'd3) ? 4'b0 : ((cnt == 3'd2) ? 4'b0011 : 4'b0001);
    end
    order_ok = seen == 4'((5'd1 << cnt) - 5'd1);
    // node_dec_t's fields in order: yosys 0.23 cannot resolve a struct
    // variable's members inside a function, so the fields are plain locals.
    node_decode = {cnt, refs, parent, sord, err, order_ok};
  endfunction

endpackage
