// rt_step_sched: the step scheduler of the slot array. Each cycle it decides
// which slots may issue (hold_o low) from the kind of step each slot is at
// and the launch's policy:
//   SchedMimd     every slot runs on its own (hold_o stays low);
//   SchedStencil  stencil multipass (Purcell et al. 2002): the slots form
//                 groups of GroupSize; each group runs one step kind at a
//                 time, chosen by Rule among the tags of its slots, and only
//                 the slots whose tag matches run (the stencil).
// With GroupSize = NumSlots (the default) the whole array is one group, the
// stencil of docs/execution-schemes.md.
//
// A pass of a group: between passes every slot of the group that holds a ray
// is at the start of a step, and its tag (step_kind_i) is that step's kind.
// The scheduler tallies the tags, takes the kind Rule picks and enables
// exactly the slots with that tag (en_q); the others hold. An enabled slot
// runs one step: it stops at the start of its next step (fresh again after it
// has begun, tick_i telling the cycles in which its state took an edge) or
// when its ray ends. The pass ends when no enabled slot runs; the group's
// next tally comes cfg_pass_switch_i cycles later. Rays still enter idle
// slots, and finished rays still leave, at any time.
//
// Statistics, summed over the groups since stat_clear_i: per step kind k the
// passes (at 32 k), the slots they enabled (32 (4 + k)) and the slots that
// held a ray when they started (32 (8 + k)); and the slots of the passes'
// groups that held no ray when they started, while the launch still had rays
// not yet handed to the slots (work_left_i, at 32 x 12) or when it had none
// (at 32 x 13).
module rt_step_sched #(
  parameter int unsigned NumSlots  = 4,
  parameter int unsigned GroupSize = NumSlots,          // divides NumSlots
  parameter rt_pkg::sched_rule_e Rule = rt_pkg::RuleMajority,
  localparam int unsigned Groups = NumSlots / GroupSize,
  localparam int unsigned CntW   = $clog2(GroupSize + 1)
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  rt_pkg::sched_policy_e cfg_policy_i,
  input  logic [7:0]          cfg_pass_switch_i,   // cycles between two passes

  input  logic [NumSlots-1:0] step_valid_i,        // the slot holds a ray and is not ending it
  input  logic [2*NumSlots-1:0] step_kind_i,       // slot s's rt_pkg::step_kind_e at 2 s
  input  logic [NumSlots-1:0] step_fresh_i,        // at the start of its step
  input  logic [NumSlots-1:0] tick_i,              // its state machine takes an edge
  output logic [NumSlots-1:0] hold_o,              // keep the slot's state
  input  logic                work_left_i,         // the launch has rays the slots have not taken

  input  logic                stat_clear_i,
  output logic [447:0]        stat_stencil_o
);
  localparam int unsigned K = rt_pkg::StepKinds;

  logic stencil;
  assign stencil = (cfg_policy_i == rt_pkg::SchedStencil);

  // per group: a pass starts (pass_start), with the kind it picked and the
  // tallies the statistics need
  logic [Groups-1:0] pass_start;
  logic [1:0]        g_pick [Groups];
  logic [CntW-1:0]   g_enabled [Groups];
  logic [CntW-1:0]   g_occupied [Groups];
  logic [NumSlots-1:0] active;

  for (genvar g = 0; g < Groups; g++) begin : g_group
    localparam int unsigned Base = g * GroupSize;
    logic                 run_q;
    logic [7:0]           wait_q;
    logic [GroupSize-1:0] en_q, begun_q, valid, fresh, run;
    logic [CntW-1:0]      tally [K];
    logic [CntW-1:0]      occupied;
    logic [1:0]           pick;   // a step kind
    logic [1:0]           kind [GroupSize];

    assign valid = step_valid_i[Base +: GroupSize];
    for (genvar i = 0; i < GroupSize; i++) begin : g_kind
      assign kind[i] = step_kind_i[2*(Base+i) +: 2];
    end
    assign fresh = step_fresh_i[Base +: GroupSize];
    // the enabled slots that have not yet reached their next step
    assign run   = {GroupSize{run_q}} & en_q & valid & ~(begun_q & fresh);
    assign active[Base +: GroupSize] = run;

    // tracing_off/on around a process: its block-local temporaries stay out
    // of waveforms (docs/platform.md)
    /* verilator tracing_off */
    always_comb begin
      for (int k = 0; k < K; k++) tally[k] = '0;
      occupied = '0;
      for (int i = 0; i < GroupSize; i++) begin
        if (valid[i]) begin
          tally[kind[i]] = tally[kind[i]] + 1'b1;
          occupied = occupied + 1'b1;
        end
      end
      // RuleMajority: the kind most slots wait for, the lower kind on a tie
      pick = 2'd0;
      for (int k = 1; k < K; k++) begin
        if (Rule == rt_pkg::RuleMajority && tally[k] > tally[pick]) pick = 2'(k);
      end
    end
    /* verilator tracing_on */

    assign pass_start[g] = !run_q && wait_q == '0 && stencil && occupied != '0;
    assign g_pick[g]     = pick;
    assign g_enabled[g]  = tally[pick];
    assign g_occupied[g] = occupied;

    /* verilator tracing_off */
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        run_q   <= 1'b0;
        wait_q  <= '0;
        en_q    <= '0;
        begun_q <= '0;
      end else if (run_q) begin
        begun_q <= begun_q | (run & tick_i[Base +: GroupSize]);
        if (run == '0) begin
          run_q  <= 1'b0;
          wait_q <= cfg_pass_switch_i;
        end
      end else if (wait_q != '0) begin
        wait_q <= wait_q - 8'd1;
      end else if (pass_start[g]) begin
        run_q   <= 1'b1;
        begun_q <= '0;
        for (int i = 0; i < GroupSize; i++) en_q[i] <= valid[i] && kind[i] == pick;
      end
    end
    /* verilator tracing_on */
  end

  assign hold_o = {NumSlots{stencil}} & step_valid_i & ~active;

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
    for (int g = 0; g < Groups; g++) begin
      if (pass_start[g]) begin
        add_pass[g_pick[g]] = add_pass[g_pick[g]] + 32'd1;
        add_en[g_pick[g]]   = add_en[g_pick[g]] + 32'(g_enabled[g]);
        add_occ[g_pick[g]]  = add_occ[g_pick[g]] + 32'(g_occupied[g]);
        add_empty           = add_empty + 32'(GroupSize) - 32'(g_occupied[g]);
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
  // Only the stencil holds slots, and only slots that hold a ray.
  assert property (@(posedge clk_i) disable iff (!rst_ni) !stencil |-> hold_o == '0)
    else $error("rt_step_sched: slots %0h held under mimd", hold_o);
  assert property (@(posedge clk_i) disable iff (!rst_ni) (hold_o & ~step_valid_i) == '0)
    else $error("rt_step_sched: slots %0h held without a step", hold_o & ~step_valid_i);
`endif

  for (genvar k = 0; k < K; k++) begin : g_stat
    assign stat_stencil_o[32*k +: 32]     = st_pass_q[k];
    assign stat_stencil_o[32*(4+k) +: 32] = st_en_q[k];
    assign stat_stencil_o[32*(8+k) +: 32] = st_occ_q[k];
  end
  assign stat_stencil_o[32*12 +: 32] = st_empty_q[0];
  assign stat_stencil_o[32*13 +: 32] = st_empty_q[1];
endmodule
