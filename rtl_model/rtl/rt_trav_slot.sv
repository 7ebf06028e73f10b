// rt_trav_slot: one ray slot of the traversal core. It holds a ray's whole
// traversal state (node, stack or trail, closest hit, counters) and steps it
// through the scheme chosen by cfg_scheme_i. The steps and the counters are
// those of rt_traverse() in rtl_model/cmodel/rt_trav.c; docs/traversal.md
// describes the schemes. The slot is a sequencer over the ray's stack
// (rt_trav_stack) and restart trail (rt_trav_trail): each cycle it decides
// the operation they take as its state machine takes its edge. It shares
// the box units, the triangle units and the memory port with the other
// slots: it raises a request and waits for the core's grant. It has at most
// one memory request outstanding.
//
// The core may gate the slot's clock: stall_o says that the slot's state
// cannot change in this cycle unless one of its events arrives (a ray, its
// first tmax product, a grant, a memory or triangle response, the end of its
// box phase, the result's acknowledge), and
// the core then stops its clock until one does. For that, everything the
// slot computes from those inputs is computed inside its clocked process,
// and its combinational logic reads only its own registers (the launch
// configuration bits it needs are copied when a ray starts), so a simulator
// evaluates none of it in a cycle the slot is stopped.
module rt_trav_slot #(
  parameter int unsigned StackDepth = 8      // on-chip stack entries, power of two, >= 8
) (
  input  logic          clk_i,
  input  logic          rst_ni,

  // launch configuration, stable while any slot is busy
  input  logic [31:0]   cfg_node_count_i,
  input  logic [31:0]   cfg_tri_count_i,
  input  logic          cfg_arity4_i,
  input  rt_pkg::trav_scheme_e cfg_scheme_i,
  input  logic [3:0]    cfg_short_k_i,
  input  logic [7:0]    cfg_stack_onchip_i,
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
  input  logic [1023:0] mem_data_i,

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
  localparam int unsigned SpW      = $clog2(StackDepth);
  localparam logic [31:0] NoParent = 32'hffff_ffff;
  localparam logic [31:0] Scale    = rt_pkg::BoxRobustScale;
  localparam logic [31:0] FullEntryBytes  = 32'd8;
  localparam logic [31:0] ShortEntryBytes = 32'd9;

  typedef enum logic [4:0] {
    SIdle, SInit, SCheck, SNodeReq, SNodeWait, SBox, SDecide,
    SPush, SSpillReq, SSpillWait, SChild, SPop, SFillReq, SFillWait, SLeaf,
    STriReq, STriWait, STriIssue, STriDrain, SLeafEnd, STmax, SPbScan, SPbUp,
    SPbUpFind, SDrain, SDone
  } state_e;

  // binary32 comparisons: rt_pkg::fp_lt, fp_eq (DAZ, NaN unordered)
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

  // ---- state ----
  state_e       state_q, prev_q;      // prev_q: the state before the last edge
  rt_pkg::trav_status_e status_q;
  logic [31:0]  id_q;
  logic [95:0]  org_q, inv_q, shear_q;
  logic [5:0]   k_q;
  logic [31:0]  tmin_q, tmax_q, tmax0_q, tmax_s_q;   // tmax_q: closest distance
  logic         best_hit_q;
  logic [31:0]  best_prim_q, best_u_q, best_v_q;
  logic [31:0]  c_nodes_q, c_leaves_q, c_box_q, c_tri_q, c_restarts_q, c_maxd_q;
  logic [31:0]  c_push_q, c_pop_q, c_spill_q, c_fill_q;
  logic [31:0]  visits_left_q;    // node and leaf visits left before StVisits

  logic [31:0]  idx_q;            // node being fetched / held
  logic [6:0]   level_q;          // its level (trail and parent schemes)
  logic         up_q;             // parent scheme: this fetch climbs back up
  logic [31:0]  from_q;           // parent scheme: the child climbed from
  logic [31:0]  node_ref_q [4];   // the held node (its boxes are in the core):
                                  // child references
  logic [31:0]  node_parent_q;    // and parent
  logic [2:0]   cnt_q;
  logic [7:0]   sord_q;           // sign order, slot of position j at 2j
  // the held node's box results, copied from the core when the slot wakes
  // (so that the slot's logic reads only its own registers)
  logic [3:0]   hit_q;
  logic [31:0]  tnear_q [4];
  logic [2:0]   next_q;           // parent scheme: next position to look at
  logic signed [7:0] pop_level_q; // trail schemes: levels below are finished
  logic [2:0]   q_q, lastp_q, push_p_q;
  logic [31:0]  cref_q;           // child to enter next
  rt_pkg::trav_scheme_e scheme_q;  // cfg_scheme_i, cfg_arity4_i and the full stack's
  logic [SpW:0] onchip_q;         // on-chip share and capacity of the ray's launch
  logic [15:0]  capacity_q;
  logic         arity4_q;

  // stack: ref, tnear, level, position, last
  // (rt_trav_stack, below: its top and oldest on-chip entries, their counts)
  rt_pkg::stack_entry_t stk_top;
  /* verilator lint_off UNUSEDSIGNAL */
  rt_pkg::stack_entry_t stk_bot;  // a spill writes its child and distance
  /* verilator lint_on UNUSEDSIGNAL */
  logic [SpW:0] used_q;           // entries on chip
  logic [15:0]  depth_q;          // FULL_STACK: entries in all
  logic [15:0]  sp_q;             // FULL_STACK: entries in device memory

  // leaf
  logic [31:0]  lf_first_q;
  logic [4:0]   lf_cnt_q, lf_i_q, lf_rcv_q, tri_inflight_q;
  logic         lf_found_q;
  logic [31:0]  lf_prim_q, lf_t_q, lf_u_q, lf_v_q;
  logic [287:0] tri_vert_q;
  logic [31:0]  tri_prim_q;

  // ---- tmax * (1 + 2^-21), recomputed whenever a leaf lowers tmax (the
  // core computes it for the ray's first tmax: init_i) ----
  logic        mul_start, mul_valid;
  logic [31:0] mul_a, mul_res;
  rt_fp_mul #(.SyncReset (1'b1)) u_tmax_mul (
    .clk_i    (clk_i),
    .rst_ni   (rst_ni),
    .valid_i  (mul_start),
    .a_i      (mul_a),
    .b_i      (Scale),
    .valid_o  (mul_valid),
    .result_o (mul_res)
  );

  // The child order and the decisions below matter only in the states that
  // use them; in every other state their comb logic is skipped.
  logic use_order;
  assign use_order = (state_q == SDecide) || (state_q == SPush) || (state_q == SPbScan) ||
                     (state_q == SPbUpFind);

  // distance order of the held node: rank by (tnear, slot)
  logic [1:0] dord [4];
  logic [1:0] rank [4];
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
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
  end
  /* verilator tracing_on */

  // slot at each position, whether it hits, whether it is still worth a visit
  logic [1:0] ord [4];
  logic [3:0] hp, hlive;
  /* verilator tracing_off */
  always_comb begin
    for (int p = 0; p < 4; p++) begin
      ord[p]   = (scheme_q == rt_pkg::TravParentBacktrack) ? sord_q[2*p +: 2] : dord[p];
      hp[p]    = 1'b0;
      hlive[p] = 1'b0;
      if (use_order) begin
        hp[p]    = (3'(p) < cnt_q) && hit_q[ord[p]];
        hlive[p] = hp[p] && f_le(tnear_q[ord[p]], tmax_s_q);
      end
    end
  end
  /* verilator tracing_on */

  // the restart trail's read ports (rt_trav_trail, below)
  logic       tr_found;
  logic [1:0] tr_rd_pos;

  // first hit position at or after the start, and the last hit position
  logic [2:0] dec_start, dec_q, dec_lastp, scan_p;
  logic       dec_found, scan_found;
  /* verilator tracing_off */
  always_comb begin
    dec_start  = (scheme_q == rt_pkg::TravFullStack) ? 3'd0 : {1'b0, tr_rd_pos};
    dec_found  = 1'b0;
    dec_q      = '0;
    dec_lastp  = '0;
    scan_found = 1'b0;
    scan_p     = '0;
    if (use_order) begin
      {dec_found, dec_q}   = first_from(hp, dec_start);
      {scan_found, scan_p} = first_from(hlive, next_q);
      for (int p = 0; p < 4; p++) begin
        if (hp[p] && 3'(p) >= dec_q) dec_lastp = 3'(p);
      end
    end
  end
  /* verilator tracing_on */

  // parent scheme: position of the child climbed from
  logic       up_found;
  logic [2:0] up_q_pos;
  /* verilator tracing_off */
  always_comb begin
    up_found = 1'b0;
    up_q_pos = '0;
    if (state_q == SPbUpFind) begin
      for (int p = 0; p < 4; p++) begin
        if (3'(p) < cnt_q && node_ref_q[ord[p]] == from_q) begin
          up_found = 1'b1;
          up_q_pos = 3'(p);
        end
      end
    end
  end
  /* verilator tracing_on */



  logic [31:0] short_k;
  assign short_k = {28'b0, cfg_short_k_i};
  logic trail_scheme;
  assign trail_scheme = (scheme_q == rt_pkg::TravShortStack) || (scheme_q == rt_pkg::TravRestartTrail);
  logic pushes;
  assign pushes = (scheme_q == rt_pkg::TravFullStack) || (scheme_q == rt_pkg::TravShortStack);

  // ---- the restart trail (short stack, restart trail): its operation of
  // this cycle, as the state machine below takes its edge ----
  logic tr_decide, tr_restore, tr_restart;
  logic [5:0] tr_level_in;
  logic [1:0] tr_pos_in;
  logic       tr_last_in;
  // a node's child taken: the level, position and last flag of the decision
  assign tr_decide  = state_q == SDecide && dec_found && trail_scheme;
  // in a pop without the full stack: an entry's level put back, or a restart
  assign tr_restore = state_q == SPop && scheme_q != rt_pkg::TravFullStack && used_q != '0;
  assign tr_restart = state_q == SPop && scheme_q != rt_pkg::TravFullStack && used_q == '0 && tr_found;
  assign tr_level_in = tr_restore ? stk_top.level : level_q[5:0];
  assign tr_pos_in   = tr_restore ? stk_top.pos : dec_q[1:0];
  assign tr_last_in  = tr_restore ? stk_top.last : dec_lastp == dec_q;

  // ---- the stack (full stack, short stack): its operation of this cycle ----
  logic stk_clear, stk_push, stk_pop, stk_spill, stk_fill;
  logic push_full, push_spill;    // SPush: the full stack is at its capacity, its on-chip share
  rt_pkg::stack_entry_t stk_entry;
  assign push_full  = 32'(depth_q) >= 32'(capacity_q) || 32'(depth_q) >= MaxStack;
  assign push_spill = used_q == onchip_q;
  always_comb begin
    stk_clear = state_q == SInit;
    stk_push  = 1'b0;
    stk_pop   = 1'b0;
    stk_spill = 1'b0;
    stk_fill  = 1'b0;
    unique case (state_q)
      SPush:      stk_push  = !(push_p_q <= q_q) && hp[push_p_q[1:0]] &&
                              (scheme_q != rt_pkg::TravFullStack || (!push_full && !push_spill));
      SSpillWait: stk_spill = 1'b1;
      SPop:       stk_pop   = used_q != '0 && (scheme_q != rt_pkg::TravFullStack || depth_q != '0);
      SFillWait:  stk_fill  = 1'b1;
      default: ;
    endcase
    stk_entry.last  = push_p_q == lastp_q;
    stk_entry.pos   = push_p_q[1:0];
    stk_entry.level = level_q[5:0];
    stk_entry.tnear = tnear_q[ord[push_p_q[1:0]]];
    stk_entry.cref  = node_ref_q[ord[push_p_q[1:0]]];
  end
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
    .clear_i      (stk_clear),
    .push_i       (stk_push),
    .push_entry_i (stk_entry),
    .wrap_i       (scheme_q != rt_pkg::TravFullStack),
    .wrap_k_i     (cfg_short_k_i),
    .pop_i        (stk_pop),
    .spill_i      (stk_spill),
    .fill_i       (stk_fill),
    .top_o        (stk_top),
    .bot_o        (stk_bot),
    .used_o       (used_q),
    .depth_o      (depth_q),
    .spilled_o    (sp_q)
  );

  rt_trav_trail #(.MaxDepth (MaxDepth)) u_trail (
    .clk_i         (clk_i),
    .hold_i        (hold_i),
    .clear_i       (state_q == SInit),
    .decide_i      (tr_decide),
    .restore_i     (tr_restore),
    .restart_i     (tr_restart),
    .level_i       (tr_level_in),
    .pos_i         (tr_pos_in),
    .last_i        (tr_last_in),
    .keep_i        (dec_q == dec_start),
    .rd_level_i    (level_q[5:0]),
    .rd_pos_o      (tr_rd_pos),
    .search_i      (state_q == SPop),
    .pop_level_i   (pop_level_q),
    .found_o       (tr_found)
  );


  // ---- requests ----
  always_comb begin
    mem_req_o   = 1'b0;
    mem_kind_o  = rt_pkg::MemNode;
    mem_index_o = '0;
    mem_we_o    = 1'b0;
    mem_wdata_o = '0;
    unique case (state_q)
      SNodeReq: begin
        mem_req_o  = !(trail_scheme && level_q >= 7'(MaxDepth)) &&
                     (visits_left_q != '0);
        mem_index_o = idx_q;
      end
      STriReq: begin
        mem_req_o  = 1'b1;
        mem_kind_o  = rt_pkg::MemTri;
        mem_index_o = lf_first_q + {27'b0, lf_i_q};
      end
      SSpillReq: begin
        mem_req_o   = 1'b1;
        mem_kind_o  = rt_pkg::MemStack;
        mem_index_o = {16'b0, sp_q};
        mem_we_o    = 1'b1;
        mem_wdata_o = {stk_bot.tnear, stk_bot.cref};
      end
      SFillReq: begin
        mem_req_o  = 1'b1;
        mem_kind_o  = rt_pkg::MemStack;
        mem_index_o = {16'b0, sp_q - 16'd1};
      end
      default: ;
    endcase
  end

  // The states that wait for an event, and for nothing else.
  always_comb begin
    unique case (state_q)
      SIdle, SInit, SNodeWait, STriWait, SSpillWait, SFillWait, SBox, STriIssue, SDone:
        stall_o = 1'b1;
      SNodeReq, STriReq, SSpillReq, SFillReq: stall_o = mem_req_o;   // waiting for a grant
      STriDrain: stall_o = (lf_rcv_q != lf_cnt_q);
      SDrain:    stall_o = (tri_inflight_q != '0);
      default:   stall_o = 1'b0;
    endcase
  end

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

  assign box_req_o  = (state_q == SBox);
  assign box_cnt_o  = cnt_q;
  assign node_wait_o = (state_q == SNodeWait);
  assign tri_req_o  = (state_q == STriIssue);
  assign tri_vert_o = tri_vert_q;
  assign tri_prim_o = tri_prim_q;

  assign idle_o    = (state_q == SIdle);
  assign org_o     = org_q;
  assign inv_dir_o = inv_q;
  assign tmin_o    = tmin_q;
  assign tmax_o    = tmax_q;
  assign k_o       = k_q;
  assign shear_o   = shear_q;

  assign done_o       = (state_q == SDone);
  assign res_id_o     = id_q;
  assign res_status_o = status_q;
  assign res_hit_o    = best_hit_q;
  assign res_prim_o   = best_prim_q;
  assign res_t_o      = tmax_q;
  assign res_u_o      = best_u_q;
  assign res_v_o      = best_v_q;
  assign res_ctr_o    = {c_fill_q, c_spill_q, c_pop_q, c_push_q, c_maxd_q, c_restarts_q,
                         c_tri_q, c_box_q, c_leaves_q, c_nodes_q};

  assign mul_start = (state_q == SLeafEnd) && lf_found_q;
  assign mul_a     = lf_t_q;

  // ---- the state machine ----
  // Synchronous reset (the core clocks every slot while rst_ni is low): a
  // simulator then schedules the slot's logic on one trigger, its clock, and
  // not on a second one for the reset.
  /* verilator tracing_off */
  rt_pkg::node_dec_t nd;   // SNodeWait's node (not in its block: yosys 0.23 reads no members there)
  always_ff @(posedge clk_i) begin
    if (!rst_ni) begin
      state_q <= SIdle;
      prev_q  <= SIdle;
      status_q <= rt_pkg::StatusOk;
      tri_inflight_q <= '0;
      lf_rcv_q <= '0;
    end else begin
      // a triangle result that beats the leaf's best so far
      if (tri_rsp_i && tri_rsp_hit_i &&
          (rt_pkg::fp_lt(tri_rsp_t_i, lf_t_q) ||
           (rt_pkg::fp_eq(tri_rsp_t_i, lf_t_q) && tri_rsp_prim_i < lf_prim_q))) begin
        lf_found_q <= 1'b1;
        lf_prim_q  <= tri_rsp_prim_i;
        lf_t_q     <= tri_rsp_t_i;
        lf_u_q     <= tri_rsp_u_i;
        lf_v_q     <= tri_rsp_v_i;
      end
      tri_inflight_q <= tri_inflight_q + {4'b0, tri_req_o && tri_gnt_i} - {4'b0, tri_rsp_i};
      lf_rcv_q       <= lf_rcv_q + {4'b0, tri_rsp_i};

      if (!hold_i) prev_q <= state_q;
      if (!hold_i) unique case (state_q)
        SIdle: if (start_i) begin
          id_q        <= ray_id_i;
          org_q       <= ray_org_i;
          inv_q       <= ray_inv_dir_i;
          tmin_q      <= ray_tmin_i;
          tmax_q      <= ray_tmax_i;
          tmax0_q     <= ray_tmax_i;
          k_q         <= ray_k_i;
          shear_q     <= ray_shear_i;
          best_hit_q  <= 1'b0;
          best_prim_q <= 32'hffff_ffff;
          best_u_q    <= '0;
          best_v_q    <= '0;
          status_q    <= rt_pkg::StatusOk;
          {c_nodes_q, c_leaves_q, c_box_q, c_tri_q, c_restarts_q} <= '0;
          {c_maxd_q, c_push_q, c_pop_q, c_spill_q, c_fill_q} <= '0;
          visits_left_q <= cfg_max_visits_i;
          idx_q       <= '0;
          level_q     <= '0;
          up_q        <= 1'b0;
          scheme_q    <= cfg_scheme_i;
          onchip_q    <= (SpW+1)'(cfg_stack_onchip_i);
          capacity_q  <= cfg_stack_capacity_i;
          arity4_q    <= cfg_arity4_i;
          state_q     <= SInit;
        end

        SInit: if (init_i) begin
          tmax_s_q <= init_tmax_s_i;
          state_q  <= SCheck;
        end

        SCheck: begin
          if (cfg_node_count_i == '0) begin
            status_q <= rt_pkg::StatusNodeIndex;
            state_q  <= SDrain;
          end else if ((scheme_q == rt_pkg::TravFullStack &&
                        (cfg_stack_onchip_i == '0 || 32'(cfg_stack_onchip_i) > StackDepth)) ||
                       (scheme_q == rt_pkg::TravShortStack &&
                        (short_k == '0 || short_k > 32'd8))) begin
            status_q <= rt_pkg::StatusStack;
            state_q  <= SDrain;
          end else begin
            state_q <= SNodeReq;
          end
        end

        SNodeReq: begin
          if (trail_scheme && level_q >= 7'(MaxDepth)) begin
            status_q <= rt_pkg::StatusDepth;
            state_q  <= SDrain;
          end else if (visits_left_q == '0) begin
            status_q <= rt_pkg::StatusVisits;
            state_q  <= SDrain;
          end else if (mem_gnt_i) begin
            visits_left_q <= visits_left_q - 32'd1;
            state_q  <= SNodeWait;
          end
        end

        SNodeWait: if (mem_rsp_i) begin
          // decode and check the node (rt_pkg::node_decode); the sign order
          // is the parent scheme's, which also needs it to name each child
          rt_pkg::trav_status_e dec_err;
          /* verilator lint_off BLKSEQ */
          nd = rt_pkg::node_decode(mem_data_i, arity4_q, {inv_q[95], inv_q[63], inv_q[31]},
                                   cfg_node_count_i, cfg_tri_count_i);
          /* verilator lint_on BLKSEQ */
          dec_err = nd.err;
          if (dec_err == rt_pkg::StatusOk && scheme_q == rt_pkg::TravParentBacktrack && !nd.order_ok) dec_err = rt_pkg::StatusNode;
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= SDrain;
          end else begin
            c_nodes_q <= c_nodes_q + 32'd1;
            for (int k = 0; k < 4; k++) begin
              node_ref_q[k] <= nd.refs[32*k +: 32];
            end
            node_parent_q <= nd.parent;
            cnt_q     <= nd.cnt;
            sord_q    <= nd.sord;
            if (dec_err != rt_pkg::StatusOk) begin
              status_q <= dec_err;
              state_q  <= SDrain;
            end else begin
              state_q <= SBox;
            end
          end
        end

        SBox: if (box_done_i) begin
          c_box_q <= c_box_q + 32'(cnt_q);
          hit_q   <= box_hit_i;
          for (int k = 0; k < 4; k++) tnear_q[k] <= box_tnear_i[32*k +: 32];
          if (scheme_q == rt_pkg::TravParentBacktrack) begin
            if (up_q) begin
              state_q <= SPbUpFind;
            end else begin
              next_q  <= '0;
              state_q <= SPbScan;
            end
          end else begin
            state_q <= SDecide;
          end
        end

        SDecide: begin
          if (!dec_found) begin
            pop_level_q <= 8'(level_q) - 8'sd1;
            state_q     <= SPop;
          end else begin
            q_q      <= dec_q;
            lastp_q  <= dec_lastp;
            push_p_q <= cnt_q - 3'd1;
            cref_q   <= node_ref_q[ord[dec_q[1:0]]];
            state_q  <= pushes ? SPush : SChild;
          end
        end

        SPush: begin
          if (push_p_q <= q_q) begin
            state_q <= SChild;
          end else if (!hp[push_p_q[1:0]]) begin
            push_p_q <= push_p_q - 3'd1;
          end else if (scheme_q == rt_pkg::TravFullStack) begin
            if (push_full) begin
              status_q <= rt_pkg::StatusStack;
              state_q  <= SDrain;
            end else if (push_spill) begin
              state_q <= SSpillReq;
            end else begin
              c_push_q <= c_push_q + FullEntryBytes;
              if (32'(depth_q) + 32'd1 > c_maxd_q) c_maxd_q <= 32'(depth_q) + 32'd1;
              push_p_q <= push_p_q - 3'd1;
            end
          end else begin
            // short stack: the oldest entry is lost when all k are in use
            if (32'(used_q) < short_k) begin
              if (32'(used_q) + 32'd1 > c_maxd_q) c_maxd_q <= 32'(used_q) + 32'd1;
            end
            c_push_q <= c_push_q + ShortEntryBytes;
            push_p_q <= push_p_q - 3'd1;
          end
        end

        SSpillReq: if (mem_gnt_i) state_q <= SSpillWait;

        SSpillWait: if (mem_rsp_i) begin
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= SDrain;
          end else begin
            c_spill_q <= c_spill_q + FullEntryBytes;
            state_q   <= SPush;
          end
        end

        SChild: begin
          if (cref_q[31]) begin
            pop_level_q <= 8'(level_q);
            state_q     <= SLeaf;
          end else begin
            idx_q   <= {1'b0, cref_q[30:0]};
            level_q <= level_q + 7'd1;
            up_q    <= 1'b0;
            state_q <= SNodeReq;
          end
        end

        SPop: begin
          if (scheme_q == rt_pkg::TravFullStack) begin
            if (depth_q == '0) begin
              state_q <= SDone;
            end else if (used_q == '0) begin
              state_q <= SFillReq;
            end else begin
              c_pop_q  <= c_pop_q + FullEntryBytes;
              if (f_le(stk_top.tnear, tmax_s_q)) begin
                cref_q  <= stk_top.cref;
                state_q <= SChild;
              end
            end
          end else if (used_q != '0) begin
            c_pop_q <= c_pop_q + ShortEntryBytes;
            pop_level_q <= 8'(stk_top.level);
            if (f_le(stk_top.tnear, tmax_s_q)) begin
              // enter the child at level el + 1
              cref_q  <= stk_top.cref;
              level_q <= 7'(stk_top.level);
              state_q <= SChild;
            end
          end else if (!tr_found) begin
            state_q <= SDone;
          end else begin
            c_restarts_q <= c_restarts_q + 32'd1;
            idx_q   <= '0;
            level_q <= '0;
            state_q <= SNodeReq;
          end
        end

        SFillReq: if (mem_gnt_i) state_q <= SFillWait;

        SFillWait: if (mem_rsp_i) begin
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= SDrain;
          end else begin
            c_fill_q <= c_fill_q + FullEntryBytes;
            c_pop_q  <= c_pop_q + FullEntryBytes;
            if (f_le(mem_data_i[63:32], tmax_s_q)) begin
              cref_q  <= mem_data_i[31:0];
              state_q <= SChild;
            end else begin
              state_q <= SPop;
            end
          end
        end

        SLeaf: begin
          if (visits_left_q == '0) begin
            status_q <= rt_pkg::StatusVisits;
            state_q  <= SDrain;
          end else begin
            visits_left_q <= visits_left_q - 32'd1;
            c_leaves_q <= c_leaves_q + 32'd1;
            lf_first_q <= {5'b0, cref_q[30:4]};
            lf_cnt_q   <= {1'b0, cref_q[3:0]} + 5'd1;
            lf_i_q     <= '0;
            lf_rcv_q   <= '0;
            lf_found_q <= 1'b0;
            lf_prim_q  <= best_prim_q;
            lf_t_q     <= tmax_q;
            lf_u_q     <= best_u_q;
            lf_v_q     <= best_v_q;
            state_q    <= STriReq;
          end
        end

        STriReq: if (mem_gnt_i) state_q <= STriWait;

        STriWait: if (mem_rsp_i) begin
          if (mem_err_i) begin
            status_q <= rt_pkg::StatusMem;
            state_q  <= SDrain;
          end else begin
            tri_vert_q <= mem_data_i[287:0];
            tri_prim_q <= mem_data_i[319:288];
            state_q    <= STriIssue;
          end
        end

        STriIssue: if (tri_gnt_i) begin
          c_tri_q <= c_tri_q + 32'd1;
          lf_i_q  <= lf_i_q + 5'd1;
          state_q <= (lf_i_q + 5'd1 == lf_cnt_q) ? STriDrain : STriReq;
        end

        STriDrain: if (lf_rcv_q == lf_cnt_q) state_q <= SLeafEnd;

        SLeafEnd: begin
          if (lf_found_q) begin
            best_hit_q  <= 1'b1;
            best_prim_q <= lf_prim_q;
            best_u_q    <= lf_u_q;
            best_v_q    <= lf_v_q;
            tmax_q      <= lf_t_q;
            state_q     <= STmax;
          end else begin
            state_q <= (scheme_q == rt_pkg::TravParentBacktrack) ? SPbScan : SPop;
          end
        end

        STmax: if (mul_valid) begin
          tmax_s_q <= mul_res;
          if (cfg_any_hit_i) state_q <= SDone;
          else state_q <= (scheme_q == rt_pkg::TravParentBacktrack) ? SPbScan : SPop;
        end

        SPbScan: begin
          if (scan_found) begin
            logic [31:0] r;
            r = node_ref_q[ord[scan_p[1:0]]];
            next_q <= scan_p + 3'd1;
            if (r[31]) begin
              cref_q  <= r;
              state_q <= SLeaf;
            end else if (level_q + 7'd1 >= 7'(MaxDepth)) begin
              status_q <= rt_pkg::StatusDepth;
              state_q  <= SDrain;
            end else begin
              idx_q   <= {1'b0, r[30:0]};
              level_q <= level_q + 7'd1;
              up_q    <= 1'b0;
              state_q <= SNodeReq;
            end
          end else begin
            state_q <= SPbUp;
          end
        end

        SPbUp: begin
          logic [31:0] par;
          par = node_parent_q;
          if (par == NoParent) begin
            if (level_q == '0 && idx_q == '0) begin
              state_q <= SDone;
            end else begin
              status_q <= rt_pkg::StatusParent;
              state_q  <= SDrain;
            end
          end else if (level_q == '0) begin
            status_q <= rt_pkg::StatusParent;
            state_q  <= SDrain;
          end else if (par >= cfg_node_count_i) begin
            status_q <= rt_pkg::StatusNodeIndex;
            state_q  <= SDrain;
          end else begin
            from_q  <= idx_q;
            idx_q   <= par;
            level_q <= level_q - 7'd1;
            up_q    <= 1'b1;
            state_q <= SNodeReq;
          end
        end

        SPbUpFind: begin
          if (!up_found) begin
            status_q <= rt_pkg::StatusParent;
            state_q  <= SDrain;
          end else begin
            next_q  <= up_q_pos + 3'd1;
            state_q <= SPbScan;
          end
        end

        SDrain: if (tri_inflight_q == '0) begin
          best_hit_q  <= 1'b0;
          best_prim_q <= 32'hffff_ffff;
          best_u_q    <= '0;
          best_v_q    <= '0;
          tmax_q      <= tmax0_q;
          state_q     <= SDone;
        end

        SDone: if (done_ack_i) state_q <= SIdle;

        default: state_q <= SIdle;
      endcase
    end
  end
  /* verilator tracing_on */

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
                   state_q != SIdle && state_q != SInit && scheme_q == rt_pkg::TravFullStack |->
                   32'(used_q) <= 32'(cfg_stack_onchip_i) && 32'(depth_q) <= 32'(cfg_stack_capacity_i) &&
                   32'(depth_q) == 32'(used_q) + 32'(sp_q))
    else $error("rt_trav_slot: full stack of %0d entries (%0d on chip), launch allows %0d (%0d)",
                depth_q, used_q, cfg_stack_capacity_i, cfg_stack_onchip_i);
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   state_q != SIdle && state_q != SInit && scheme_q == rt_pkg::TravShortStack |->
                   32'(used_q) <= short_k)
    else $error("rt_trav_slot: short stack of %0d entries, k = %0d", used_q, short_k);
  // a slot waiting for its node's boxes is woken only then
  assert property (@(posedge clk_i) disable iff (!rst_ni) box_done_i |-> state_q == SBox)
    else $error("rt_trav_slot: box results in state %0d", state_q);
`endif
endmodule
