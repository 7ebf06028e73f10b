// rt_trav_trail: the restart trail of one ray or packet (Laine 2010;
// docs/traversal.md, RESTART_TRAIL and SHORT_STACK): per BVH level the
// position of the child taken there (0..3) and whether it was the last
// child that needed a visit. Used by the ray slot (rt_trav_slot) and the
// packet slot (rt_trav_packet) under the short stack and the restart trail.
//
// One operation a cycle, taken at the clock edge unless hold_i (the step
// scheduler holds the slot):
//   clear_i    empty the trail (a new ray or packet)
//   decide_i   a node's child at position pos_i was taken at level level_i;
//              last_i: it was the last one that needed a visit; unless
//              keep_i (it is the child the trail already held there) the
//              deeper levels are cleared: a new path starts below it
//   restore_i  a short-stack entry popped puts its level's position back
//              (level_i, pos_i, last_i), the deeper levels cleared
//   restart_i  the position at the level the search found moves on
//              by one, the deeper levels cleared; traversal restarts at
//              the root
// Read ports: the position at rd_level_i (where a node's scan starts), and
// the restart search: the deepest level at or above pop_level_i (a signed
// level; negative: none) whose child was not the last. The search runs
// only while search_i (its comb logic is skipped otherwise).
module rt_trav_trail #(
  parameter int unsigned MaxDepth = 64,      // RT_BVH_MAX_DEPTH
  localparam int unsigned LW = $clog2(MaxDepth)
) (
  input  logic              clk_i,
  input  logic              hold_i,
  input  logic              clear_i,
  input  logic              decide_i,
  input  logic              restore_i,
  input  logic              restart_i,
  input  logic [LW-1:0]     level_i,
  input  logic [1:0]        pos_i,
  input  logic              last_i,
  input  logic              keep_i,
  input  logic [LW-1:0]     rd_level_i,
  output logic [1:0]        rd_pos_o,
  input  logic              search_i,
  input  logic signed [7:0] pop_level_i,
  output logic              found_o
);
  logic [LW-1:0] found_level;   // the restart search's level

  // position (2 bits: pos1_q, pos0_q) and last flag per level, one bit per
  // level in each vector, so that a whole trail is cleared in one step and
  // no vector is wider than 64 bits
  logic [MaxDepth-1:0] pos1_q, pos0_q, last_q;

  // levels 0 .. l kept, the deeper ones cleared
  function automatic logic [MaxDepth-1:0] keep_upto(input logic [LW-1:0] l);
    keep_upto = ~({MaxDepth{1'b1}} << (32'(l) + 1));
  endfunction

  // the level written, its new position and last flag, the deeper levels kept
  logic          wr;
  logic [LW-1:0] wr_level;
  logic [1:0]    wr_pos;
  logic          wr_last, wr_keep;
  assign wr       = decide_i || restore_i || restart_i;
  assign wr_level = restart_i ? found_level : level_i;
  assign wr_pos   = restart_i ? {pos1_q[found_level], pos0_q[found_level]} + 2'd1 : pos_i;
  assign wr_last  = !restart_i && last_i;
  assign wr_keep  = decide_i && keep_i;

  always_ff @(posedge clk_i) begin
    if (hold_i) begin
      // the slot keeps its state
    end else if (clear_i) begin
      pos1_q <= '0;
      pos0_q <= '0;
      last_q <= '0;
    end else if (wr) begin
      if (!wr_keep) begin
        pos1_q <= pos1_q & keep_upto(wr_level);
        pos0_q <= pos0_q & keep_upto(wr_level);
        last_q <= last_q & keep_upto(wr_level);
      end
      pos1_q[wr_level] <= wr_pos[1];
      pos0_q[wr_level] <= wr_pos[0];
      last_q[wr_level] <= wr_last;
    end
  end

  assign rd_pos_o = {pos1_q[rd_level_i], pos0_q[rd_level_i]};

  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    found_o       = 1'b0;
    found_level = '0;
    if (search_i) begin
      for (int l = 0; l < MaxDepth; l++) begin
        if (8'(l) <= pop_level_i && pop_level_i >= 0 && !last_q[l]) begin
          found_o       = 1'b1;
          found_level = LW'(l);
        end
      end
    end
  end
  /* verilator tracing_on */
endmodule
