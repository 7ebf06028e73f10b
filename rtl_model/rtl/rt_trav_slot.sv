// rt_trav_slot: one ray slot of the traversal core. It holds a ray's whole
// traversal state and steps it through the scheme chosen by cfg_scheme_i;
// the steps and the counters are those of rt_traverse() in
// rtl_model/cmodel/rt_trav.c, and docs/traversal.md draws the slot's blocks
// and describes the schemes.
//
// The slot is a sequencer over its state blocks: the ray's stack
// (rt_trav_stack: full and short stack), its restart trail (rt_trav_trail:
// short stack and restart trail) and parent backtracking's scan and climb
// (rt_trav_climb). Each cycle the sequencer (always_comb, from the slot's
// own registers) decides the state's next state, the registers' next values
// (_d) and the operation each block takes; the edge is taken when the event
// the state waits for arrives (a ray, its first tmax product, a grant, a
// memory response, the end of its box phase, the result's acknowledge), or
// at once in a state that waits for nothing. A memory response's error, the
// node decoder's verdict and a filled entry's distance select the outcome
// at that edge. The slot shares the box units, the triangle units, the
// memory port and the node decoder at the memory response with the other
// slots: it raises a request and waits for the core's grant, with at most
// one memory request outstanding.
//
// The core may gate the slot's clock: stall_o says that the slot's state
// cannot change in this cycle unless one of its events arrives, and the core
// then stops its clock until one does. The slot copies the launch
// configuration it reads when a ray starts, so its logic reads only its own
// registers and the events of the cycle.
module rt_trav_slot #(
  parameter int unsigned StackDepth = 8,     // on-chip stack entries, power of two, >= 8
  localparam int unsigned SpW = $clog2(StackDepth)
) (
  input  logic          clk_i,
  input  logic          rst_ni,

  // launch configuration, stable while any slot is busy; cfg_status_i: the
  // core's check of it (StatusNodeIndex for an empty BVH, StatusStack for a
  // stack the slot cannot hold)
  input  rt_pkg::trav_scheme_e cfg_scheme_i,
  input  rt_pkg::trav_status_e cfg_status_i,
  input  logic [3:0]    cfg_short_k_i,
  input  logic [SpW:0]  cfg_stack_onchip_i,   // at most StackDepth (cfg_status_i)
  input  logic [15:0]   cfg_stack_capacity_i,
  input  logic          cfg_any_hit_i,
  input  logic [31:0]   cfg_max_visits_i,

  // a set-up ray (rt_ray_prep), taken when start_i is high in idle
  input  logic          start_i,
  input  logic [31:0]   ray_id_i,
  input  logic [95:0]   ray_org_i,
  input  logic [95:0]   ray_inv_dir_i,
  input  logic [31:0]   ray_tmin_i,
  input  logic [31:0]   ray_tmax_i,
  input  logic [5:0]    ray_k_i,         // {kz, ky, kx}
  input  logic [95:0]   ray_shear_i,     // {sz, sy, sx}
  output logic          idle_o,
  // the ray's tmax * (1 + 2^-21), from the core's multiplier, in SInit
  input  logic          init_i,
  input  logic [31:0]   init_tmax_s_i,
  output logic          stall_o,      // nothing can change without an event

  // stencil (docs/execution-schemes.md): the slot's tag is the kind of the
  // step it is at (valid while it holds a ray and is not ending it); fresh
  // says it is at the start of that step; hold_i keeps its state
  input  logic          hold_i,
  output logic          step_valid_o,
  output rt_pkg::step_kind_e step_kind_o,
  output logic          step_fresh_o,
  // what the slot does in this cycle, for the slot-cycle counters
  // (rt_pkg::Slot*: busy, waiting for memory, a memory or triangle request,
  // waiting for unit results, a result waiting for the port, idle)
  output rt_pkg::slot_activity_e activity_o,

  // the slot's ray as the units need it (tmax: the current closest hit)
  output logic [95:0]   org_o,
  output logic [95:0]   inv_dir_o,
  output logic [31:0]   tmin_o,
  output logic [31:0]   tmax_o,
  output logic [5:0]    k_o,
  output logic [95:0]   shear_o,

  // memory port (through the core's arbiter, which forms the address from
  // the kind and the index: node, triangle, or stack entry of this slot)
  output logic          mem_req_o,
  input  logic          mem_gnt_i,
  output rt_pkg::mem_kind_e mem_kind_o,
  output logic [31:0]   mem_index_o,
  output logic          mem_we_o,
  output logic [63:0]   mem_wdata_o,
  input  logic          mem_rsp_i,
  input  logic          mem_err_i,
  input  logic [319:0]  mem_data_i,   // a triangle or a stack entry
  // the node of a node response, as the core's decoder reads it for this
  // slot's ray (its err includes parent backtracking's order check, so
  // order_ok is not read), and whether its parent reference is within the BVH
  /* verilator lint_off UNUSEDSIGNAL */
  input  rt_pkg::node_dec_t node_i,
  /* verilator lint_on UNUSEDSIGNAL */
  input  logic          node_parent_ok_i,

  // box unit: the core keeps the node's boxes (from the memory response
  // while the slot waits for its node: node_wait_o), issues them and
  // collects their results while the slot waits in SBox (stalled), and
  // raises box_done_i in the cycle after the last result; box_hit_i and
  // box_tnear_i carry the results of box k at bit k / 32 k in that cycle
  output logic          box_req_o,
  output logic [2:0]    box_cnt_o,
  output logic          node_wait_o,     // SNodeWait: the core keeps the node's boxes
  input  logic          box_done_i,
  input  logic [3:0]    box_hit_i,
  input  logic [127:0]  box_tnear_i,

  // triangle unit
  output logic          tri_req_o,
  input  logic          tri_gnt_i,
  output logic [287:0]  tri_vert_o,
  output logic [31:0]   tri_prim_o,
  input  logic          tri_rsp_i,
  input  logic [31:0]   tri_rsp_prim_i,
  input  logic          tri_rsp_hit_i,
  input  logic [31:0]   tri_rsp_t_i,
  input  logic [31:0]   tri_rsp_u_i,
  input  logic [31:0]   tri_rsp_v_i,

  // result, held until done_ack_i
  output logic          done_o,
  input  logic          done_ack_i,
  output logic [31:0]   res_id_o,
  output rt_pkg::trav_status_e res_status_o,
  output logic          res_hit_o,
  output logic [31:0]   res_prim_o,
  output logic [31:0]   res_t_o,
  output logic [31:0]   res_u_o,
  output logic [31:0]   res_v_o,
  output rt_pkg::trav_ctr_t res_ctr_o
);
  localparam int unsigned MaxDepth = 64;          // RT_BVH_MAX_DEPTH
  localparam int unsigned MaxStack = 512;         // the C model's FULL_STACK bound
  localparam logic [31:0] NoParent = 32'hffff_ffff;
  localparam logic [31:0] FullEntryBytes  = 32'd8;
  localparam logic [31:0] ShortEntryBytes = 32'd9;

  typedef enum logic [4:0] {
    SIdle, SInit, SCheck, SNodeReq, SNodeWait, SBox, SDecide,
    SPush, SSpillReq, SSpillWait, SChild, SPop, SFillReq, SFillWait, SLeaf,
    STriReq, STriWait, STriIssue, STriDrain, SLeafEnd, STmax, SPbScan, SPbUp,
    SPbUpFind, SDrain, SDone
  } state_e;

  // The event a state waits for before it takes its edge (WNone: the
  // sequencer's go decides), an index into the cycle's events below
  typedef enum logic [2:0] {
    WNone, WStart, WInit, WGnt, WRsp, WBox, WTriGnt, WAck
  } wait_e;

  // Where the ray is in the BVH: the sequencer's walk registers (the child
  // to enter next and the visits left are registers of their own: they load
  // from inputs too)
  typedef struct packed {
    logic [31:0]       idx;        // node being fetched or held
    logic [6:0]        level;      // its level (trail and parent schemes)
    logic signed [7:0] pop_level;  // trail schemes: the levels below are finished
    logic [2:0]        q;          // the held node: position taken,
    logic [2:0]        lastp;      // the last position hit,
    logic [2:0]        push_p;     // the next position to push
  } walk_t;

  // The ray's closest hit so far (t: the tmax the units test against);
  // written as {hit, prim, t, u, v}
  typedef struct packed {
    logic        hit;
    logic [31:0] prim;
    logic [31:0] t;
    logic [31:0] u;
    logic [31:0] v;
  } best_t;

  // binary32 comparison a <= b (rt_pkg::fp_lt, fp_eq: DAZ, NaN unordered)
  function automatic logic f_le(input logic [31:0] a, input logic [31:0] b);
    f_le = rt_pkg::fp_lt(a, b) || rt_pkg::fp_eq(a, b);
  endfunction

  // {found, position}: the first position at or after start set in mask
  function automatic logic [3:0] first_from(input logic [3:0] mask, input logic [2:0] start);
    first_from = '0;
    for (int p = 3; p >= 0; p--) begin
      if (mask[p] && 3'(p) >= start) first_from = {1'b1, 3'(p)};
    end
  endfunction

  // ---- registers ----
  // sequencer
  state_e               state_q, state_d;
  state_e               prev_q;         // the state before the last edge
  rt_pkg::trav_status_e status_q, status_d;
  walk_t                walk_q, walk_d;
  logic [31:0]          cref_q, cref_d;       // the child to enter next
  logic [31:0]          visits_q, visits_d;   // node and leaf visits left
  rt_pkg::trav_ctr_t    ctr_q, ctr_d;
  best_t                best_q, best_d;
  logic [31:0]          tmax_s_q, tmax_s_d;   // best_q.t * (1 + 2^-21)
  // the ray and its launch's configuration, from start_i
  logic [31:0]          id_q, tmin_q, tmax0_q;
  logic [95:0]          org_q, inv_q, shear_q;
  logic [5:0]           k_q;
  rt_pkg::trav_scheme_e scheme_q;
  rt_pkg::trav_status_e cfg_status_q;
  logic [SpW:0]         onchip_q;       // the full stack's on-chip share
  logic [15:0]          capacity_q;     // and its capacity
  logic [3:0]           short_k_q;
  logic                 any_hit_q;
  // the held node (its boxes are in the core) and its box results
  logic [31:0]          node_ref_q [4]; // child references by slot
  logic [31:0]          node_parent_q;
  logic                 parent_ok_q;    // node_parent_q within the BVH
  logic [2:0]           cnt_q;
  logic [7:0]           sord_q;         // sign order, the slot at position j at 2j
  logic [3:0]           hit_q;
  logic [31:0]          tnear_q [4];
  // the leaf: its triangles, their issue and results, its best hit
  logic [31:0]          lf_first_q;
  logic [4:0]           lf_cnt_q, lf_i_q, lf_rcv_q, tri_inflight_q;
  logic                 lf_found_q;
  logic [31:0]          lf_prim_q, lf_t_q, lf_u_q, lf_v_q;
  logic [287:0]         tri_vert_q;
  logic [31:0]          tri_prim_q;

  // ---- the cycle's edge ----
  wait_e  wait_d;        // what the state waits for
  logic   go_d;          // WNone: the state takes its edge in this cycle
  // the event the state waits for has arrived (WNone: the state's go);
  // events: the cycle's events by wait_e
  function automatic logic fires(input wait_e w, input logic go, input logic [7:1] events);
    fires = (w == WNone) ? go : events[w];
  endfunction

  // ---- the held node in its traversal order ----
  // distance order: rank by (tnear, slot); parent backtracking: sign order
  logic use_order;
  assign use_order = (state_q == SDecide) || (state_q == SPush) || (state_q == SPbScan) ||
                     (state_q == SPbUpFind);
  logic [1:0]   dord [4];
  logic [1:0]   rank [4];
  logic [1:0]   ord [4];       // the slot at each position
  logic [3:0]   hp, hlive;     // position hit; hit within the closest distance
  logic [127:0] pos_ref;       // the reference at each position, at 32 p
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    for (int p = 0; p < 4; p++) begin
      dord[p] = 2'(p);
      rank[p] = '0;
    end
    if (use_order) begin
      for (int i = 0; i < 4; i++) begin
        for (int j = 0; j < 4; j++) begin
          if (j != i && 3'(j) < cnt_q &&
              (rt_pkg::fp_lt(tnear_q[j], tnear_q[i]) || (j < i && rt_pkg::fp_eq(tnear_q[j], tnear_q[i]))))
            rank[i] = rank[i] + 2'd1;
        end
        if (3'(i) < cnt_q) dord[rank[i]] = 2'(i);
      end
    end
    for (int p = 0; p < 4; p++) begin
      ord[p]   = (scheme_q == rt_pkg::TravParentBacktrack) ? sord_q[2*p +: 2] : dord[p];
      pos_ref[32*p +: 32] = node_ref_q[ord[p]];
      hp[p]    = 1'b0;
      hlive[p] = 1'b0;
      if (use_order) begin
        hp[p]    = (3'(p) < cnt_q) && hit_q[ord[p]];
        hlive[p] = hp[p] && f_le(tnear_q[ord[p]], tmax_s_q);
      end
    end
  end
  /* verilator tracing_on */

  // the blocks' read ports (below)
  logic       tr_found;                  // trail: a level to restart from
  logic [1:0] tr_rd_pos;                 // trail: the position at the node's level
  rt_pkg::stack_entry_t stk_top;
  /* verilator lint_off UNUSEDSIGNAL */
  rt_pkg::stack_entry_t stk_bot;         // a spill writes its child and distance
  /* verilator lint_on UNUSEDSIGNAL */
  logic [SpW:0] used_q;                  // stack: entries on chip
  logic [15:0]  depth_q;                 // full stack: entries in all
  logic [15:0]  sp_q;                    // full stack: entries in device memory
  logic       up, scan_found, from_found;
  logic [1:0] scan_p;

  // the decision at the held node: the first hit position at or after the
  // trail's (0 for the full stack), and the last hit position
  logic [2:0] dec_start, dec_q, dec_lastp;
  logic       dec_found;
  /* verilator tracing_off */
  always_comb begin
    dec_start = (scheme_q == rt_pkg::TravFullStack) ? 3'd0 : {1'b0, tr_rd_pos};
    dec_found = 1'b0;
    dec_q     = '0;
    dec_lastp = '0;
    if (use_order) begin
      {dec_found, dec_q} = first_from(hp, dec_start);
      for (int p = 0; p < 4; p++) begin
        if (hp[p] && 3'(p) >= dec_q) dec_lastp = 3'(p);
      end
    end
  end
  /* verilator tracing_on */

  logic full, parent, trail_scheme, pushes;
  assign full         = scheme_q == rt_pkg::TravFullStack;
  assign parent       = scheme_q == rt_pkg::TravParentBacktrack;
  assign trail_scheme = (scheme_q == rt_pkg::TravShortStack) || (scheme_q == rt_pkg::TravRestartTrail);
  assign pushes       = full || (scheme_q == rt_pkg::TravShortStack);
  logic push_full, push_spill;    // SPush: the full stack is at its capacity, its on-chip share
  assign push_full  = 32'(depth_q) >= 32'(capacity_q) || 32'(depth_q) >= MaxStack;
  assign push_spill = used_q == onchip_q;
  logic [31:0] push_held;         // SPush: the entries held after the push
  assign push_held  = (full ? 32'(depth_q) : 32'(used_q)) + 32'd1;
  logic top_near;                 // SPop: the top entry is within the closest distance

  // the ray's tmax * (1 + 2^-21), recomputed when a leaf lowers it (the
  // core computes the first one: init_i)
  logic        mul_valid;
  logic [31:0] mul_res;
  rt_fp_mul #(.SyncReset (1'b1)) u_tmax_mul (
    .clk_i    (clk_i),
    .rst_ni   (rst_ni),
    .valid_i  (state_q == SLeafEnd && lf_found_q),
    .a_i      (lf_t_q),
    .b_i      (rt_pkg::BoxRobustScale),
    .valid_o  (mul_valid),
    .result_o (mul_res)
  );

  // ---- the sequencer: the state's edge, what it changes and the blocks'
  // operations ----
  logic stk_push, stk_pop, stk_spill, stk_fill;      // rt_trav_stack
  logic tr_decide, tr_restore, tr_restart;           // rt_trav_trail
  logic cl_descend, cl_take, cl_climb, cl_resume;    // rt_trav_climb
  logic leaf_open;                                   // SLeaf: the leaf's registers start
  /* verilator tracing_off */
  always_comb begin
    state_d  = state_q;
    status_d = status_q;
    walk_d   = walk_q;
    cref_d   = cref_q;
    visits_d = visits_q;
    {stk_push, stk_pop, stk_spill, stk_fill} = '0;
    {tr_decide, tr_restore, tr_restart} = '0;
    {cl_descend, cl_take, cl_climb, cl_resume} = '0;
    leaf_open = 1'b0;
    top_near  = 1'b0;
    ctr_d    = ctr_q;
    best_d   = best_q;
    tmax_s_d = tmax_s_q;
    wait_d   = WNone;
    go_d     = 1'b1;
    unique case (state_q)
      SIdle: begin
        wait_d   = WStart;
        status_d = rt_pkg::StatusOk;
        walk_d   = '0;
        ctr_d    = '0;
        state_d  = SInit;
      end
      SInit: begin
        wait_d  = WInit;
        state_d = SCheck;
      end
      SCheck: begin
        status_d = cfg_status_q;
        state_d  = (cfg_status_q != rt_pkg::StatusOk) ? SDrain : SNodeReq;
      end
      SNodeReq: begin
        if (trail_scheme && walk_q.level >= 7'(MaxDepth)) begin
          status_d = rt_pkg::StatusDepth;
          state_d  = SDrain;
        end else if (visits_q == '0) begin
          status_d = rt_pkg::StatusVisits;
          state_d  = SDrain;
        end else begin
          wait_d        = WGnt;
          visits_d = visits_q - 32'd1;
          state_d       = SNodeWait;
        end
      end
      SNodeWait: begin
        wait_d      = WRsp;
        ctr_d.nodes = ctr_q.nodes + 32'd1;
        state_d     = SBox;
      end
      SBox: begin
        wait_d          = WBox;
        ctr_d.box_tests = ctr_q.box_tests + 32'(cnt_q);
        state_d         = !parent ? SDecide : up ? SPbUpFind : SPbScan;
      end
      SDecide: begin
        if (!dec_found) begin
          walk_d.pop_level = 8'(walk_q.level) - 8'sd1;
          state_d          = SPop;
        end else begin
          walk_d.q      = dec_q;
          walk_d.lastp  = dec_lastp;
          walk_d.push_p = cnt_q - 3'd1;
          cref_d        = pos_ref[32*dec_q[1:0] +: 32];
          tr_decide     = trail_scheme;
          state_d       = pushes ? SPush : SChild;
        end
      end
      SPush: begin
        // children after the one taken, last first; the short stack loses
        // its oldest entry when all k are in use
        if (walk_q.push_p <= walk_q.q) begin
          state_d = SChild;
        end else if (!hp[walk_q.push_p[1:0]]) begin
          walk_d.push_p = walk_q.push_p - 3'd1;
        end else if (full && push_full) begin
          status_d = rt_pkg::StatusStack;
          state_d  = SDrain;
        end else if (full && push_spill) begin
          state_d = SSpillReq;
        end else begin
          ctr_d.push_bytes = ctr_q.push_bytes + (full ? FullEntryBytes : ShortEntryBytes);
          if ((full || 32'(used_q) < 32'(short_k_q)) && push_held > ctr_q.max_depth)
            ctr_d.max_depth = push_held;
          walk_d.push_p = walk_q.push_p - 3'd1;
          stk_push      = 1'b1;
        end
      end
      SSpillReq: begin
        wait_d  = WGnt;
        state_d = SSpillWait;
      end
      SSpillWait: begin
        wait_d            = WRsp;
        stk_spill         = 1'b1;
        ctr_d.spill_bytes = ctr_q.spill_bytes + FullEntryBytes;
        state_d           = SPush;
      end
      SChild: begin
        if (cref_q[31]) begin
          walk_d.pop_level = 8'(walk_q.level);
          state_d          = SLeaf;
        end else begin
          walk_d.idx   = {1'b0, cref_q[30:0]};
          walk_d.level = walk_q.level + 7'd1;
          state_d      = SNodeReq;
        end
      end
      SPop: begin
        top_near = f_le(stk_top.tnear, tmax_s_q);
        if (full) begin
          if (depth_q == '0) begin
            state_d = SDone;
          end else if (used_q == '0) begin
            state_d = SFillReq;
          end else begin
            ctr_d.pop_bytes = ctr_q.pop_bytes + FullEntryBytes;
            stk_pop         = 1'b1;
            if (top_near) begin
              cref_d = stk_top.cref;
              state_d     = SChild;
            end
          end
        end else if (used_q != '0) begin
          // enter the entry's child at its level + 1
          ctr_d.pop_bytes  = ctr_q.pop_bytes + ShortEntryBytes;
          walk_d.pop_level = 8'(stk_top.level);
          stk_pop          = 1'b1;
          tr_restore       = 1'b1;
          if (top_near) begin
            cref_d  = stk_top.cref;
            walk_d.level = 7'(stk_top.level);
            state_d      = SChild;
          end
        end else if (!tr_found) begin
          state_d = SDone;
        end else begin
          ctr_d.restarts = ctr_q.restarts + 32'd1;
          tr_restart     = 1'b1;
          walk_d.idx     = '0;
          walk_d.level   = '0;
          state_d        = SNodeReq;
        end
      end
      SFillReq: begin
        wait_d  = WGnt;
        state_d = SFillWait;
      end
      SFillWait: begin
        // the entry read back: entered, or (fill_far) popped past
        wait_d           = WRsp;
        stk_fill         = 1'b1;
        ctr_d.fill_bytes = ctr_q.fill_bytes + FullEntryBytes;
        ctr_d.pop_bytes  = ctr_q.pop_bytes + FullEntryBytes;
        state_d          = SChild;
      end
      SLeaf: begin
        if (visits_q == '0) begin
          status_d = rt_pkg::StatusVisits;
          state_d  = SDrain;
        end else begin
          visits_d = visits_q - 32'd1;
          ctr_d.leaves  = ctr_q.leaves + 32'd1;
          leaf_open     = 1'b1;
          state_d       = STriReq;
        end
      end
      STriReq: begin
        wait_d  = WGnt;
        state_d = STriWait;
      end
      STriWait: begin
        wait_d  = WRsp;
        state_d = STriIssue;
      end
      STriIssue: begin
        wait_d          = WTriGnt;
        ctr_d.tri_tests = ctr_q.tri_tests + 32'd1;
        state_d         = (lf_i_q + 5'd1 == lf_cnt_q) ? STriDrain : STriReq;
      end
      STriDrain: begin
        go_d    = lf_rcv_q == lf_cnt_q;
        state_d = SLeafEnd;
      end
      SLeafEnd: begin
        if (lf_found_q) begin
          best_d  = {1'b1, lf_prim_q, lf_t_q, lf_u_q, lf_v_q};
          state_d = STmax;
        end else begin
          state_d = parent ? SPbScan : SPop;
        end
      end
      STmax: begin
        go_d     = mul_valid;
        tmax_s_d = mul_res;
        state_d  = any_hit_q ? SDone : parent ? SPbScan : SPop;
      end
      SPbScan: begin
        // the next live child: a leaf, or a node one level down
        if (!scan_found) begin
          state_d = SPbUp;
        end else if (pos_ref[32*scan_p + 31]) begin
          cref_d  = pos_ref[32*scan_p +: 32];
          cl_take = 1'b1;
          state_d = SLeaf;
        end else if (walk_q.level + 7'd1 >= 7'(MaxDepth)) begin
          status_d = rt_pkg::StatusDepth;
          state_d  = SDrain;
        end else begin
          walk_d.idx   = {1'b0, pos_ref[32*scan_p +: 31]};
          walk_d.level = walk_q.level + 7'd1;
          cl_descend   = 1'b1;
          state_d      = SNodeReq;
        end
      end
      SPbUp: begin
        // climb to the parent; only the root has none
        if (node_parent_q == NoParent) begin
          status_d = (walk_q.level == '0 && walk_q.idx == '0) ? status_q : rt_pkg::StatusParent;
          state_d  = (walk_q.level == '0 && walk_q.idx == '0) ? SDone : SDrain;
        end else if (walk_q.level == '0) begin
          status_d = rt_pkg::StatusParent;
          state_d  = SDrain;
        end else if (!parent_ok_q) begin
          status_d = rt_pkg::StatusNodeIndex;
          state_d  = SDrain;
        end else begin
          walk_d.idx   = node_parent_q;
          walk_d.level = walk_q.level - 7'd1;
          cl_climb     = 1'b1;
          state_d      = SNodeReq;
        end
      end
      SPbUpFind: begin
        status_d  = from_found ? status_q : rt_pkg::StatusParent;
        cl_resume = from_found;
        state_d   = from_found ? SPbScan : SDrain;
      end
      SDrain: begin
        // the triangle results in flight come back; the ray has no hit
        go_d    = tri_inflight_q == '0;
        best_d  = {1'b0, 32'hffff_ffff, tmax0_q, 64'b0};
        state_d = SDone;
      end
      SDone: begin
        wait_d  = WAck;
        state_d = SIdle;
      end
      default: state_d = SIdle;
    endcase
  end
  /* verilator tracing_on */

  // ---- the stack, the restart trail, the climb ----
  rt_pkg::stack_entry_t stk_entry;   // SPush: the child at the push position
  assign stk_entry = {walk_q.push_p == walk_q.lastp, walk_q.push_p[1:0], walk_q.level[5:0],
                      tnear_q[ord[walk_q.push_p[1:0]]], pos_ref[32*walk_q.push_p[1:0] +: 32]};
`ifndef SYNTHESIS
  if ($bits(rt_pkg::stack_entry_t) != rt_pkg::StackEntryBits) begin : g_entry_bits
    $error("rt_pkg::StackEntryBits is not the width of rt_pkg::stack_entry_t");
  end
`endif
  rt_trav_stack #(.Depth (StackDepth), .EntryW (rt_pkg::StackEntryBits)) u_stack (
    .clk_i        (clk_i),
    .hold_i       (hold_i),
    .mem_rsp_i    (mem_rsp_i),
    .mem_err_i    (mem_err_i),
    .clear_i      (state_q == SInit),
    .push_i       (stk_push),
    .push_entry_i (stk_entry),
    .wrap_i       (!full),
    .wrap_k_i     (short_k_q),
    .pop_i        (stk_pop),
    .spill_i      (stk_spill),
    .fill_i       (stk_fill),
    .top_o        (stk_top),
    .bot_o        (stk_bot),
    .used_o       (used_q),
    .depth_o      (depth_q),
    .spilled_o    (sp_q)
  );

  // the trail's write: a decision's level, position and last flag, or a
  // popped short-stack entry's
  rt_trav_trail #(.MaxDepth (MaxDepth)) u_trail (
    .clk_i         (clk_i),
    .hold_i        (hold_i),
    .clear_i       (state_q == SInit),
    .decide_i      (tr_decide),
    .restore_i     (tr_restore),
    .restart_i     (tr_restart),
    .level_i       (tr_restore ? stk_top.level : walk_q.level[5:0]),
    .pos_i         (tr_restore ? stk_top.pos : dec_q[1:0]),
    .last_i        (tr_restore ? stk_top.last : dec_lastp == dec_q),
    .keep_i        (dec_q == dec_start),
    .rd_level_i    (walk_q.level[5:0]),
    .rd_pos_o      (tr_rd_pos),
    .search_i      (state_q == SPop),
    .pop_level_i   (walk_q.pop_level),
    .found_o       (tr_found)
  );

  rt_trav_climb u_climb (
    .clk_i        (clk_i),
    .hold_i       (hold_i),
    .clear_i      (state_q == SInit),
    .descend_i    (cl_descend),
    .take_i       (cl_take),
    .climb_i      (cl_climb),
    .from_i       (walk_q.idx),
    .resume_i     (cl_resume),
    .search_i     (state_q == SPbScan || state_q == SPbUpFind),
    .cnt_i        (cnt_q),
    .live_i       (hlive),
    .refs_i       (pos_ref),
    .up_o         (up),
    .scan_found_o (scan_found),
    .scan_pos_o   (scan_p),
    .from_found_o (from_found)
  );

  // ---- registers ----
  // Synchronous reset (the core clocks every slot while rst_ni is low). At
  // the edge, a state loads from its event's data where it has one: the ray
  // (SIdle), its first tmax product (SInit), the node (SNodeWait), the box
  // results (SBox), the triangle (STriWait), the filled entry (SFillWait).
  always_ff @(posedge clk_i) begin : p_seq
    if (!rst_ni) begin
      state_q  <= SIdle;
      prev_q   <= SIdle;
      status_q <= rt_pkg::StatusOk;
    end else if (!hold_i) begin
      prev_q <= state_q;
      if (fires(wait_d, go_d, {done_ack_i, tri_gnt_i, box_done_i, mem_rsp_i, mem_gnt_i, init_i, start_i})) begin
        // a response's outcome: a memory error or a bad node ends the ray,
        // a filled entry beyond the ray's tmax is popped past
        if (mem_rsp_i && mem_err_i) begin
          state_q  <= SDrain;
          status_q <= rt_pkg::StatusMem;
        end else if (state_q == SNodeWait && node_i.err != rt_pkg::StatusOk) begin
          state_q  <= SDrain;
          status_q <= node_i.err;
        end else if (state_q == SFillWait && !f_le(mem_data_i[63:32], tmax_s_q)) begin
          state_q  <= SPop;
        end else begin
          state_q  <= state_d;
          status_q <= status_d;
        end
        walk_q   <= walk_d;
        cref_q   <= (state_q == SFillWait) ? mem_data_i[31:0] : cref_d;
        visits_q <= (state_q == SIdle) ? cfg_max_visits_i : visits_d;
        best_q   <= (state_q == SIdle) ? {1'b0, 32'hffff_ffff, ray_tmax_i, 64'b0} : best_d;
        tmax_s_q <= (state_q == SInit) ? init_tmax_s_i : tmax_s_d;
        // a memory error counts nothing
        if (!(mem_rsp_i && mem_err_i)) ctr_q <= ctr_d;
      end
    end
  end

  always_ff @(posedge clk_i) begin : p_ray
    if (!hold_i && state_q == SIdle && start_i) begin
      id_q         <= ray_id_i;
      org_q        <= ray_org_i;
      inv_q        <= ray_inv_dir_i;
      tmin_q       <= ray_tmin_i;
      tmax0_q      <= ray_tmax_i;
      k_q          <= ray_k_i;
      shear_q      <= ray_shear_i;
      scheme_q     <= cfg_scheme_i;
      cfg_status_q <= cfg_status_i;
      onchip_q     <= cfg_stack_onchip_i;
      capacity_q   <= cfg_stack_capacity_i;
      short_k_q    <= cfg_short_k_i;
      any_hit_q    <= cfg_any_hit_i;
    end
  end

  always_ff @(posedge clk_i) begin : p_node
    if (!hold_i && state_q == SNodeWait && mem_rsp_i && !mem_err_i) begin
      for (int k = 0; k < 4; k++) node_ref_q[k] <= node_i.refs[32*k +: 32];
      node_parent_q <= node_i.parent;
      parent_ok_q   <= node_parent_ok_i;
      cnt_q         <= node_i.cnt;
      sord_q        <= node_i.sord;
    end
    if (!hold_i && state_q == SBox && box_done_i) begin
      hit_q <= box_hit_i;
      for (int k = 0; k < 4; k++) tnear_q[k] <= box_tnear_i[32*k +: 32];
    end
  end

  // the leaf: its triangles are fetched and issued one by one; each result
  // that beats the leaf's best so far replaces it (closer, or as close with
  // a lower primitive)
  always_ff @(posedge clk_i) begin : p_leaf
    if (!rst_ni) begin
      tri_inflight_q <= '0;
      lf_rcv_q       <= '0;
    end else begin
      tri_inflight_q <= tri_inflight_q + {4'b0, tri_req_o && tri_gnt_i} - {4'b0, tri_rsp_i};
      if (!hold_i && leaf_open) begin
        lf_first_q <= {5'b0, cref_q[30:4]};
        lf_cnt_q   <= {1'b0, cref_q[3:0]} + 5'd1;
        lf_i_q     <= '0;
        lf_rcv_q   <= '0;
        lf_found_q <= 1'b0;
        lf_prim_q  <= best_q.prim;
        lf_t_q     <= best_q.t;
        lf_u_q     <= best_q.u;
        lf_v_q     <= best_q.v;
      end else begin
        lf_rcv_q <= lf_rcv_q + {4'b0, tri_rsp_i};
        if (tri_rsp_i && tri_rsp_hit_i &&
            (rt_pkg::fp_lt(tri_rsp_t_i, lf_t_q) ||
             (rt_pkg::fp_eq(tri_rsp_t_i, lf_t_q) && tri_rsp_prim_i < lf_prim_q))) begin
          lf_found_q <= 1'b1;
          lf_prim_q  <= tri_rsp_prim_i;
          lf_t_q     <= tri_rsp_t_i;
          lf_u_q     <= tri_rsp_u_i;
          lf_v_q     <= tri_rsp_v_i;
        end
        if (!hold_i && state_q == STriIssue && tri_gnt_i) lf_i_q <= lf_i_q + 5'd1;
      end
      if (!hold_i && state_q == STriWait && mem_rsp_i) begin
        tri_vert_q <= mem_data_i[287:0];
        tri_prim_q <= mem_data_i[319:288];
      end
    end
  end

  // ---- requests: a state that waits for a grant raises its request ----
  always_comb begin
    mem_req_o   = wait_d == WGnt;
    mem_kind_o  = rt_pkg::MemNode;
    mem_index_o = walk_q.idx;
    mem_we_o    = 1'b0;
    mem_wdata_o = '0;
    unique case (state_q)
      STriReq: begin
        mem_kind_o  = rt_pkg::MemTri;
        mem_index_o = lf_first_q + {27'b0, lf_i_q};
      end
      SSpillReq: begin
        mem_kind_o  = rt_pkg::MemStack;
        mem_index_o = {16'b0, sp_q};
        mem_we_o    = 1'b1;
        mem_wdata_o = {stk_bot.tnear, stk_bot.cref};
      end
      SFillReq: begin
        mem_kind_o  = rt_pkg::MemStack;
        mem_index_o = {16'b0, sp_q - 16'd1};
      end
      default: ;
    endcase
  end

  // The slot stalls while it waits for an event, and while the triangle
  // results in flight come back (STriDrain, SDrain).
  assign stall_o = (wait_d != WNone) || (!go_d && state_q != STmax);

  // The stencil tag. A step starts in SCheck (set-up), SNodeReq (node
  // fetch), SLeaf (leaf) or SPop / SPbUp (pop, restart or climb); SPop
  // runs one pop per cycle, so each cycle in it starts a step.
  always_comb begin
    unique case (state_q)
      SCheck:   step_kind_o = rt_pkg::StepSetup;
      SNodeReq: step_kind_o = rt_pkg::StepNode;
      SLeaf:    step_kind_o = rt_pkg::StepLeaf;
      default:  step_kind_o = rt_pkg::StepPop;
    endcase
  end
  assign step_valid_o = !(state_q == SIdle || state_q == SInit || state_q == SDrain ||
                          state_q == SDone);
  assign step_fresh_o = (state_q == SCheck || state_q == SNodeReq || state_q == SLeaf ||
                         state_q == SPop || state_q == SPbUp) &&
                        (state_q != prev_q || state_q == SPop);

  always_comb begin
    unique case (state_q)
      SIdle:                                     activity_o = rt_pkg::SlotIdle;
      SNodeWait, STriWait, SSpillWait, SFillWait: activity_o = rt_pkg::SlotMem;
      SNodeReq, STriReq, SSpillReq, SFillReq:    activity_o = rt_pkg::SlotMemReq;
      STriIssue:                                 activity_o = rt_pkg::SlotTriReq;
      SBox, STriDrain, SDrain:                   activity_o = rt_pkg::SlotUnit;
      SDone:                                     activity_o = rt_pkg::SlotResult;
      default:                                   activity_o = rt_pkg::SlotBusy;
    endcase
  end

  assign box_req_o   = (state_q == SBox);
  assign box_cnt_o   = cnt_q;
  assign node_wait_o = (state_q == SNodeWait);
  assign tri_req_o   = (state_q == STriIssue);
  assign tri_vert_o  = tri_vert_q;
  assign tri_prim_o  = tri_prim_q;

  assign idle_o    = (state_q == SIdle);
  assign org_o     = org_q;
  assign inv_dir_o = inv_q;
  assign tmin_o    = tmin_q;
  assign tmax_o    = best_q.t;
  assign k_o       = k_q;
  assign shear_o   = shear_q;

  assign done_o       = (state_q == SDone);
  assign res_id_o     = id_q;
  assign res_status_o = status_q;
  assign res_hit_o    = best_q.hit;
  assign res_prim_o   = best_q.prim;
  assign res_t_o      = best_q.t;
  assign res_u_o      = best_q.u;
  assign res_v_o      = best_q.v;
  assign res_ctr_o    = ctr_q;

`ifdef RT_ASSERTIONS
  // ---- assertions (built with Verilator --assert) ----
  // A legal state; the on-chip stack within its entries and, under the full
  // stack, within the launch's on-chip share and capacity; under the short
  // stack within its k entries.
  assert property (@(posedge clk_i) disable iff (!rst_ni) state_q <= SDone)
    else $error("rt_trav_slot: illegal state %0d", state_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni) 32'(used_q) <= StackDepth)
    else $error("rt_trav_slot: %0d stack entries on chip, %0d built", used_q, StackDepth);
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   state_q != SIdle && state_q != SInit && full |->
                   32'(used_q) <= 32'(onchip_q) && 32'(depth_q) <= 32'(capacity_q) &&
                   32'(depth_q) == 32'(used_q) + 32'(sp_q))
    else $error("rt_trav_slot: full stack of %0d entries (%0d on chip), launch allows %0d (%0d)",
                depth_q, used_q, capacity_q, onchip_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   state_q != SIdle && state_q != SInit && scheme_q == rt_pkg::TravShortStack |->
                   32'(used_q) <= 32'(short_k_q))
    else $error("rt_trav_slot: short stack of %0d entries, k = %0d", used_q, short_k_q);
  // events arrive only in the state that waits for them
  assert property (@(posedge clk_i) disable iff (!rst_ni) box_done_i |-> state_q == SBox)
    else $error("rt_trav_slot: box results in state %0d", state_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni) mem_rsp_i |-> wait_d == WRsp)
    else $error("rt_trav_slot: a memory response in state %0d", state_q);
`endif
endmodule
