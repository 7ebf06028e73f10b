// rt_step_sched: the step scheduler of the slot array. Each cycle it decides
// which slots may issue (hold_o low) from the kind of step each slot is at,
// and which idle slots may take a new ray (take_o), by the launch's policy:
//   SchedMimd     every slot runs on its own (hold_o stays low) and any idle
//                 slot takes the next ray;
//   SchedStencil  the slots form groups, each of which runs one step kind at
//                 a time, chosen by cfg_rule_i among the tags of its slots,
//                 and only the slots whose tag matches run:
//                   cfg_group_all_i    one group of every slot: the stencil
//                                      multipass (Purcell et al. 2002);
//                   else               groups of 2^cfg_group_log2_i slots
//                                      (4 .. 32, dividing NumSlots): simd:W,
//                                      lanes in lockstep (Aila, Laine 2009).
// docs/execution-schemes.md describes both.
//
// A pass of a group: between passes every slot of the group that holds a ray
// is at the start of a step, and its tag (step_kind_i) is that step's kind.
// The scheduler tallies the tags, takes the kind the rule picks and enables
// exactly the slots with that tag (en_q); the others hold.
//   RuleMajority  the kind most slots wait for; the lower kind on a tie;
//   RuleLeafLast  (while-while) a leaf only when every slot with a ray waits
//                 for one; else RuleMajority over the other kinds.
// An enabled slot runs one step: it stops at the start of its next step
// (fresh again after it has begun, tick_i telling the cycles in which its
// state took an edge) or when its ray ends. The pass ends when no enabled
// slot runs; the group's next tally comes cfg_pass_switch_i cycles later.
//
// Refill (cfg_refill_i):
//   RefillLane   an idle slot takes the next ray at any time (the stencil,
//                simd+persistent);
//   RefillGroup  (simd) a group takes rays only when none of its slots holds
//                one: the batch of W consecutive rays of the launch (the ray
//                port's last flag ends it early; a hole takes no slot), into
//                its slots in order, and starts its first pass when every
//                ray of the batch has reached its slot (no slot pending).
//                Each group's passes then depend only on its batch.
//
// Statistics, summed over the groups since stat_clear_i: per step kind k the
// passes (at 32 k), the slots they enabled (32 (4 + k)) and the slots that
// held a ray when they started (32 (8 + k)); and the slots of the passes'
// groups that held no ray when they started, while the launch still had rays
// not yet handed to the slots (work_left_i, at 32 x 12) or when it had none
// (at 32 x 13).
module rt_step_sched #(
  parameter int unsigned NumSlots = 4,
  // the most groups: of 4 slots (simd:4), or of 1 in an array of fewer
  localparam int unsigned MaxGroups = (NumSlots >= 4) ? (NumSlots + 3) / 4 : NumSlots,
  localparam int unsigned GW   = (MaxGroups > 1) ? $clog2(MaxGroups) : 1,
  localparam int unsigned CntW = $clog2(NumSlots + 1),
  localparam int unsigned TW   = $clog2(MaxGroups * rt_pkg::StepKinds)   // a tally's index
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  rt_pkg::sched_policy_e cfg_policy_i,
  input  logic                cfg_group_all_i,     // one group of every slot (the stencil)
  input  logic [2:0]          cfg_group_log2_i,    // else groups of 2^this slots
  input  rt_pkg::sched_rule_e cfg_rule_i,
  input  rt_pkg::sched_refill_e cfg_refill_i,
  input  logic [7:0]          cfg_pass_switch_i,   // cycles between two passes

  input  logic [NumSlots-1:0] step_valid_i,        // the slot holds a ray and is not ending it
  input  logic [2*NumSlots-1:0] step_kind_i,       // slot s's rt_pkg::step_kind_e at 2 s
  input  logic [NumSlots-1:0] step_fresh_i,        // at the start of its step
  input  logic [NumSlots-1:0] tick_i,              // its state machine takes an edge
  output logic [NumSlots-1:0] hold_o,              // keep the slot's state

  // the ray port
  input  logic [NumSlots-1:0] free_i,              // idle, no ray promised
  input  logic [NumSlots-1:0] pending_i,           // a ray promised, not yet at its first step
  input  logic                ray_take_i,          // a ray (or a hole) is taken this cycle
  input  logic                ray_last_i,          // ... the last of its batch
  output logic [NumSlots-1:0] take_o,              // the slots that may take the next ray
  output logic                hole_ok_o,           // a hole may be taken (RefillGroup: a batch is open)
  input  logic                work_left_i,         // the launch has rays the slots have not taken

  input  logic                stat_clear_i,
  output logic [447:0]        stat_stencil_o
);
  localparam int unsigned K = rt_pkg::StepKinds;
  localparam int unsigned R = NumSlots;

  logic grouped, by_group, leaf_last;
  assign grouped   = (cfg_policy_i == rt_pkg::SchedStencil);
  assign by_group  = grouped && cfg_refill_i == rt_pkg::RefillGroup;
  assign leaf_last = (cfg_rule_i == rt_pkg::RuleLeafLast);

  // slot s is in group gid[s]; a group has gsize slots
  logic [GW-1:0]   gid [R];
  logic [CntW-1:0] gsize;
  for (genvar s = 0; s < R; s++) begin : g_gid
    assign gid[s] = cfg_group_all_i ? '0 : GW'(s >> cfg_group_log2_i);
  end
  assign gsize = cfg_group_all_i ? CntW'(R) : CntW'(1 << cfg_group_log2_i);

  logic [1:0] kind [R];
  for (genvar s = 0; s < R; s++) begin : g_kind
    assign kind[s] = step_kind_i[2*s +: 2];
  end

  // ---- per group: the tally of its slots' tags and the pick ----
  logic [CntW-1:0] tally [MaxGroups*K];   // group g's count of kind k at {g, k}
  logic [CntW-1:0] occupied [MaxGroups];
  logic [1:0]      pick [MaxGroups];
  logic [MaxGroups-1:0] g_pending, g_empty;   // a promised ray not yet there; no ray and none promised
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    for (int g = 0; g < MaxGroups; g++) begin
      for (int k = 0; k < K; k++) tally[K*g + k] = '0;
      occupied[g] = '0;
      pick[g]     = 2'd0;
    end
    g_pending = '0;
    g_empty   = '0;
    if (grouped) begin
      for (int g = 0; g < MaxGroups; g++) g_empty[g] = 1'b1;
      for (int s = 0; s < R; s++) begin
        if (step_valid_i[s]) begin
          tally[TW'({gid[s], kind[s]})] = tally[TW'({gid[s], kind[s]})] + 1'b1;
          occupied[gid[s]] = occupied[gid[s]] + 1'b1;
        end
        if (pending_i[s]) g_pending[gid[s]] = 1'b1;
        if (!free_i[s]) g_empty[gid[s]] = 1'b0;
      end
      for (int g = 0; g < MaxGroups; g++) begin
        if (leaf_last && tally[K*g + 32'(rt_pkg::StepLeaf)] == occupied[g]) begin
          pick[g] = rt_pkg::StepLeaf;
        end else begin
          for (int k = 1; k < K; k++) begin
            if (!(leaf_last && 2'(k) == rt_pkg::StepLeaf) && tally[K*g + k] > tally[K*g + 32'(pick[g])])
              pick[g] = 2'(k);
          end
        end
      end
    end
  end
  /* verilator tracing_on */

  // ---- group refill: the group the open batch fills ----
  logic          filling_q;   // a batch is open
  logic [GW-1:0] fill_q;      // its group
  logic          have_empty;
  logic [GW-1:0] first_empty, fill_g;
  /* verilator tracing_off */
  always_comb begin
    have_empty  = 1'b0;
    first_empty = '0;
    for (int g = MaxGroups - 1; g >= 0; g--) begin
      // only the whole groups the slots form
      if (g_empty[g] && (cfg_group_all_i ? g == 0 : ((g + 1) << cfg_group_log2_i) <= R)) begin
        have_empty  = 1'b1;
        first_empty = GW'(g);
      end
    end
  end
  /* verilator tracing_on */
  assign fill_g    = filling_q ? fill_q : first_empty;
  assign hole_ok_o = !by_group || filling_q || have_empty;
  for (genvar s = 0; s < R; s++) begin : g_take
    assign take_o[s] = free_i[s] && (!by_group || ((filling_q || have_empty) && gid[s] == fill_g));
  end
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      filling_q <= 1'b0;
      fill_q    <= '0;
    end else if (!by_group) begin
      filling_q <= 1'b0;
    end else if (ray_take_i) begin
      filling_q <= !ray_last_i;
      fill_q    <= fill_g;
    end
  end

  // ---- passes ----
  logic [MaxGroups-1:0] run_q;      // the group's pass is running
  logic [7:0]           wait_q [MaxGroups];
  logic [R-1:0]         en_q, begun_q;
  logic [MaxGroups-1:0] pass_start, g_running;
  logic [R-1:0]         run;        // the enabled slots that have not yet reached their next step
  for (genvar s = 0; s < R; s++) begin : g_run
    assign run[s] = run_q[gid[s]] && en_q[s] && step_valid_i[s] && !(begun_q[s] && step_fresh_i[s]);
  end
  /* verilator tracing_off */
  always_comb begin
    g_running = '0;
    for (int s = 0; s < R; s++) begin
      if (run[s]) g_running[gid[s]] = 1'b1;
    end
    for (int g = 0; g < MaxGroups; g++) begin
      // a group with a batch still arriving waits for it (RefillGroup)
      pass_start[g] = grouped && !run_q[g] && wait_q[g] == '0 && occupied[g] != '0 &&
                      !(by_group && (g_pending[g] || (filling_q && fill_q == GW'(g))));
    end
  end
  /* verilator tracing_on */

  /* verilator tracing_off */
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      run_q   <= '0;
      en_q    <= '0;
      begun_q <= '0;
      for (int g = 0; g < MaxGroups; g++) wait_q[g] <= '0;
    end else begin
      for (int g = 0; g < MaxGroups; g++) begin
        if (run_q[g]) begin
          if (!g_running[g]) begin
            run_q[g]  <= 1'b0;
            wait_q[g] <= cfg_pass_switch_i;
          end
        end else if (wait_q[g] != '0) begin
          wait_q[g] <= wait_q[g] - 8'd1;
        end else if (pass_start[g]) begin
          run_q[g] <= 1'b1;
        end
      end
      for (int s = 0; s < R; s++) begin
        if (pass_start[gid[s]]) begin
          begun_q[s] <= 1'b0;
          en_q[s]    <= step_valid_i[s] && kind[s] == pick[gid[s]];
        end else if (run_q[gid[s]]) begin
          begun_q[s] <= begun_q[s] | (run[s] & tick_i[s]);
        end
      end
    end
  end
  /* verilator tracing_on */

  assign hold_o = {R{grouped}} & step_valid_i & ~run;

  // ---- statistics ----
  logic [31:0] st_pass_q [K];
  logic [31:0] st_en_q [K];
  logic [31:0] st_occ_q [K];
  logic [31:0] st_empty_q [2];   // empty slots of started passes: rays left, none left
  // what the passes starting in this cycle add, per kind
  logic [31:0] add_pass [K];
  logic [31:0] add_en [K];
  logic [31:0] add_occ [K];
  logic [31:0] add_empty;
  /* verilator tracing_off */
  always_comb begin
    for (int k = 0; k < K; k++) begin
      add_pass[k] = '0;
      add_en[k]   = '0;
      add_occ[k]  = '0;
    end
    add_empty = '0;
    for (int g = 0; g < MaxGroups; g++) begin
      if (pass_start[g]) begin
        add_pass[pick[g]] = add_pass[pick[g]] + 32'd1;
        add_en[pick[g]]   = add_en[pick[g]] + 32'(tally[K*g + 32'(pick[g])]);
        add_occ[pick[g]]  = add_occ[pick[g]] + 32'(occupied[g]);
        add_empty         = add_empty + 32'(gsize) - 32'(occupied[g]);
      end
    end
  end
  /* verilator tracing_on */
  /* verilator tracing_off */
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      for (int k = 0; k < K; k++) begin
        st_pass_q[k] <= '0;
        st_en_q[k]   <= '0;
        st_occ_q[k]  <= '0;
      end
      st_empty_q[0] <= '0;
      st_empty_q[1] <= '0;
    end else if (stat_clear_i) begin
      for (int k = 0; k < K; k++) begin
        st_pass_q[k] <= '0;
        st_en_q[k]   <= '0;
        st_occ_q[k]  <= '0;
      end
      st_empty_q[0] <= '0;
      st_empty_q[1] <= '0;
    end else begin
      for (int k = 0; k < K; k++) begin
        st_pass_q[k] <= st_pass_q[k] + add_pass[k];
        st_en_q[k]   <= st_en_q[k] + add_en[k];
        st_occ_q[k]  <= st_occ_q[k] + add_occ[k];
      end
      if (work_left_i) st_empty_q[0] <= st_empty_q[0] + add_empty;
      else             st_empty_q[1] <= st_empty_q[1] + add_empty;
    end
  end
  /* verilator tracing_on */
`ifdef RT_ASSERTIONS
  // Only a grouped policy holds slots, and only slots that hold a ray.
  assert property (@(posedge clk_i) disable iff (!rst_ni) !grouped |-> hold_o == '0)
    else $error("rt_step_sched: slots %0h held under mimd", hold_o);
  assert property (@(posedge clk_i) disable iff (!rst_ni) (hold_o & ~step_valid_i) == '0)
    else $error("rt_step_sched: slots %0h held without a step", hold_o & ~step_valid_i);
  // A batch fills one group: no ray goes to a slot outside it.
  assert property (@(posedge clk_i) disable iff (!rst_ni) (take_o & ~free_i) == '0)
    else $error("rt_step_sched: slots %0h may take a ray but are not free", take_o & ~free_i);
`endif

  for (genvar k = 0; k < K; k++) begin : g_stat
    assign stat_stencil_o[32*k +: 32]     = st_pass_q[k];
    assign stat_stencil_o[32*(4+k) +: 32] = st_en_q[k];
    assign stat_stencil_o[32*(8+k) +: 32] = st_occ_q[k];
  end
  assign stat_stencil_o[32*12 +: 32] = st_empty_q[0];
  assign stat_stencil_o[32*13 +: 32] = st_empty_q[1];
endmodule
