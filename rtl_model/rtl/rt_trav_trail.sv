// rt_trav_trail: the restart trail of one ray or packet (Laine 2010;
// docs/traversal.md, RESTART_TRAIL and SHORT_STACK): per BVH level the
// position of the child taken there (0..3) and whether it was the last
// child that needed a visit. Used by the ray slot (rt_trav_slot) and the
// packet slot (rt_trav_packet) under the short stack and the restart trail.
//
// One write a cycle (wr_i, taken at the clock edge unless hold_i): level wr_level_i takes position wr_pos_i and
// last flag wr_last_i; with wr_keep_i clear, the levels below it (deeper)
// are cleared as well, which is how a new path through the tree starts
// there. clear_i empties the trail for a new ray.
//
// Read ports: the position at rd_level_i (where a node's scan starts), and
// the restart search: the deepest level at or above pop_level_i (a signed
// level; negative: none) whose child was not the last, with its position.
// The search runs only while search_i (its comb logic is skipped otherwise).
module rt_trav_trail #(
  parameter int unsigned MaxDepth = 64,      // RT_BVH_MAX_DEPTH
  localparam int unsigned LW = $clog2(MaxDepth)
) (
  input  logic              clk_i,
  input  logic              hold_i,
  input  logic              clear_i,
  input  logic              wr_i,
  input  logic [LW-1:0]     wr_level_i,
  input  logic [1:0]        wr_pos_i,
  input  logic              wr_last_i,
  input  logic              wr_keep_i,      // keep the deeper levels
  input  logic [LW-1:0]     rd_level_i,
  output logic [1:0]        rd_pos_o,
  input  logic              search_i,
  input  logic signed [7:0] pop_level_i,
  output logic              found_o,
  output logic [LW-1:0]     found_level_o,
  output logic [1:0]        found_pos_o
);
  // position (2 bits: pos1_q, pos0_q) and last flag per level, one bit per
  // level in each vector, so that a whole trail is cleared in one step and
  // no vector is wider than 64 bits
  logic [MaxDepth-1:0] pos1_q, pos0_q, last_q;

  // levels 0 .. l kept, the deeper ones cleared
  function automatic logic [MaxDepth-1:0] keep_upto(input logic [LW-1:0] l);
    keep_upto = ~({MaxDepth{1'b1}} << (32'(l) + 1));
  endfunction

  always_ff @(posedge clk_i) begin
    if (hold_i) begin
      // the slot keeps its state
    end else if (clear_i) begin
      pos1_q <= '0;
      pos0_q <= '0;
      last_q <= '0;
    end else if (wr_i) begin
      if (!wr_keep_i) begin
        pos1_q <= pos1_q & keep_upto(wr_level_i);
        pos0_q <= pos0_q & keep_upto(wr_level_i);
        last_q <= last_q & keep_upto(wr_level_i);
      end
      pos1_q[wr_level_i] <= wr_pos_i[1];
      pos0_q[wr_level_i] <= wr_pos_i[0];
      last_q[wr_level_i] <= wr_last_i;
    end
  end

  assign rd_pos_o = {pos1_q[rd_level_i], pos0_q[rd_level_i]};

  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    found_o       = 1'b0;
    found_level_o = '0;
    if (search_i) begin
      for (int l = 0; l < MaxDepth; l++) begin
        if (8'(l) <= pop_level_i && pop_level_i >= 0 && !last_q[l]) begin
          found_o       = 1'b1;
          found_level_o = LW'(l);
        end
      end
    end
  end
  /* verilator tracing_on */
  assign found_pos_o = {pos1_q[found_level_o], pos0_q[found_level_o]};
endmodule
