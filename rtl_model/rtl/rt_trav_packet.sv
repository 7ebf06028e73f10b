// rt_trav_packet: one packet slot of the packet engine (rt_packet_core). It
// holds up to MaxW rays that traverse the BVH as one (docs/execution-
// schemes.md, packet:W): one node fetch serves the packet, each child box is
// tested for every active ray, a child is entered with the mask of the rays
// that hit it, the stack holds (child, smallest entry distance, mask), and
// each ray keeps its own closest hit and tmax. The steps and counters are
// those of rt_traverse_packet() in rtl_model/cmodel/rt_exec.c.
//
// The unit issues go through the engine's arbiters, one lane group per
// issue: the rays gL .. gL + L - 1 of an aligned group of L (BoxLanes,
// TriLanes) that holds an active ray; a group with no active ray is not
// issued. Children are taken in the sign order of the packet's first ray
// (its leader), which does not change during the traversal.
//
// Schemes: full stack (entries spilled to device memory past
// cfg_stack_onchip_i, 16 bytes apart, 8 + W/8 bytes moved each), short
// stack (k entries with level, position and last bit) and restart trail.
// Parent backtrack is refused (status StatusNode on every ray).
//
// Structure: a sequencer. Its next state and status (state_d, status_d)
// are combinational from the slot's own registers, with the event the
// state waits for (wait_d; WNone: its go_d); the state's clocked block takes
// the edge when that event fires, and decides a response's outcome (a
// memory error, a bad node, a filled entry no ray needs) and the launch's
// refusal itself, so no combinational logic reads the engine's handshakes.
// The events of this cycle (ev_*, one per transition or branch of the
// state machine) enable the register groups, each a clocked block: the
// state and status; packet formation and the rays' set-up values; the
// traversal (masks, scheme, visit budget, node index and level, the child
// entered, the push positions); the held node and the box results; the
// leaf and the tmax products; each ray's closest hit and tmax, and its
// counters (each ray's part written at its event); the packet's counters;
// the result port. Data that comes with an event (a filled entry, a box or
// triangle result) is loaded by its clocked block. The stack
// (rt_trav_stack) and restart trail (rt_trav_trail) take one operation a
// cycle, chosen from the same events.
module rt_trav_packet #(
  parameter int unsigned MaxW       = 16,    // rays per packet, power of two
  parameter int unsigned BoxLanes   = 1,     // rays per box unit issue, divides MaxW
  parameter int unsigned TriLanes   = 1,
  parameter int unsigned StackDepth = 8,     // on-chip stack entries, power of two, >= 8
  localparam int unsigned LaneW = $clog2(MaxW),
  localparam int unsigned BGW   = (MaxW / BoxLanes > 1) ? $clog2(MaxW / BoxLanes) : 1,
  localparam int unsigned TGW   = (MaxW / TriLanes > 1) ? $clog2(MaxW / TriLanes) : 1
) (
  input  logic          clk_i,
  input  logic          rst_ni,

  // launch configuration, stable while the slot is busy
  input  logic [31:0]   cfg_node_count_i,
  input  logic [31:0]   cfg_tri_count_i,
  input  logic          cfg_arity4_i,
  input  rt_pkg::trav_scheme_e cfg_scheme_i,
  input  logic [3:0]    cfg_short_k_i,
  input  logic [7:0]    cfg_stack_onchip_i,
  input  logic [15:0]   cfg_stack_capacity_i,
  input  logic          cfg_any_hit_i,
  input  logic [31:0]   cfg_max_visits_i,
  input  logic [7:0]    cfg_entry_bytes_i,    // full-stack entry: 8 + W/8

  // forming the packet: open_i claims the idle slot; rays arrive after
  // set-up at lane ld_lane_i, their tmax * (1 + 2^-21) later at
  // init_lane_i; close_i (with or after open_i) gives the ray count
  output logic          idle_o,
  input  logic          open_i,
  input  logic          close_i,
  input  logic [LaneW:0] close_n_i,
  input  logic          ld_i,
  input  logic [LaneW-1:0] ld_lane_i,
  input  logic [31:0]   ld_id_i,
  input  logic [95:0]   ld_org_i,
  input  logic [95:0]   ld_inv_i,
  input  logic [31:0]   ld_tmin_i,
  input  logic [31:0]   ld_tmax_i,
  input  logic [5:0]    ld_k_i,
  input  logic [95:0]   ld_shear_i,
  input  logic          init_i,
  input  logic [LaneW-1:0] init_lane_i,
  input  logic [31:0]   init_tmax_s_i,

  // memory port (the engine forms the address from kind and index)
  output logic          mem_req_o,
  input  logic          mem_gnt_i,
  output rt_pkg::mem_kind_e mem_kind_o,
  output logic [31:0]   mem_index_o,
  output logic          mem_we_o,
  output logic [127:0]  mem_wdata_o,
  input  logic          mem_rsp_i,
  input  logic          mem_err_i,
  input  logic [1023:0] mem_data_i,

  // box unit issue: box k of the held node for lane group g
  output logic          box_req_o,
  input  logic          box_gnt_i,
  output logic [191:0]  box_pair_o,          // {hi, lo}
  output logic [1:0]    box_k_o,
  output logic [BGW-1:0] box_g_o,
  output logic [BoxLanes-1:0] box_lane_o,    // lanes carrying an active ray
  output logic [96*BoxLanes-1:0] box_org_o,
  output logic [96*BoxLanes-1:0] box_inv_o,
  output logic [32*BoxLanes-1:0] box_tmin_o,
  output logic [32*BoxLanes-1:0] box_tmax_o,
  input  logic          box_rsp_i,           // results of one of this slot's issues
  input  logic [1:0]    box_rsp_k_i,
  input  logic [BGW-1:0] box_rsp_g_i,
  input  logic [BoxLanes-1:0] box_rsp_lane_i,
  input  logic [BoxLanes-1:0] box_rsp_hit_i,
  input  logic [32*BoxLanes-1:0] box_rsp_tnear_i,

  // triangle unit issue: the held triangle for lane group g
  output logic          tri_req_o,
  input  logic          tri_gnt_i,
  output logic [287:0]  tri_vert_o,
  output logic [31:0]   tri_prim_o,
  output logic [TGW-1:0] tri_g_o,
  output logic [TriLanes-1:0] tri_lane_o,
  output logic [96*TriLanes-1:0] tri_org_o,
  output logic [6*TriLanes-1:0]  tri_k_o,
  output logic [96*TriLanes-1:0] tri_shear_o,
  output logic [32*TriLanes-1:0] tri_tmin_o,
  output logic [32*TriLanes-1:0] tri_tmax_o,
  input  logic          tri_rsp_i,
  input  logic [31:0]   tri_rsp_prim_i,
  input  logic [TGW-1:0] tri_rsp_g_i,
  input  logic [TriLanes-1:0] tri_rsp_lane_i,
  input  logic [TriLanes-1:0] tri_rsp_hit_i,
  input  logic [32*TriLanes-1:0] tri_rsp_t_i,
  input  logic [32*TriLanes-1:0] tri_rsp_u_i,
  input  logic [32*TriLanes-1:0] tri_rsp_v_i,

  // results, one ray at a time, each held until res_ack_i
  output logic          res_valid_o,
  input  logic          res_ack_i,
  output logic          res_last_o,          // the packet's last ray
  output logic [31:0]   res_id_o,
  output rt_pkg::trav_status_e res_status_o,
  output logic          res_hit_o,
  output logic [31:0]   res_prim_o,
  output logic [31:0]   res_t_o,
  output logic [31:0]   res_u_o,
  output logic [31:0]   res_v_o,
  output rt_pkg::trav_ctr_t res_ctr_o,   // the ray's share
  // the packet's own counters, valid with res_last_o: node fetches, leaf
  // visits, triangle fetches, box issues, box useful lane slots, triangle
  // issues, triangle useful, restarts, push, pop, spill, fill bytes, most
  // stack entries (32 bits each, in that order)
  output logic [415:0]  pkt_ctr_o
);
  localparam int unsigned W        = MaxW;
  localparam int unsigned MaxDepth = 64;     // RT_BVH_MAX_DEPTH
  localparam int unsigned MaxStack = 512;    // the C model's FULL_STACK bound
  localparam int unsigned SpW      = $clog2(StackDepth);
  localparam int unsigned BG       = MaxW / BoxLanes;   // lane groups
  localparam int unsigned TG       = MaxW / TriLanes;
  localparam logic [31:0] PosInf   = rt_pkg::F32PosInf;

  typedef enum logic [4:0] {
    PIdle, PLoad, PCheck, PNodeReq, PNodeWait, PBox, PBoxWait, PDecide, PPush,
    PSpillReq, PSpillWait, PChild, PPop, PFillReq, PFillWait, PLeaf, PTriReq,
    PTriWait, PTriIssue, PTriDrain, PLeafEnd, PTmax, PDrain, PDone
  } state_e;

  function automatic logic f_le(input logic [31:0] a, input logic [31:0] b);
    f_le = rt_pkg::fp_lt(a, b) || rt_pkg::fp_eq(a, b);
  endfunction
  function automatic logic [5:0] popc(input logic [W-1:0] x);
    popc = '0;
    for (int i = 0; i < W; i++) popc = popc + 6'(x[i]);
  endfunction

  // ---- registers (each written by one clocked block below from its _d) ----
  state_e       state_q, state_d;
  rt_pkg::trav_status_e status_q, status_d;
  logic         closed_q;
  logic [LaneW:0] n_q, inits_q;      // rays in the packet, tmax products received
  logic [W-1:0] all_q;               // the packet's rays
  logic [W-1:0] done_q;              // rays with their any hit
  logic [W-1:0] m_q;                 // active rays of the node being fetched
  logic [W-1:0] lm_q;                // active rays of the leaf
  // the launch's configuration as the packet's traversal started
  rt_pkg::trav_scheme_e scheme_q;
  logic         arity4_q, any_hit_q;
  logic [SpW:0] onchip_q;            // full stack: entries on chip
  logic [15:0]  capacity_q;          // full stack: entries in all
  logic [3:0]   short_k_q;           // short stack: entries kept
  logic [7:0]   entry_b_q;           // full-stack entry bytes
  logic [31:0]  visits_left_q;

  // the rays
  logic [31:0]  id_q     [W];
  logic [95:0]  org_q    [W];
  logic [95:0]  inv_q    [W];
  logic [5:0]   kk_q     [W];
  logic [95:0]  shear_q  [W];
  logic [31:0]  tmin_q   [W];
  logic [31:0]  tmax0_q  [W];
  logic [31:0]  tmax_s_q [W];        // tmax * (1 + 2^-21)
  // each ray's 32-bit registers side by side, ray r at 32 r: the tmax the
  // units use (the closest hit); the closest hit so far (also the leaf's
  // running best): distance, primitive, barycentrics
  logic [32*W-1:0] tmax_q, bt_q, bprim_q, bu_q, bv_q;
  logic [W-1:0] hit_q;
  logic [W-1:0] found_q;             // rays whose best moved in this leaf
  // per-ray counters: nodes, leaves, box tests, triangle tests, restarts
  logic [32*W-1:0] c_nodes_q, c_leaves_q, c_box_q, c_tri_q, c_rst_q;
  // the packet's counters
  logic [31:0]  p_nf_q, p_lv_q, p_tf_q, p_bi_q, p_bu_q, p_ti_q, p_tu_q, p_rst_q;
  logic [31:0]  p_push_q, p_pop_q, p_spill_q, p_fill_q, p_maxd_q;

  // the held node
  logic [767:0] node_box_q;
  logic [127:0] node_ref_q;          // child slot k's reference at 32 k
  logic [2:0]   cnt_q;
  logic [7:0]   ord_q;               // slot taken at position j at 2j
  logic [W-1:0] cm_q [4];            // rays that hit child slot k
  logic [31:0]  ct_q [4];            // their smallest entry distance
  logic [1:0]   bk_q;                // box issue: next child and group
  logic [BGW-1:0] bg_q;
  logic [7:0]   b_iss_q, b_rcv_q;

  logic [31:0]  idx_q;
  logic [6:0]   level_q;
  logic signed [7:0] pop_level_q;
  logic [2:0]   q_q, lastp_q, push_p_q;
  logic [31:0]  cref_q;
  logic [W-1:0] cmask_q;

  // stack: ref, entry distance, mask, level, position, last
  // (rt_trav_stack, below: its top and oldest on-chip entries, each the
  // rays' mask beside the ray slot's entry, and their counts)
  rt_pkg::stack_entry_t stk_top;
  logic [W-1:0] stk_top_mask, stk_bot_mask;
  /* verilator lint_off UNUSEDSIGNAL */
  rt_pkg::stack_entry_t stk_bot;   // a spill writes its child and distance
  /* verilator lint_on UNUSEDSIGNAL */
  logic [SpW:0] used_q;
  logic [15:0]  depth_q, sp_q;

  // leaf
  logic [31:0]  lf_first_q;
  logic [4:0]   lf_cnt_q, lf_i_q;
  logic [TGW-1:0] tg_q;
  logic [7:0]   t_iss_q, t_rcv_q;
  logic [287:0] tri_vert_q;
  logic [31:0]  tri_prim_q;

  // result port
  logic [LaneW:0] rr_q;
  // tmax products of a leaf's new hits
  logic [W-1:0] mul_pend_q;
  logic [LaneW:0] mul_out_q;

  // ---- lane groups ----
  function automatic logic [BoxLanes-1:0] bgroup(input logic [W-1:0] m, input logic [BGW-1:0] g);
    bgroup = m[32'(g) * BoxLanes +: BoxLanes];
  endfunction
  function automatic logic [TriLanes-1:0] tgroup(input logic [W-1:0] m, input logic [TGW-1:0] g);
    tgroup = m[32'(g) * TriLanes +: TriLanes];
  endfunction
  // {found, g}: the first group at or after g0 holding an active ray of m
  function automatic logic [BGW:0] bnext(input logic [W-1:0] m, input logic [BGW:0] g0);
    bnext = '0;
    for (int g = BG - 1; g >= 0; g--) begin
      if ((BGW+1)'(g) >= g0 && m[g * BoxLanes +: BoxLanes] != '0) bnext = {1'b1, BGW'(g)};
    end
  endfunction
  function automatic logic [TGW:0] tnext(input logic [W-1:0] m, input logic [TGW:0] g0);
    tnext = '0;
    for (int g = TG - 1; g >= 0; g--) begin
      if ((TGW+1)'(g) >= g0 && m[g * TriLanes +: TriLanes] != '0) tnext = {1'b1, TGW'(g)};
    end
  endfunction

  // the box issue's next group of the node's rays (b_next) and its first
  // (b_first); the triangle issue's, of the leaf's rays (t_next, t_first);
  // zero outside the states that take them
  logic [BGW:0] b_next;
  logic [TGW:0] t_next;
  /* verilator lint_off UNUSEDSIGNAL */
  logic [BGW:0] b_first;   // its found bit is known: the node and the leaf hold an active ray
  logic [TGW:0] t_first;
  /* verilator lint_on UNUSEDSIGNAL */
  always_comb begin
    b_next  = '0;
    b_first = '0;
    t_next  = '0;
    t_first = '0;
    if (state_q == PNodeWait || state_q == PBox) begin
      b_next  = bnext(m_q, (BGW+1)'(bg_q) + 1'b1);
      b_first = bnext(m_q, '0);
    end
    if (state_q == PLeaf || state_q == PTriIssue) begin
      t_next  = tnext(lm_q, (TGW+1)'(tg_q) + 1'b1);
      t_first = tnext(lm_q, '0);
    end
  end

  // The rays of a deferred entry that still need it (rt_exec.c live_mask):
  // not done, and the entry distance tn within the ray's widened tmax; for
  // the on-chip top entry (pop_em, PPop) and, at the edge, for an entry
  // filled from memory (its response's distance and mask).
  function automatic logic [W-1:0] live(input logic [31:0] tn, input logic [W-1:0] m);
    live = m & ~done_q;
    for (int r = 0; r < W; r++) begin
      if (live[r] && !f_le(tn, tmax_s_q[r])) live[r] = 1'b0;
    end
  endfunction
  logic [W-1:0] pop_em;
  always_comb begin
    pop_em = '0;
    if (state_q == PPop) pop_em = live(stk_top.tnear, stk_top_mask);
  end

  // the restart trail's read ports (rt_trav_trail, below)
  logic       tr_found;
  logic [1:0] tr_rd_pos;

  // ---- decisions on the held node: the first child at or after the
  // start position that an active ray hit, and the last one ----
  logic [2:0] dec_start, dec_q, dec_lastp;
  logic       dec_found;
  logic [3:0] hp;
  logic [1:0] dec_s;             // the child slot at the decision's position
  /* verilator tracing_off */
  always_comb begin
    dec_start = (scheme_q == rt_pkg::TravFullStack) ? 3'd0 : {1'b0, tr_rd_pos};
    hp = '0;
    if (state_q == PDecide || state_q == PPush) begin
      for (int p = 0; p < 4; p++) hp[p] = (3'(p) < cnt_q) && (cm_q[ord_q[2*p +: 2]] != '0);
    end
    dec_found = 1'b0;
    dec_q     = '0;
    dec_lastp = '0;
    for (int p = 3; p >= 0; p--) begin
      if (hp[p] && 3'(p) >= dec_start) begin
        dec_found = 1'b1;
        dec_q     = 3'(p);
      end
    end
    for (int p = 0; p < 4; p++) begin
      if (hp[p] && 3'(p) >= dec_q) dec_lastp = 3'(p);
    end
  end
  /* verilator tracing_on */
  assign dec_s = ord_q[2*dec_q[1:0] +: 2];

  logic full, trail_scheme, pushes;
  assign full         = scheme_q == rt_pkg::TravFullStack;
  assign trail_scheme = (scheme_q == rt_pkg::TravShortStack) || (scheme_q == rt_pkg::TravRestartTrail);
  assign pushes       = (scheme_q == rt_pkg::TravFullStack) || (scheme_q == rt_pkg::TravShortStack);

  logic [31:0] short_k, eb, seb;
  assign short_k = {28'b0, short_k_q};
  assign eb      = {24'b0, entry_b_q};
  assign seb     = eb + 32'd1;             // short-stack entry: level, position, last

  // ---- the node decoder: the fetched node (rt_pkg::node_decode) in the
  // sign order of the leader, ray 0, which must name each child once; its
  // output is zero but for a response in PNodeWait ----
  /* verilator lint_off UNUSEDSIGNAL */
  rt_pkg::node_dec_t nd;   // at module level: yosys 0.23 reads no members of a block's variable
  /* verilator lint_on UNUSEDSIGNAL */
  rt_pkg::trav_status_e nd_err;
  always_comb begin
    nd = '0;
    if (state_q == PNodeWait && mem_rsp_i) begin
      nd = rt_pkg::node_decode(mem_data_i, arity4_q, {inv_q[0][95], inv_q[0][63], inv_q[0][31]},
                               cfg_node_count_i, cfg_tri_count_i);
    end
  end
  assign nd_err = (nd.err == rt_pkg::StatusOk && !nd.order_ok) ? rt_pkg::StatusNode : nd.err;

  // ---- the sequencer's events: the steps taken at this edge, one per
  // transition or branch of the state machine, from which the register
  // groups, the stack and the trail take their next values ----
  logic cfg_bad_stack;           // PCheck: the launch's stack configuration is refused
  logic nreq_ok;                 // PNodeReq: within the depth and the visit budget
  logic push_at;                 // PPush: a position left below the child taken
  logic push_full, push_spill;   // PPush: the full stack is at its capacity, its on-chip share
  logic [1:0] push_s;            // PPush: the child slot at the position pushed
  logic ev_open, ev_check, ev_visit, ev_nfetch, ev_node, ev_box_iss;
  logic ev_nochild, ev_take, ev_push_skip, ev_push, ev_spill, ev_leaf_child, ev_inner_child;
  logic ev_pop, ev_pop_take, ev_restart, ev_fill;
  logic ev_leaf, ev_tfetch, ev_tri_iss, ev_leaf_end, ev_ack;
  assign cfg_bad_stack = (cfg_scheme_i == rt_pkg::TravFullStack &&
                          (cfg_stack_onchip_i == '0 || 32'(cfg_stack_onchip_i) > StackDepth)) ||
                         (cfg_scheme_i == rt_pkg::TravShortStack &&
                          (cfg_short_k_i == '0 || cfg_short_k_i > 4'd8));
  assign nreq_ok    = !(trail_scheme && level_q >= 7'(MaxDepth)) && (visits_left_q != '0);
  assign push_full  = 32'(depth_q) >= 32'(capacity_q) || 32'(depth_q) >= MaxStack;
  assign push_spill = used_q == onchip_q;
  assign push_s     = ord_q[2*push_p_q[1:0] +: 2];
  assign push_at    = state_q == PPush && !(push_p_q <= q_q);

  // the steps the registers decide
  assign ev_check       = state_q == PCheck;                               // the traversal starts
  assign ev_box_iss     = state_q == PBox && box_gnt_i;                    // a box issue
  assign ev_nochild     = state_q == PDecide && !dec_found;                // no child to enter
  assign ev_take        = state_q == PDecide && dec_found;                 // a child taken
  assign ev_push_skip   = push_at && !hp[push_p_q[1:0]];                   // a position no ray hit
  assign ev_push        = push_at && hp[push_p_q[1:0]] && (!full || (!push_full && !push_spill));
  assign ev_leaf_child  = state_q == PChild && cref_q[31];                 // a leaf entered
  assign ev_inner_child = state_q == PChild && !cref_q[31];                // an interior node entered
  assign ev_pop         = state_q == PPop && used_q != '0 && (!full || depth_q != '0); // an on-chip entry popped
  assign ev_pop_take    = ev_pop && pop_em != '0;                          // ... that a ray still needs
  assign ev_restart     = state_q == PPop && !full && used_q == '0 && tr_found; // no entry left: a restart
  assign ev_leaf        = state_q == PLeaf && visits_left_q != '0;         // a leaf visited
  assign ev_tri_iss     = state_q == PTriIssue && tri_gnt_i;               // a triangle issue
  assign ev_leaf_end    = state_q == PLeafEnd;                             // the leaf's hits taken
  // the handshakes: the engine's claim, the memory port, the result port
  assign ev_open        = state_q == PIdle && open_i;                      // a packet claims the slot
  assign ev_visit       = state_q == PNodeReq && nreq_ok && mem_gnt_i;     // a node fetch issued
  assign ev_nfetch      = state_q == PNodeWait && mem_rsp_i && !mem_err_i; // a node arrived
  assign ev_node        = ev_nfetch && nd_err == rt_pkg::StatusOk;         // ... and is held
  assign ev_spill       = state_q == PSpillWait && mem_rsp_i && !mem_err_i; // an entry spilled
  assign ev_fill        = state_q == PFillWait && mem_rsp_i && !mem_err_i; // a spilled entry filled
  assign ev_tfetch      = state_q == PTriWait && mem_rsp_i && !mem_err_i;  // a triangle arrived
  assign ev_ack         = state_q == PDone && res_ack_i;                   // a ray's result taken

  // the tmax multiplier (below): a product of a leaf's new hit and its lane
  logic             mul_start, mul_valid;
  logic [LaneW-1:0] mul_lane, mul_lane_d;
  logic [31:0]      mul_res;

  // ---- next state and status ----
  // From the slot's own registers only: the event the state waits for
  // (wait_d; WNone: the state's go_d) and the next state and status as the
  // event arrives. The clocked block takes the edge when it fires; a
  // response's outcome (a memory error, a bad node, a filled entry no ray
  // needs) and the launch's refusal (PCheck) it decides itself.
  typedef enum logic [3:0] {
    WNone, WOpen, WGnt, WRsp, WBoxGnt, WTriGnt, WNoBox, WNoTri, WAck
  } wait_e;
  wait_e wait_d;
  logic  go_d;
  function automatic logic fires(input wait_e w, input logic go, input logic [8:1] events);
    fires = go && (w == WNone || events[w]);
  endfunction
  always_comb begin
    state_d  = state_q;
    status_d = status_q;
    wait_d   = WNone;
    go_d     = 1'b1;
    unique case (state_q)
      // a packet claims the slot; its rays and their tmax products arrive
      PIdle: begin
        wait_d  = WOpen;
        state_d = PLoad;
      end
      PLoad: begin
        go_d    = closed_q && inits_q == n_q;
        state_d = (n_q == '0) ? PIdle : PCheck;
      end
      // the traversal starts (the launch's refusal: at the edge)
      PCheck: begin
        status_d = rt_pkg::StatusOk;
        state_d  = PNodeReq;
      end
      // a node fetched and held, its boxes issued group by group
      PNodeReq: begin
        if (trail_scheme && level_q >= 7'(MaxDepth)) begin
          status_d = rt_pkg::StatusDepth;
          state_d  = PDone;
        end else if (visits_left_q == '0) begin
          status_d = rt_pkg::StatusVisits;
          state_d  = PDone;
        end else begin
          wait_d   = WGnt;
          state_d  = PNodeWait;
        end
      end
      PNodeWait: begin
        wait_d  = WRsp;
        state_d = PBox;
      end
      PBox: begin
        wait_d = WBoxGnt;
        if (!b_next[BGW] && 3'(bk_q) + 3'd1 == cnt_q) state_d = PBoxWait;
      end
      PBoxWait: begin
        wait_d  = WNoBox;
        go_d    = b_rcv_q == b_iss_q;
        state_d = PDecide;
      end
      // the child to enter; the others that a ray hit pushed, last first
      PDecide: state_d = !dec_found ? PPop : pushes ? PPush : PChild;
      PPush: begin
        if (push_p_q <= q_q) begin
          state_d = PChild;
        end else if (!hp[push_p_q[1:0]]) begin
        end else if (full && push_full) begin
          status_d = rt_pkg::StatusStack;
          state_d  = PDone;
        end else if (full && push_spill) begin
          state_d = PSpillReq;
        end
      end
      PSpillReq: begin
        wait_d  = WGnt;
        state_d = PSpillWait;
      end
      PSpillWait: begin
        wait_d  = WRsp;
        state_d = PPush;
      end
      PChild: state_d = cref_q[31] ? PLeaf : PNodeReq;
      // a deferred entry popped (entered if a ray still needs it), filled
      // from memory, or a restart from the root
      PPop: begin
        if (full && depth_q == '0) begin
          state_d = PDone;
        end else if (full && used_q == '0) begin
          state_d = PFillReq;
        end else if (used_q != '0) begin
          if (pop_em != '0) state_d = PChild;
        end else if (!tr_found) begin
          state_d = PDone;
        end else begin
          state_d = PNodeReq;
        end
      end
      PFillReq: begin
        wait_d  = WGnt;
        state_d = PFillWait;
      end
      PFillWait: begin
        wait_d  = WRsp;
        state_d = PChild;
      end
      // a leaf: each triangle fetched and issued group by group; then its
      // hits taken and their tmax products formed
      PLeaf: begin
        if (visits_left_q == '0) begin
          status_d = rt_pkg::StatusVisits;
          state_d  = PDone;
        end else begin
          state_d = PTriReq;
        end
      end
      PTriReq: begin
        wait_d  = WGnt;
        state_d = PTriWait;
      end
      PTriWait: begin
        wait_d  = WRsp;
        state_d = PTriIssue;
      end
      PTriIssue: begin
        wait_d = WTriGnt;
        if (!t_next[TGW]) state_d = (lf_i_q + 5'd1 == lf_cnt_q) ? PTriDrain : PTriReq;
      end
      PTriDrain: begin
        wait_d  = WNoTri;
        go_d    = t_rcv_q == t_iss_q;
        state_d = PLeafEnd;
      end
      PLeafEnd: state_d = PTmax;
      PTmax: begin
        go_d    = mul_pend_q == '0 && mul_out_q == '0 && !mul_valid;
        state_d = ((done_q & all_q) == all_q) ? PDone : PPop;
      end
      PDrain: begin
        wait_d  = WNoTri;
        go_d    = t_rcv_q == t_iss_q;
        state_d = PDone;
      end
      // the results, one ray per ack
      PDone: begin
        wait_d = WAck;
        if (rr_q + 1'b1 == n_q) state_d = PIdle;
      end
      default: state_d = PIdle;
    endcase
  end

  always_ff @(posedge clk_i) begin
    if (!rst_ni) begin
      state_q  <= PIdle;
      status_q <= rt_pkg::StatusOk;
    end else if (fires(wait_d, go_d, {res_ack_i, !tri_rsp_i, !box_rsp_i, tri_gnt_i, box_gnt_i,
                                      mem_rsp_i, mem_gnt_i, open_i})) begin
      if (wait_d == WRsp && mem_err_i) begin
        state_q  <= (state_q == PTriWait) ? PDrain : PDone;
        status_q <= rt_pkg::StatusMem;
      end else if (state_q == PNodeWait && nd_err != rt_pkg::StatusOk) begin
        state_q  <= PDone;
        status_q <= nd_err;
      end else if (state_q == PFillWait) begin
        state_q  <= (live(mem_data_i[63:32], mem_data_i[64 +: W]) == '0) ? PPop : state_d;
      end else if (state_q == PCheck && cfg_node_count_i == '0) begin
        state_q  <= PDone;
        status_q <= rt_pkg::StatusNodeIndex;
      end else if (state_q == PCheck && cfg_bad_stack) begin
        state_q  <= PDone;
        status_q <= rt_pkg::StatusStack;
      end else if (state_q == PCheck && cfg_scheme_i == rt_pkg::TravParentBacktrack) begin
        state_q  <= PDone;
        status_q <= rt_pkg::StatusNode;
      end else begin
        state_q  <= state_d;
        status_q <= status_d;
      end
    end
  end

  // ---- the restart trail (short stack, restart trail) and the stack (full
  // stack, short stack): their operations of this cycle, from the events ----
  logic tr_decide, tr_restore, tr_restart;
  logic [5:0] tr_level_in;
  logic [1:0] tr_pos_in;
  logic       tr_last_in;
  // a node's child taken; in a pop without the full stack, an entry's level
  // put back, or with no entry left a restart
  assign tr_decide  = ev_take && trail_scheme;
  assign tr_restore = ev_pop && !full;
  assign tr_restart = ev_restart;
  assign {tr_level_in, tr_pos_in, tr_last_in} = tr_restore ? {stk_top.level, stk_top.pos, stk_top.last}
                                                           : {level_q[5:0], dec_q[1:0], dec_lastp == dec_q};

  rt_pkg::stack_entry_t stk_entry;
  always_comb begin
    stk_entry.last  = push_p_q == lastp_q;
    stk_entry.pos   = push_p_q[1:0];
    stk_entry.level = level_q[5:0];
    stk_entry.tnear = ct_q[push_s];
    stk_entry.cref  = node_ref_q[32*push_s +: 32];
  end
  rt_trav_stack #(.Depth (StackDepth), .EntryW (W + rt_pkg::StackEntryBits)) u_stack (
    .clk_i        (clk_i),
    .hold_i       (1'b0),
    .mem_rsp_i    (mem_rsp_i),
    .mem_err_i    (mem_err_i),
    .clear_i      (ev_check),
    .push_i       (ev_push),
    .push_entry_i ({cm_q[push_s], stk_entry}),
    .wrap_i       (!full),
    .wrap_k_i     (cfg_short_k_i),
    .pop_i        (ev_pop),
    .spill_i      (state_q == PSpillWait),
    .fill_i       (state_q == PFillWait),
    .top_o        ({stk_top_mask, stk_top}),
    .bot_o        ({stk_bot_mask, stk_bot}),
    .used_o       (used_q),
    .depth_o      (depth_q),
    .spilled_o    (sp_q)
  );

  rt_trav_trail #(.MaxDepth (MaxDepth)) u_trail (
    .clk_i         (clk_i),
    .hold_i        (1'b0),
    .clear_i       (ev_check),
    .decide_i      (tr_decide),
    .restore_i     (tr_restore),
    .restart_i     (tr_restart),
    .level_i       (tr_level_in),
    .pos_i         (tr_pos_in),
    .last_i        (tr_last_in),
    .keep_i        (dec_q == dec_start),
    .rd_level_i    (level_q[5:0]),
    .rd_pos_o      (tr_rd_pos),
    .search_i      (state_q == PPop),
    .pop_level_i   (pop_level_q),
    .found_o       (tr_found)
  );

  // ---- forming the packet: the slot's claim, the ray count and the tmax
  // products received; the rays' registers take the set-up unit's ray at
  // ld_lane_i ----
  always_ff @(posedge clk_i) begin
    if (ev_open)      closed_q <= close_i;
    else if (close_i) closed_q <= 1'b1;
    if (ev_open || close_i) n_q <= close_n_i;
    if (ev_open)     inits_q <= '0;
    else if (init_i) inits_q <= inits_q + 1'b1;
    // tmax * (1 + 2^-21): the set-up unit's, then the products of new hits
    if (init_i)    tmax_s_q[init_lane_i] <= init_tmax_s_i;
    if (mul_valid) tmax_s_q[mul_lane_d]  <= mul_res;
    if (ld_i) begin
      id_q[ld_lane_i]    <= ld_id_i;
      org_q[ld_lane_i]   <= ld_org_i;
      inv_q[ld_lane_i]   <= ld_inv_i;
      tmin_q[ld_lane_i]  <= ld_tmin_i;
      tmax0_q[ld_lane_i] <= ld_tmax_i;
      kk_q[ld_lane_i]    <= ld_k_i;
      shear_q[ld_lane_i] <= ld_shear_i;
    end
  end

  // ---- the packet's traversal: its rays and scheme, the visit budget, the
  // node being fetched (index, level, active rays), the leaf's rays, the
  // child being entered, the push positions and the any-hit and closest-hit
  // masks ----
  logic [W-1:0]  all_d, m_d, cmask_d, done_d, hit_d, found_d;
  logic [31:0]   visits_left_d, idx_d, cref_d;
  logic [6:0]    level_d;
  logic signed [7:0] pop_level_d;
  logic [2:0]    push_p_d;
  logic          m_en, visits_en, idx_en, level_en, pop_level_en, push_p_en, cref_en, done_en, hit_en;
  logic [W-1:0]  tri_win;        // rays whose best so far a triangle result beats
  // the next values by state (PCheck: the packet's start), the enables by
  // the events
  always_comb begin
    all_d = W'((33'd1 << n_q) - 33'd1);
    unique case (state_q)
      PCheck:  m_d = all_d;
      PChild:  m_d = cmask_q;                // the node entered
      default: m_d = all_q & ~done_q;        // a restart
    endcase
    idx_d   = (state_q == PChild) ? {1'b0, cref_q[30:0]} : '0;
    unique case (state_q)
      PChild:  level_d = level_q + 7'd1;
      PPop:    level_d = (used_q != '0) ? 7'(stk_top.level) : '0;   // an entry's level, or a restart
      default: level_d = '0;
    endcase
    unique case (state_q)
      PDecide: pop_level_d = 8'(level_q) - 8'sd1;  // no child: the pops start above
      PChild:  pop_level_d = 8'(level_q);
      default: pop_level_d = 8'(stk_top.level);
    endcase
    push_p_d = ev_take ? cnt_q - 3'd1 : push_p_q - 3'd1;
    done_d   = ev_check ? '0 : done_q | found_q;
    hit_d    = ev_check ? '0 : hit_q | found_q;
    found_d  = ev_leaf ? '0 : found_q | tri_win;
  end
  // the child entered: the decision's, a popped entry's or (at the edge) a
  // filled one's; a filled entry no ray needs is loaded too, never entered
  assign cref_d  = ev_take ? node_ref_q[32*dec_s +: 32] : stk_top.cref;
  assign cmask_d = ev_take ? cm_q[dec_s] : pop_em;
  assign visits_left_d = ev_check ? cfg_max_visits_i : visits_left_q - 32'd1;
  assign m_en         = ev_check || ev_inner_child || ev_restart;
  assign visits_en    = ev_check || ev_visit || ev_leaf;
  assign idx_en       = ev_check || ev_inner_child || ev_restart;
  assign level_en     = ev_check || ev_inner_child || (ev_pop_take && !full) || ev_restart;
  assign pop_level_en = ev_nochild || ev_leaf_child || (ev_pop && !full);
  assign push_p_en    = ev_take || ev_push_skip || ev_push;
  assign cref_en      = ev_take || ev_pop_take || ev_fill;
  assign done_en      = ev_check || (ev_leaf_end && any_hit_q);
  assign hit_en       = ev_check || ev_leaf_end;
  always_ff @(posedge clk_i) begin
    if (ev_check) begin
      all_q    <= all_d;
      scheme_q   <= cfg_scheme_i;
      arity4_q   <= cfg_arity4_i;
      any_hit_q  <= cfg_any_hit_i;
      onchip_q   <= (SpW+1)'(cfg_stack_onchip_i);
      capacity_q <= cfg_stack_capacity_i;
      short_k_q  <= cfg_short_k_i;
      entry_b_q  <= cfg_entry_bytes_i;
    end
    if (m_en)         m_q           <= m_d;
    if (ev_leaf_child) lm_q         <= cmask_q;
    if (visits_en)    visits_left_q <= visits_left_d;
    if (idx_en)       idx_q         <= idx_d;
    if (level_en)     level_q       <= level_d;
    if (pop_level_en) pop_level_q   <= pop_level_d;
    if (ev_take) begin
      q_q     <= dec_q;
      lastp_q <= dec_lastp;
    end
    if (push_p_en)    push_p_q      <= push_p_d;
    if (cref_en && state_q == PFillWait) begin
      cref_q  <= mem_data_i[31:0];
      cmask_q <= live(mem_data_i[63:32], mem_data_i[64 +: W]);
    end else if (cref_en) begin
      cref_q  <= cref_d;
      cmask_q <= cmask_d;
    end
    if (done_en)      done_q        <= done_d;
    if (hit_en)       hit_q         <= hit_d;
    found_q <= found_d;
  end

  // ---- the held node and the box results: each lane's hit joins its
  // child's mask (in ray order), its entry distance the child's smallest ----
  logic [1:0]   bk_d;
  logic [BGW-1:0] bg_d;
  logic [7:0]   b_iss_d;
  logic         bk_en, b_iss_en;
  logic [BoxLanes-1:0] box_hits;   // the response's lanes that hit
  assign box_hits = box_rsp_lane_i & box_rsp_hit_i;
  // the smallest of t and the distances of the lanes that hit
  function automatic logic [31:0] tmin_hit(input logic [31:0] t, input logic [BoxLanes-1:0] hits,
                                           input logic [32*BoxLanes-1:0] tn);
    tmin_hit = t;
    for (int l = 0; l < BoxLanes; l++) begin
      if (hits[l] && rt_pkg::fp_lt(tn[32*l +: 32], tmin_hit)) tmin_hit = tn[32*l +: 32];
    end
  endfunction
  assign bk_en    = ev_node || (ev_box_iss && !b_next[BGW]);
  assign bk_d     = (state_q == PNodeWait) ? 2'd0 : bk_q + 2'd1;
  assign bg_d     = (state_q != PNodeWait && b_next[BGW]) ? b_next[BGW-1:0] : b_first[BGW-1:0];
  assign b_iss_en = ev_node || ev_box_iss;
  assign b_iss_d  = (state_q == PNodeWait) ? 8'd0 : b_iss_q + 8'd1;
  always_ff @(posedge clk_i) begin
    if (!rst_ni) begin
      b_rcv_q <= '0;
    end else begin
      if (ev_node) begin
        node_box_q <= mem_data_i[767:0];
        node_ref_q <= nd.refs;
        cnt_q      <= nd.cnt;
        ord_q      <= nd.sord;
      end
      if (bk_en)    bk_q    <= bk_d;
      if (b_iss_en) bg_q    <= bg_d;
      if (b_iss_en) b_iss_q <= b_iss_d;
      if (ev_node)        b_rcv_q <= '0;
      else if (box_rsp_i) b_rcv_q <= b_rcv_q + 8'd1;
    end
  end
  // a node held clears every child; a response merges into its child: each
  // lane's hit joins the child's mask, its distance the child's smallest
  for (genvar k = 0; k < 4; k++) begin : g_child
    always_ff @(posedge clk_i) begin
      if (ev_node) begin
        cm_q[k] <= '0;
        ct_q[k] <= PosInf;
      end else if (box_rsp_i && box_rsp_k_i == 2'(k)) begin
        cm_q[k] <= cm_q[k] | (W'(box_hits) << (32'(box_rsp_g_i) * BoxLanes));
        ct_q[k] <= tmin_hit(ct_q[k], box_hits, box_rsp_tnear_i);
      end
    end
  end

  // ---- the leaf: its triangles, the triangle held, the issues and the
  // results; then the tmax products of its new hits ----
  logic [4:0]     lf_i_d;
  logic [TGW-1:0] tg_d;
  logic [7:0]     t_iss_d;
  logic [W-1:0]   mul_pend_d;
  logic [LaneW:0] mul_out_d;
  logic           lf_i_en, t_iss_en, mul_out_en;
  assign lf_i_en    = ev_leaf || (ev_tri_iss && !t_next[TGW]);
  assign lf_i_d     = ev_leaf ? 5'd0 : lf_i_q + 5'd1;
  assign tg_d       = (!ev_leaf && t_next[TGW]) ? t_next[TGW-1:0] : t_first[TGW-1:0];
  assign t_iss_en   = ev_leaf || ev_tri_iss;
  assign t_iss_d    = ev_leaf ? 8'd0 : t_iss_q + 8'd1;
  assign mul_pend_d = ev_leaf_end ? found_q : mul_pend_q & ~(W'(mul_start) << mul_lane);
  assign mul_out_en = ev_leaf_end || mul_valid;
  always_comb begin
    mul_out_d = mul_out_q - 1'b1;
    if (ev_leaf_end) mul_out_d = (LaneW+1)'(popc(found_q));
  end
  always_ff @(posedge clk_i) begin
    if (!rst_ni) begin
      t_rcv_q    <= '0;
      mul_pend_q <= '0;
    end else begin
      if (ev_leaf) begin
        lf_first_q <= {5'b0, cref_q[30:4]};
        lf_cnt_q   <= {1'b0, cref_q[3:0]} + 5'd1;
      end
      if (lf_i_en)  lf_i_q  <= lf_i_d;
      if (t_iss_en) tg_q    <= tg_d;
      if (t_iss_en) t_iss_q <= t_iss_d;
      if (ev_leaf)        t_rcv_q <= '0;
      else if (tri_rsp_i) t_rcv_q <= t_rcv_q + 8'd1;
      if (ev_tfetch) begin
        tri_vert_q <= mem_data_i[287:0];
        tri_prim_q <= mem_data_i[319:288];
      end
      mul_pend_q <= mul_pend_d;
      if (mul_out_en) mul_out_q <= mul_out_d;
    end
  end

  // a triangle result beats a ray's best so far: a closer hit, or as close
  // with a lower primitive
  /* verilator tracing_off */
  always_comb begin
    logic [LaneW-1:0] r;
    logic [31:0] tt;
    tri_win = '0;
    r  = '0;
    tt = '0;
    if (tri_rsp_i) begin
      for (int l = 0; l < TriLanes; l++) begin
        r  = LaneW'(32'(tri_rsp_g_i) * TriLanes + l);
        tt = tri_rsp_t_i[32*l +: 32];
        if (tri_rsp_lane_i[l] && tri_rsp_hit_i[l] &&
            (rt_pkg::fp_lt(tt, bt_q[32*r +: 32]) ||
             (rt_pkg::fp_eq(tt, bt_q[32*r +: 32]) && tri_rsp_prim_i < bprim_q[32*r +: 32]))) begin
          tri_win[r] = 1'b1;
        end
      end
    end
  end
  /* verilator tracing_on */

  // ---- each ray's registers: the tmax the units use, the closest hit so
  // far and the ray's counters, each ray's part written at its event ----
  always_ff @(posedge clk_i) begin
    // a ray loaded (its tmax the distance to beat); the leaf's closest hits
    // become their rays' tmax
    if (ld_i) tmax_q[32*ld_lane_i +: 32] <= ld_tmax_i;
    if (ev_leaf_end) begin
      for (int r = 0; r < W; r++) begin
        if (found_q[r]) tmax_q[32*r +: 32] <= bt_q[32*r +: 32];
      end
    end
    // a triangle result beating a ray's best, with its primitive and
    // barycentrics; the packet's start clears the primitives and
    // barycentrics
    if (ld_i) bt_q[32*ld_lane_i +: 32] <= ld_tmax_i;
    if (tri_rsp_i) begin
      for (int r = 0; r < W; r++) begin
        if (tri_win[r]) bt_q[32*r +: 32] <= tri_rsp_t_i[32*(r % TriLanes) +: 32];
      end
    end
    if (ev_check) begin
      bprim_q <= {W{32'hffff_ffff}};
      bu_q    <= '0;
      bv_q    <= '0;
    end else if (tri_rsp_i) begin
      for (int r = 0; r < W; r++) begin
        if (tri_win[r]) begin
          bprim_q[32*r +: 32] <= tri_rsp_prim_i;
          bu_q[32*r +: 32]    <= tri_rsp_u_i[32*(r % TriLanes) +: 32];
          bv_q[32*r +: 32]    <= tri_rsp_v_i[32*(r % TriLanes) +: 32];
        end
      end
    end
  end
  always_ff @(posedge clk_i) begin
    // the counters: zero at the packet's start; with their event, one more
    // for each ray concerned (the box tests: the node's children)
    if (ev_check) begin
      c_nodes_q  <= '0;
      c_box_q    <= '0;
      c_leaves_q <= '0;
      c_tri_q    <= '0;
      c_rst_q    <= '0;
    end else begin
      if (ev_node) begin
        for (int r = 0; r < W; r++) begin
          if (m_q[r]) begin
            c_nodes_q[32*r +: 32] <= c_nodes_q[32*r +: 32] + 32'd1;
            c_box_q[32*r +: 32]   <= c_box_q[32*r +: 32] + 32'(nd.cnt);
          end
        end
      end
      if (ev_leaf || ev_tfetch) begin
        for (int r = 0; r < W; r++) begin
          if (ev_leaf && lm_q[r])   c_leaves_q[32*r +: 32] <= c_leaves_q[32*r +: 32] + 32'd1;
          if (ev_tfetch && lm_q[r]) c_tri_q[32*r +: 32]    <= c_tri_q[32*r +: 32] + 32'd1;
        end
      end
      if (ev_restart) begin
        for (int r = 0; r < W; r++) begin
          if (all_q[r] && !done_q[r]) c_rst_q[32*r +: 32] <= c_rst_q[32*r +: 32] + 32'd1;
        end
      end
    end
  end

  // ---- the packet's counters: zero at its start, each moved by its event ----
  always_ff @(posedge clk_i) begin
    if (ev_check) begin
      {p_nf_q, p_lv_q, p_tf_q, p_bi_q, p_bu_q, p_ti_q, p_tu_q, p_rst_q} <= '0;
      {p_push_q, p_pop_q, p_spill_q, p_fill_q, p_maxd_q} <= '0;
    end else begin
      if (ev_nfetch) p_nf_q <= p_nf_q + 32'd1;
      if (ev_leaf)   p_lv_q <= p_lv_q + 32'd1;
      if (ev_tfetch) p_tf_q <= p_tf_q + 32'd1;
      if (ev_box_iss) begin
        p_bi_q <= p_bi_q + 32'd1;
        p_bu_q <= p_bu_q + 32'(popc(W'(bgroup(m_q, bg_q))));
      end
      if (ev_tri_iss) begin
        p_ti_q <= p_ti_q + 32'd1;
        p_tu_q <= p_tu_q + 32'(popc(W'(tgroup(lm_q, tg_q))));
      end
      if (ev_restart) p_rst_q <= p_rst_q + 32'd1;
      if (ev_push)    p_push_q <= p_push_q + (full ? eb : seb);
      // the most entries: the full stack's count after a push, the short
      // stack's while below k
      if (ev_push && full && 32'(depth_q) + 32'd1 > p_maxd_q) p_maxd_q <= 32'(depth_q) + 32'd1;
      if (ev_push && !full && 32'(used_q) < short_k && 32'(used_q) + 32'd1 > p_maxd_q)
        p_maxd_q <= 32'(used_q) + 32'd1;
      if (ev_pop || ev_fill) p_pop_q <= p_pop_q + ((ev_pop && !full) ? seb : eb);
      if (ev_spill) p_spill_q <= p_spill_q + eb;
      if (ev_fill)  p_fill_q  <= p_fill_q + eb;
    end
  end

  // ---- requests ----
  always_comb begin
    mem_req_o   = 1'b0;
    mem_kind_o  = rt_pkg::MemNode;
    mem_index_o = '0;
    mem_we_o    = 1'b0;
    mem_wdata_o = '0;
    unique case (state_q)
      PNodeReq: begin
        mem_req_o   = nreq_ok;
        mem_index_o = idx_q;
      end
      PTriReq: begin
        mem_req_o   = 1'b1;
        mem_kind_o  = rt_pkg::MemTri;
        mem_index_o = lf_first_q + {27'b0, lf_i_q};
      end
      PSpillReq: begin
        mem_req_o   = 1'b1;
        mem_kind_o  = rt_pkg::MemStack;
        mem_index_o = {16'b0, sp_q};
        mem_we_o    = 1'b1;
        mem_wdata_o = 128'({stk_bot_mask, stk_bot.tnear, stk_bot.cref});
      end
      PFillReq: begin
        mem_req_o   = 1'b1;
        mem_kind_o  = rt_pkg::MemStack;
        mem_index_o = {16'b0, sp_q - 16'd1};
      end
      default: ;
    endcase
  end

  // ---- unit issues: the lanes of the current group ----
  assign box_req_o = (state_q == PBox);
  assign box_k_o   = bk_q;
  assign box_g_o   = bg_q;
  assign box_lane_o = bgroup(m_q, bg_q);
  /* verilator tracing_off */
  always_comb begin
    unique case (bk_q)
      2'd0:    box_pair_o = node_box_q[191:0];
      2'd1:    box_pair_o = node_box_q[383:192];
      2'd2:    box_pair_o = node_box_q[575:384];
      default: box_pair_o = node_box_q[767:576];
    endcase
    for (int l = 0; l < BoxLanes; l++) begin
      logic [LaneW-1:0] r;
      r = LaneW'(32'(bg_q) * BoxLanes + l);
      box_org_o[96*l +: 96]  = org_q[r];
      box_inv_o[96*l +: 96]  = inv_q[r];
      box_tmin_o[32*l +: 32] = tmin_q[r];
      box_tmax_o[32*l +: 32] = tmax_q[32*r +: 32];
    end
    for (int l = 0; l < TriLanes; l++) begin
      logic [LaneW-1:0] r;
      r = LaneW'(32'(tg_q) * TriLanes + l);
      tri_org_o[96*l +: 96]   = org_q[r];
      tri_k_o[6*l +: 6]       = kk_q[r];
      tri_shear_o[96*l +: 96] = shear_q[r];
      tri_tmin_o[32*l +: 32]  = tmin_q[r];
      tri_tmax_o[32*l +: 32]  = tmax_q[32*r +: 32];
    end
  end
  /* verilator tracing_on */
  assign tri_req_o  = (state_q == PTriIssue);
  assign tri_vert_o = tri_vert_q;
  assign tri_prim_o = tri_prim_q;
  assign tri_g_o    = tg_q;
  assign tri_lane_o = tgroup(lm_q, tg_q);

  assign idle_o = (state_q == PIdle);

  // ---- results: one ray a cycle from rr_q, moved on by each ack ----
  logic [LaneW:0] rr_d;
  logic           rr_en;
  assign rr_en = ev_check || ev_ack;
  assign rr_d  = ev_check ? '0 : rr_q + 1'b1;
  always_ff @(posedge clk_i) begin
    if (rr_en) rr_q <= rr_d;
  end
  logic [LaneW-1:0] rl;
  assign rl = rr_q[LaneW-1:0];
  assign res_valid_o  = (state_q == PDone);
  assign res_last_o   = (rr_q + 1'b1 == n_q);
  assign res_id_o     = id_q[rl];
  assign res_status_o = status_q;
  assign res_hit_o    = (status_q == rt_pkg::StatusOk) && hit_q[rl];
  assign res_prim_o   = (status_q == rt_pkg::StatusOk) ? bprim_q[32*rl +: 32] : 32'hffff_ffff;
  assign res_t_o      = (status_q == rt_pkg::StatusOk) ? bt_q[32*rl +: 32] : tmax0_q[rl];
  assign res_u_o      = (status_q == rt_pkg::StatusOk) ? bu_q[32*rl +: 32] : '0;
  assign res_v_o      = (status_q == rt_pkg::StatusOk) ? bv_q[32*rl +: 32] : '0;
  // the ray's counters by name (the packet's stack counters go with
  // pkt_ctr_o); a counter no packet step counts reads 0
  always_comb begin
    res_ctr_o           = '0;
    res_ctr_o.nodes     = c_nodes_q[32*rl +: 32];
    res_ctr_o.leaves    = c_leaves_q[32*rl +: 32];
    res_ctr_o.box_tests = c_box_q[32*rl +: 32];
    res_ctr_o.tri_tests = c_tri_q[32*rl +: 32];
    res_ctr_o.restarts  = c_rst_q[32*rl +: 32];
  end
  assign pkt_ctr_o    = {p_maxd_q, p_fill_q, p_spill_q, p_pop_q, p_push_q, p_rst_q, p_tu_q, p_ti_q,
                         p_bu_q, p_bi_q, p_tf_q, p_lv_q, p_nf_q};

  // ---- tmax * (1 + 2^-21) of a leaf's new hits, one ray per cycle ----
  /* verilator tracing_off */
  always_comb begin
    mul_lane = '0;
    if (state_q == PTmax) begin
      for (int r = W - 1; r >= 0; r--) begin
        if (mul_pend_q[r]) mul_lane = LaneW'(r);
      end
    end
  end
  /* verilator tracing_on */
  assign mul_start = (state_q == PTmax) && (mul_pend_q != '0);
  rt_fp_mul #(.SyncReset (1'b1)) u_tmax_mul (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (mul_start), .a_i (bt_q[32*mul_lane +: 32]),
    .b_i (rt_pkg::BoxRobustScale), .valid_o (mul_valid), .result_o (mul_res)
  );
  rt_delay #(.Width (LaneW), .Depth (rt_pkg::FpMulLatency)) u_mul_lane (
    .clk_i (clk_i), .valid_i (mul_start), .d_i (mul_lane), .q_o (mul_lane_d)
  );

`ifdef RT_ASSERTIONS
  // ---- assertions (built with Verilator --assert) ----
  // A legal state; every mask within the packet's rays; the on-chip stack
  // within its entries.
  assert property (@(posedge clk_i) disable iff (!rst_ni) state_q <= PDone)
    else $error("rt_trav_packet: illegal state %0d", state_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   !(state_q inside {PIdle, PLoad, PCheck}) |-> (m_q & ~all_q) == '0 && (done_q & ~all_q) == '0)
    else $error("rt_trav_packet: the node's mask %0h names a lane without a ray (rays %0h)", m_q, all_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   state_q inside {PTriReq, PTriWait, PTriIssue, PTriDrain, PLeafEnd} |-> (lm_q & ~all_q) == '0)
    else $error("rt_trav_packet: the leaf's mask %0h names a lane without a ray (rays %0h)", lm_q, all_q);
  logic [W-1:0] cm_any;   // rays that hit any child of the held node
  assign cm_any = cm_q[0] | cm_q[1] | cm_q[2] | cm_q[3];
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   state_q == PDecide || state_q == PPush |-> (cm_any & ~m_q) == '0)
    else $error("rt_trav_packet: a child's mask names a lane not active at its node (node %0h)", m_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni) 32'(used_q) <= StackDepth)
    else $error("rt_trav_packet: %0d stack entries on chip, %0d built", used_q, StackDepth);
`endif
endmodule
