// rt_trav_climb: parent backtracking's walk state of one ray
// (docs/traversal.md, PARENT_BACKTRACK): where the scan of the held node
// goes on, and the child it climbed from. Used by the ray slot
// (rt_trav_slot); the packet engine refuses the scheme.
//
// The slot presents the held node in its traversal order: per position the
// child reference (refs_i, position p at 32 p), whether a ray still needs
// the child (live_i: it hit its box within the closest distance) and the
// child count. The block answers, while search_i:
//   scan_found_o, scan_pos_o  the first live position at or after the scan
//                             position (none: climb to the parent)
//   from_found_o              the node holds the child the last climb came
//                             from (after a climb the scan goes on past it)
// One operation a cycle, taken at the clock edge unless hold_i (the step
// scheduler holds the slot):
//   clear_i    a new ray: the root is entered downward, its scan at 0
//   descend_i  a child node is entered: downward, its scan at 0
//   take_i     the scan took scan_pos_o (a leaf): it goes on after it
//   climb_i    the ray climbs from node from_i to its parent
//   resume_i   after a climb: the scan goes on after the child climbed from
// up_o: the held node was entered by a climb.
module rt_trav_climb (
  input  logic         clk_i,
  input  logic         hold_i,
  input  logic         clear_i,
  input  logic         descend_i,
  input  logic         take_i,
  input  logic         climb_i,
  input  logic [31:0]  from_i,
  input  logic         resume_i,
  input  logic         search_i,
  input  logic [2:0]   cnt_i,
  input  logic [3:0]   live_i,
  input  logic [127:0] refs_i,
  output logic         up_o,
  output logic         scan_found_o,
  output logic [1:0]   scan_pos_o,
  output logic         from_found_o
);
  logic [2:0]  next_q;   // the scan's next position
  logic [31:0] from_q;   // the child the last climb came from
  logic        up_q;
  logic [2:0]  from_pos;   // the position of from_q in the held node

  always_ff @(posedge clk_i) begin
    if (hold_i) begin
      // the slot keeps its state
    end else if (clear_i || descend_i) begin
      up_q   <= 1'b0;
      next_q <= '0;
    end else if (take_i) begin
      next_q <= {1'b0, scan_pos_o} + 3'd1;
    end else if (climb_i) begin
      up_q   <= 1'b1;
      from_q <= from_i;
    end else if (resume_i) begin
      next_q <= from_pos + 3'd1;
    end
  end
  assign up_o = up_q;

  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    scan_found_o = 1'b0;
    scan_pos_o   = '0;
    from_found_o = 1'b0;
    from_pos     = '0;
    if (search_i) begin
      for (int p = 3; p >= 0; p--) begin
        if (live_i[p] && 3'(p) >= next_q) begin
          scan_found_o = 1'b1;
          scan_pos_o   = 2'(p);
        end
      end
      for (int p = 0; p < 4; p++) begin
        if (3'(p) < cnt_i && refs_i[32*p +: 32] == from_q) begin
          from_found_o = 1'b1;
          from_pos     = 3'(p);
        end
      end
    end
  end
  /* verilator tracing_on */
endmodule
