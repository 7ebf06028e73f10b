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

  // ---- state ----
  state_e       state_q;
  rt_pkg::trav_status_e status_q;
  logic         closed_q;
  logic [LaneW:0] n_q, inits_q;      // rays in the packet, tmax products received
  logic [W-1:0] all_q;               // the packet's rays
  logic [W-1:0] done_q;              // rays with their any hit
  logic [W-1:0] m_q;                 // active rays of the node being fetched
  logic [W-1:0] lm_q;                // active rays of the leaf
  rt_pkg::trav_scheme_e scheme_q;
  logic         arity4_q;
  logic [31:0]  visits_left_q;

  // the rays
  logic [31:0]  id_q     [W];
  logic [95:0]  org_q    [W];
  logic [95:0]  inv_q    [W];
  logic [5:0]   kk_q     [W];
  logic [95:0]  shear_q  [W];
  logic [31:0]  tmin_q   [W];
  logic [31:0]  tmax_q   [W];        // the tmax the units use (closest hit)
  logic [31:0]  tmax0_q  [W];
  logic [31:0]  tmax_s_q [W];        // tmax * (1 + 2^-21)
  // the closest hit so far (also the leaf's running best)
  logic [W-1:0] hit_q;
  logic [31:0]  bt_q [W];
  logic [31:0]  bprim_q [W];
  logic [31:0]  bu_q [W];
  logic [31:0]  bv_q [W];
  logic [W-1:0] found_q;             // rays whose best moved in this leaf
  // per-ray counters: nodes, leaves, box tests, triangle tests, restarts
  logic [31:0]  c_nodes_q [W];
  logic [31:0]  c_leaves_q [W];
  logic [31:0]  c_box_q [W];
  logic [31:0]  c_tri_q [W];
  logic [31:0]  c_rst_q [W];
  // the packet's counters
  logic [31:0]  p_nf_q, p_lv_q, p_tf_q, p_bi_q, p_bu_q, p_ti_q, p_tu_q, p_rst_q;
  logic [31:0]  p_push_q, p_pop_q, p_spill_q, p_fill_q, p_maxd_q;

  // the held node
  logic [767:0] node_box_q;
  logic [31:0]  node_ref_q [4];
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

  // The rays of a deferred entry that still need it (rt_exec.c live_mask):
  // not done, and the entry distance within the ray's widened tmax; for the
  // on-chip top entry (PPop) and for an entry being filled (PFillWait).
  logic [W-1:0] pop_em, fill_em;
  /* verilator tracing_off */
  always_comb begin
    logic [31:0] tn;
    logic [W-1:0] m;
    pop_em = '0;
    fill_em = '0;
    tn = '0;
    m = '0;
    if (state_q == PPop || state_q == PFillWait) begin
      tn = (state_q == PPop) ? stk_top.tnear : mem_data_i[63:32];
      m  = ((state_q == PPop) ? stk_top_mask : mem_data_i[64 +: W]) & ~done_q;
      for (int r = 0; r < W; r++) begin
        if (m[r] && !f_le(tn, tmax_s_q[r])) m[r] = 1'b0;
      end
      pop_em  = m;
      fill_em = m;
    end
  end
  /* verilator tracing_on */

  // the restart trail's read ports (rt_trav_trail, below)
  logic       tr_found;
  logic [1:0] tr_rd_pos;

  // ---- decisions on the held node: the first child at or after the
  // start position that an active ray hit, and the last one ----
  logic [2:0] dec_start, dec_q, dec_lastp;
  logic       dec_found;
  logic [3:0] hp;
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

  logic trail_scheme, pushes;
  assign trail_scheme = (scheme_q == rt_pkg::TravShortStack) || (scheme_q == rt_pkg::TravRestartTrail);
  assign pushes       = (scheme_q == rt_pkg::TravFullStack) || (scheme_q == rt_pkg::TravShortStack);

  // ---- the restart trail (short stack, restart trail): its operation of
  // this cycle, as the state machine below takes its edge ----
  logic tr_decide, tr_restore, tr_restart;
  logic [5:0] tr_level_in;
  logic [1:0] tr_pos_in;
  logic       tr_last_in;
  // a node's child taken: the level, position and last flag of the decision
  assign tr_decide  = state_q == PDecide && dec_found && trail_scheme;
  // in a pop without the full stack: an entry's level put back, or a restart
  assign tr_restore = state_q == PPop && scheme_q != rt_pkg::TravFullStack && used_q != '0;
  assign tr_restart = state_q == PPop && scheme_q != rt_pkg::TravFullStack && used_q == '0 && tr_found;
  assign tr_level_in = tr_restore ? stk_top.level : level_q[5:0];
  assign tr_pos_in   = tr_restore ? stk_top.pos : dec_q[1:0];
  assign tr_last_in  = tr_restore ? stk_top.last : dec_lastp == dec_q;

  // ---- the stack (full stack, short stack): its operation of this cycle ----
  logic stk_push, stk_pop, stk_spill, stk_fill;
  logic push_full, push_spill;   // PPush: the full stack is at its capacity, its on-chip share
  logic [1:0] push_s;            // PPush: the child slot at the position pushed
  rt_pkg::stack_entry_t stk_entry;
  assign push_full  = 32'(depth_q) >= 32'(cfg_stack_capacity_i) || 32'(depth_q) >= MaxStack;
  assign push_spill = used_q == (SpW+1)'(cfg_stack_onchip_i);
  assign push_s     = ord_q[2*push_p_q[1:0] +: 2];
  always_comb begin
    stk_push  = 1'b0;
    stk_pop   = 1'b0;
    stk_spill = 1'b0;
    stk_fill  = 1'b0;
    unique case (state_q)
      PPush:      stk_push  = !(push_p_q <= q_q) && hp[push_p_q[1:0]] &&
                              (scheme_q != rt_pkg::TravFullStack || (!push_full && !push_spill));
      PSpillWait: stk_spill = 1'b1;
      PPop:       stk_pop   = used_q != '0 && (scheme_q != rt_pkg::TravFullStack || depth_q != '0);
      PFillWait:  stk_fill  = 1'b1;
      default: ;
    endcase
    stk_entry.last  = push_p_q == lastp_q;
    stk_entry.pos   = push_p_q[1:0];
    stk_entry.level = level_q[5:0];
    stk_entry.tnear = ct_q[push_s];
    stk_entry.cref  = node_ref_q[push_s];
  end
  rt_trav_stack #(.Depth (StackDepth), .EntryW (W + rt_pkg::StackEntryBits)) u_stack (
    .clk_i        (clk_i),
    .hold_i       (1'b0),
    .mem_rsp_i    (mem_rsp_i),
    .mem_err_i    (mem_err_i),
    .clear_i      (state_q == PCheck),
    .push_i       (stk_push),
    .push_entry_i ({cm_q[push_s], stk_entry}),
    .wrap_i       (scheme_q != rt_pkg::TravFullStack),
    .wrap_k_i     (cfg_short_k_i),
    .pop_i        (stk_pop),
    .spill_i      (stk_spill),
    .fill_i       (stk_fill),
    .top_o        ({stk_top_mask, stk_top}),
    .bot_o        ({stk_bot_mask, stk_bot}),
    .used_o       (used_q),
    .depth_o      (depth_q),
    .spilled_o    (sp_q)
  );

  rt_trav_trail #(.MaxDepth (MaxDepth)) u_trail (
    .clk_i         (clk_i),
    .hold_i        (1'b0),
    .clear_i       (state_q == PCheck),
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
  logic [31:0] short_k, eb, seb;
  assign short_k = {28'b0, cfg_short_k_i};
  assign eb      = {24'b0, cfg_entry_bytes_i};
  assign seb     = eb + 32'd1;             // short-stack entry: level, position, last

  // ---- requests ----
  always_comb begin
    mem_req_o   = 1'b0;
    mem_kind_o  = rt_pkg::MemNode;
    mem_index_o = '0;
    mem_we_o    = 1'b0;
    mem_wdata_o = '0;
    unique case (state_q)
      PNodeReq: begin
        mem_req_o   = !(trail_scheme && level_q >= 7'(MaxDepth)) && (visits_left_q != '0);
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
      box_tmax_o[32*l +: 32] = tmax_q[r];
    end
    for (int l = 0; l < TriLanes; l++) begin
      logic [LaneW-1:0] r;
      r = LaneW'(32'(tg_q) * TriLanes + l);
      tri_org_o[96*l +: 96]   = org_q[r];
      tri_k_o[6*l +: 6]       = kk_q[r];
      tri_shear_o[96*l +: 96] = shear_q[r];
      tri_tmin_o[32*l +: 32]  = tmin_q[r];
      tri_tmax_o[32*l +: 32]  = tmax_q[r];
    end
  end
  /* verilator tracing_on */
  assign tri_req_o  = (state_q == PTriIssue);
  assign tri_vert_o = tri_vert_q;
  assign tri_prim_o = tri_prim_q;
  assign tri_g_o    = tg_q;
  assign tri_lane_o = tgroup(lm_q, tg_q);

  assign idle_o = (state_q == PIdle);

  // ---- results ----
  logic [LaneW-1:0] rl;
  assign rl = rr_q[LaneW-1:0];
  assign res_valid_o  = (state_q == PDone);
  assign res_last_o   = (rr_q + 1'b1 == n_q);
  assign res_id_o     = id_q[rl];
  assign res_status_o = status_q;
  assign res_hit_o    = (status_q == rt_pkg::StatusOk) && hit_q[rl];
  assign res_prim_o   = (status_q == rt_pkg::StatusOk) ? bprim_q[rl] : 32'hffff_ffff;
  assign res_t_o      = (status_q == rt_pkg::StatusOk) ? bt_q[rl] : tmax0_q[rl];
  assign res_u_o      = (status_q == rt_pkg::StatusOk) ? bu_q[rl] : '0;
  assign res_v_o      = (status_q == rt_pkg::StatusOk) ? bv_q[rl] : '0;
  assign res_ctr_o    = {160'b0, c_rst_q[rl], c_tri_q[rl], c_box_q[rl], c_leaves_q[rl], c_nodes_q[rl]};
  assign pkt_ctr_o    = {p_maxd_q, p_fill_q, p_spill_q, p_pop_q, p_push_q, p_rst_q, p_tu_q, p_ti_q,
                         p_bu_q, p_bi_q, p_tf_q, p_lv_q, p_nf_q};

  // ---- tmax * (1 + 2^-21) of a leaf's new hits, one ray per cycle ----
  logic             mul_start, mul_valid;
  logic [LaneW-1:0] mul_lane, mul_lane_d;
  logic [31:0]      mul_res;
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
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (mul_start), .a_i (bt_q[mul_lane]),
    .b_i (rt_pkg::BoxRobustScale), .valid_o (mul_valid), .result_o (mul_res)
  );
  rt_delay #(.Width (LaneW), .Depth (rt_pkg::FpMulLatency)) u_mul_lane (
    .clk_i (clk_i), .valid_i (mul_start), .d_i (mul_lane), .q_o (mul_lane_d)
  );

  // ---- the state machine ----
  /* verilator tracing_off */
  /* verilator lint_off UNUSEDSIGNAL */
  rt_pkg::node_dec_t nd;   // PNodeWait's node (not in its block: yosys 0.23 reads no members there)
  /* verilator lint_on UNUSEDSIGNAL */
  always_ff @(posedge clk_i) begin
    if (!rst_ni) begin
      state_q <= PIdle;
      status_q <= rt_pkg::StatusOk;
      b_rcv_q <= '0;
      t_rcv_q <= '0;
      mul_pend_q <= '0;
    end else begin
      // loading the packet
      if (ld_i) begin
        id_q[ld_lane_i]    <= ld_id_i;
        org_q[ld_lane_i]   <= ld_org_i;
        inv_q[ld_lane_i]   <= ld_inv_i;
        tmin_q[ld_lane_i]  <= ld_tmin_i;
        tmax_q[ld_lane_i]  <= ld_tmax_i;
        tmax0_q[ld_lane_i] <= ld_tmax_i;
        bt_q[ld_lane_i]    <= ld_tmax_i;
        kk_q[ld_lane_i]    <= ld_k_i;
        shear_q[ld_lane_i] <= ld_shear_i;
      end
      if (init_i) begin
        tmax_s_q[init_lane_i] <= init_tmax_s_i;
        inits_q <= inits_q + 1'b1;
      end
      if (close_i) begin
        closed_q <= 1'b1;
        n_q      <= close_n_i;
      end

      // box results: each lane's hit joins its child's mask, in ray order
      if (box_rsp_i) begin
        logic [31:0] t;
        t = ct_q[box_rsp_k_i];
        for (int l = 0; l < BoxLanes; l++) begin
          if (box_rsp_lane_i[l] && box_rsp_hit_i[l]) begin
            cm_q[box_rsp_k_i][32'(box_rsp_g_i) * BoxLanes + l] <= 1'b1;
            if (rt_pkg::fp_lt(box_rsp_tnear_i[32*l +: 32], t)) t = box_rsp_tnear_i[32*l +: 32];
          end
        end
        ct_q[box_rsp_k_i] <= t;
        b_rcv_q <= b_rcv_q + 8'd1;
      end
      // triangle results: each lane's hit against its ray's best so far
      if (tri_rsp_i) begin
        for (int l = 0; l < TriLanes; l++) begin
          logic [LaneW-1:0] r;
          logic [31:0] tt;
          r  = LaneW'(32'(tri_rsp_g_i) * TriLanes + l);
          tt = tri_rsp_t_i[32*l +: 32];
          if (tri_rsp_lane_i[l] && tri_rsp_hit_i[l] &&
              (rt_pkg::fp_lt(tt, bt_q[r]) || (rt_pkg::fp_eq(tt, bt_q[r]) && tri_rsp_prim_i < bprim_q[r]))) begin
            bt_q[r]    <= tt;
            bprim_q[r] <= tri_rsp_prim_i;
            bu_q[r]    <= tri_rsp_u_i[32*l +: 32];
            bv_q[r]    <= tri_rsp_v_i[32*l +: 32];
            found_q[r] <= 1'b1;
          end
        end
        t_rcv_q <= t_rcv_q + 8'd1;
      end
      if (mul_valid) begin
        tmax_s_q[mul_lane_d] <= mul_res;
        mul_out_q <= mul_out_q - 1'b1;
      end
      if (mul_start) mul_pend_q[mul_lane] <= 1'b0;

      unique case (state_q)
        PIdle: if (open_i) begin
          inits_q  <= '0;
          closed_q <= close_i;
          n_q      <= close_n_i;
          state_q  <= PLoad;
        end

        PLoad: if (closed_q && inits_q == n_q) begin
          state_q <= (n_q == '0) ? PIdle : PCheck;
        end

        PCheck: begin
          all_q    <= W'((33'd1 << n_q) - 33'd1);
          m_q      <= W'((33'd1 << n_q) - 33'd1);
          done_q   <= '0;
          hit_q    <= '0;
          scheme_q <= cfg_scheme_i;
          arity4_q <= cfg_arity4_i;
          visits_left_q <= cfg_max_visits_i;
          idx_q    <= '0;
          level_q  <= '0;
          status_q <= rt_pkg::StatusOk;
          rr_q     <= '0;
          for (int r = 0; r < W; r++) begin
            bprim_q[r] <= 32'hffff_ffff;
            bu_q[r]    <= '0;
            bv_q[r]    <= '0;
            {c_nodes_q[r], c_leaves_q[r], c_box_q[r], c_tri_q[r], c_rst_q[r]} <= '0;
          end
          {p_nf_q, p_lv_q, p_tf_q, p_bi_q, p_bu_q, p_ti_q, p_tu_q, p_rst_q} <= '0;
          {p_push_q, p_pop_q, p_spill_q, p_fill_q, p_maxd_q} <= '0;
          if (cfg_node_count_i == '0) begin
            status_q <= rt_pkg::StatusNodeIndex;
            state_q  <= PDone;
          end else if ((cfg_scheme_i == rt_pkg::TravFullStack &&
                        (cfg_stack_onchip_i == '0 || 32'(cfg_stack_onchip_i) > StackDepth)) ||
                       (cfg_scheme_i == rt_pkg::TravShortStack &&
                        (cfg_short_k_i == '0 || cfg_short_k_i > 4'd8))) begin
            status_q <= rt_pkg::StatusStack;
            state_q  <= PDone;
          end else if (cfg_scheme_i == rt_pkg::TravParentBacktrack) begin
            status_q <= rt_pkg::StatusNode;
            state_q  <= PDone;
          end else begin
            state_q <= PNodeReq;
          end
        end

        PNodeReq: begin
          if (trail_scheme && level_q >= 7'(MaxDepth)) begin
            status_q <= rt_pkg::StatusDepth;
            state_q  <= PDone;
          end else if (visits_left_q == '0) begin
            status_q <= rt_pkg::StatusVisits;
            state_q  <= PDone;
          end else if (mem_gnt_i) begin
            visits_left_q <= visits_left_q - 32'd1;
            state_q <= PNodeWait;
          end
        end

        PNodeWait: if (mem_rsp_i) begin
          // decode and check the node (rt_pkg::node_decode) with the sign
          // order of the leader, ray 0, which must name each child once
          rt_pkg::trav_status_e derr;
          /* verilator lint_off BLKSEQ */
          nd = rt_pkg::node_decode(mem_data_i, arity4_q, {inv_q[0][95], inv_q[0][63], inv_q[0][31]},
                                   cfg_node_count_i, cfg_tri_count_i);
          /* verilator lint_on BLKSEQ */
          derr = nd.err;
          if (derr == rt_pkg::StatusOk && !nd.order_ok) derr = rt_pkg::StatusNode;
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= PDone;
          end else begin
            p_nf_q <= p_nf_q + 32'd1;
            if (derr != rt_pkg::StatusOk) begin
              status_q <= derr;
              state_q  <= PDone;
            end else begin
              /* verilator lint_off UNUSEDSIGNAL */
          logic [BGW:0] g0;   // the found bit of g0 is known
          /* verilator lint_on UNUSEDSIGNAL */
              g0 = bnext(m_q, '0);
              for (int k = 0; k < 4; k++) begin
                node_ref_q[k] <= nd.refs[32*k +: 32];
                cm_q[k] <= '0;
                ct_q[k] <= PosInf;
              end
              node_box_q <= mem_data_i[767:0];
              cnt_q   <= nd.cnt;
              ord_q   <= nd.sord;
              for (int r = 0; r < W; r++) begin
                if (m_q[r]) begin
                  c_nodes_q[r] <= c_nodes_q[r] + 32'd1;
                  c_box_q[r]   <= c_box_q[r] + 32'(nd.cnt);
                end
              end
              bk_q    <= '0;
              bg_q    <= g0[BGW-1:0];
              b_iss_q <= '0;
              b_rcv_q <= '0;
              state_q <= PBox;
            end
          end
        end

        PBox: if (box_gnt_i) begin
          /* verilator lint_off UNUSEDSIGNAL */
          logic [BGW:0] gn, g0;   // the found bit of g0 is known
          /* verilator lint_on UNUSEDSIGNAL */
          gn = bnext(m_q, (BGW+1)'(bg_q) + 1'b1);
          g0 = bnext(m_q, '0);
          p_bi_q  <= p_bi_q + 32'd1;
          p_bu_q  <= p_bu_q + 32'(popc(W'(bgroup(m_q, bg_q)) ));
          b_iss_q <= b_iss_q + 8'd1;
          if (gn[BGW]) begin
            bg_q <= gn[BGW-1:0];
          end else begin
            bg_q <= g0[BGW-1:0];
            bk_q <= bk_q + 2'd1;
            if (3'(bk_q) + 3'd1 == cnt_q) state_q <= PBoxWait;
          end
        end

        PBoxWait: if (b_rcv_q == b_iss_q && !box_rsp_i) state_q <= PDecide;

        PDecide: begin
          if (!dec_found) begin
            pop_level_q <= 8'(level_q) - 8'sd1;
            state_q     <= PPop;
          end else begin
            q_q      <= dec_q;
            lastp_q  <= dec_lastp;
            push_p_q <= cnt_q - 3'd1;
            cref_q   <= node_ref_q[ord_q[2*dec_q[1:0] +: 2]];
            cmask_q  <= cm_q[ord_q[2*dec_q[1:0] +: 2]];
            state_q  <= pushes ? PPush : PChild;
          end
        end

        PPush: begin
          if (push_p_q <= q_q) begin
            state_q <= PChild;
          end else if (!hp[push_p_q[1:0]]) begin
            push_p_q <= push_p_q - 3'd1;
          end else if (scheme_q == rt_pkg::TravFullStack) begin
            if (push_full) begin
              status_q <= rt_pkg::StatusStack;
              state_q  <= PDone;
            end else if (push_spill) begin
              state_q <= PSpillReq;
            end else begin
              p_push_q <= p_push_q + eb;
              if (32'(depth_q) + 32'd1 > p_maxd_q) p_maxd_q <= 32'(depth_q) + 32'd1;
              push_p_q <= push_p_q - 3'd1;
            end
          end else begin
            if (32'(used_q) < short_k) begin
              if (32'(used_q) + 32'd1 > p_maxd_q) p_maxd_q <= 32'(used_q) + 32'd1;
            end
            p_push_q <= p_push_q + seb;
            push_p_q <= push_p_q - 3'd1;
          end
        end

        PSpillReq: if (mem_gnt_i) state_q <= PSpillWait;

        PSpillWait: if (mem_rsp_i) begin
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= PDone;
          end else begin
            p_spill_q <= p_spill_q + eb;
            state_q   <= PPush;
          end
        end

        PChild: begin
          if (cref_q[31]) begin
            pop_level_q <= 8'(level_q);
            lm_q        <= cmask_q;
            state_q     <= PLeaf;
          end else begin
            idx_q   <= {1'b0, cref_q[30:0]};
            level_q <= level_q + 7'd1;
            m_q     <= cmask_q;
            state_q <= PNodeReq;
          end
        end

        PPop: begin
          if (scheme_q == rt_pkg::TravFullStack) begin
            if (depth_q == '0) begin
              state_q <= PDone;
            end else if (used_q == '0) begin
              state_q <= PFillReq;
            end else begin
              logic [W-1:0] em;
              em = pop_em;
              p_pop_q  <= p_pop_q + eb;
              if (em != '0) begin
                cref_q  <= stk_top.cref;
                cmask_q <= em;
                state_q <= PChild;
              end
            end
          end else if (used_q != '0) begin
            logic [5:0] el;
            logic [W-1:0] em;
            el = stk_top.level;
            em = pop_em;
            p_pop_q <= p_pop_q + seb;
            pop_level_q <= 8'(el);
            if (em != '0) begin
              cref_q  <= stk_top.cref;
              cmask_q <= em;
              level_q <= 7'(el);
              state_q <= PChild;
            end
          end else if (!tr_found) begin
            state_q <= PDone;
          end else begin
            p_rst_q <= p_rst_q + 32'd1;
            for (int r = 0; r < W; r++) begin
              if (all_q[r] && !done_q[r]) c_rst_q[r] <= c_rst_q[r] + 32'd1;
            end
            m_q     <= all_q & ~done_q;
            idx_q   <= '0;
            level_q <= '0;
            state_q <= PNodeReq;
          end
        end

        PFillReq: if (mem_gnt_i) state_q <= PFillWait;

        PFillWait: if (mem_rsp_i) begin
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= PDone;
          end else begin
            logic [W-1:0] em;
            em = fill_em;
            p_fill_q  <= p_fill_q + eb;
            p_pop_q   <= p_pop_q + eb;
            if (em != '0) begin
              cref_q  <= mem_data_i[31:0];
              cmask_q <= em;
              state_q <= PChild;
            end else begin
              state_q <= PPop;
            end
          end
        end

        PLeaf: begin
          if (visits_left_q == '0) begin
            status_q <= rt_pkg::StatusVisits;
            state_q  <= PDone;
          end else begin
            /* verilator lint_off UNUSEDSIGNAL */
          logic [TGW:0] g0;   // the found bit of g0 is known
          /* verilator lint_on UNUSEDSIGNAL */
            g0 = tnext(lm_q, '0);
            visits_left_q <= visits_left_q - 32'd1;
            p_lv_q     <= p_lv_q + 32'd1;
            for (int r = 0; r < W; r++) begin
              if (lm_q[r]) c_leaves_q[r] <= c_leaves_q[r] + 32'd1;
            end
            lf_first_q <= {5'b0, cref_q[30:4]};
            lf_cnt_q   <= {1'b0, cref_q[3:0]} + 5'd1;
            lf_i_q     <= '0;
            tg_q       <= g0[TGW-1:0];
            t_iss_q    <= '0;
            t_rcv_q    <= '0;
            found_q    <= '0;
            state_q    <= PTriReq;
          end
        end

        PTriReq: if (mem_gnt_i) state_q <= PTriWait;

        PTriWait: if (mem_rsp_i) begin
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= PDrain;
          end else begin
            p_tf_q     <= p_tf_q + 32'd1;
            tri_vert_q <= mem_data_i[287:0];
            tri_prim_q <= mem_data_i[319:288];
            for (int r = 0; r < W; r++) begin
              if (lm_q[r]) c_tri_q[r] <= c_tri_q[r] + 32'd1;
            end
            state_q <= PTriIssue;
          end
        end

        PTriIssue: if (tri_gnt_i) begin
          /* verilator lint_off UNUSEDSIGNAL */
          logic [TGW:0] gn, g0;   // the found bit of g0 is known
          /* verilator lint_on UNUSEDSIGNAL */
          gn = tnext(lm_q, (TGW+1)'(tg_q) + 1'b1);
          g0 = tnext(lm_q, '0);
          p_ti_q  <= p_ti_q + 32'd1;
          p_tu_q  <= p_tu_q + 32'(popc(W'(tgroup(lm_q, tg_q))));
          t_iss_q <= t_iss_q + 8'd1;
          if (gn[TGW]) begin
            tg_q <= gn[TGW-1:0];
          end else begin
            tg_q   <= g0[TGW-1:0];
            lf_i_q <= lf_i_q + 5'd1;
            state_q <= (lf_i_q + 5'd1 == lf_cnt_q) ? PTriDrain : PTriReq;
          end
        end

        PTriDrain: if (t_rcv_q == t_iss_q && !tri_rsp_i) state_q <= PLeafEnd;

        PLeafEnd: begin
          for (int r = 0; r < W; r++) begin
            if (found_q[r]) begin
              tmax_q[r] <= bt_q[r];
              hit_q[r]  <= 1'b1;
            end
          end
          if (cfg_any_hit_i) done_q <= done_q | found_q;
          mul_pend_q <= found_q;
          mul_out_q  <= (LaneW+1)'(popc(found_q));
          state_q    <= PTmax;
        end

        PTmax: if (mul_pend_q == '0 && mul_out_q == '0 && !mul_valid) begin
          state_q <= ((done_q & all_q) == all_q) ? PDone : PPop;
        end

        PDrain: if (t_rcv_q == t_iss_q && !tri_rsp_i) state_q <= PDone;

        PDone: if (res_ack_i) begin
          rr_q <= rr_q + 1'b1;
          if (rr_q + 1'b1 == n_q) state_q <= PIdle;
        end

        default: state_q <= PIdle;
      endcase
    end
  end
  /* verilator tracing_on */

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
