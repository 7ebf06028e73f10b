// rt_rr_arb: round-robin arbiter with Grants grants per cycle (one per
// shared unit). Grant g goes to the g-th requester at or after the priority
// pointer; the pointer moves past the last winner when advance_i says the
// grants were used, so every requester is served within N / Grants rounds.
// A requester gets at most one grant in a cycle.
module rt_rr_arb #(
  parameter int unsigned N      = 4,
  parameter int unsigned Grants = 1,     // 1 .. N
  localparam int unsigned IdxW = (N > 1) ? $clog2(N) : 1
) (
  input  logic                   clk_i,
  input  logic                   rst_ni,
  input  logic [N-1:0]           req_i,
  input  logic                   advance_i,
  output logic [Grants-1:0]      valid_o,   // grant g is given
  output logic [Grants*IdxW-1:0] idx_o     // its requester at IdxW g (0 when not given)
);
  logic [IdxW-1:0] ptr_q, ptr_d;

  // Rotate the requests so that the pointer's requester is bit 0; for each
  // grant find the lowest requester left in the rotated vector by halving
  // (log2 N steps of selects, no loop over the requesters), take it out and
  // rotate its index back.
  localparam int unsigned P = 1 << IdxW;   // N rounded up to a power of two
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    logic [P-1:0]    left, v;
    logic [IdxW-1:0] first;
    left  = P'(N'({req_i, req_i} >> ptr_q));
    ptr_d = ptr_q;
    for (int unsigned g = 0; g < Grants; g++) begin
      v     = left;
      first = '0;
      for (int unsigned b = IdxW; b > 0; b--) begin
        // no requester in the lower half of what is left: look at the upper
        first[b-1] = (v & ((P'(1) << (1 << (b - 1))) - P'(1))) == '0;
        v          = first[b-1] ? v >> (1 << (b - 1)) : v;
      end
      valid_o[g] = left != '0;
      // (index 0 while nothing is granted)
      idx_o[IdxW*g +: IdxW] = !valid_o[g] ? '0 :
                              (32'(ptr_q) + 32'(first) >= N) ? IdxW'(32'(ptr_q) + 32'(first) - N)
                                                             : ptr_q + first;
      if (valid_o[g]) begin
        left[first] = 1'b0;
        ptr_d = IdxW'((32'(idx_o[IdxW*g +: IdxW]) + 1) % N);
      end
    end
  end
  /* verilator tracing_on */

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      ptr_q <= '0;
    end else if (advance_i) begin
      ptr_q <= ptr_d;
    end
  end

`ifdef RT_ASSERTIONS
  // Every grant goes to a requester, grants come in order (grant g only
  // after grant g - 1) and no requester gets two.
  for (genvar g = 0; g < Grants; g++) begin : g_assert
    assert property (@(posedge clk_i) disable iff (!rst_ni)
                     valid_o[g] |-> 32'(idx_o[IdxW*g +: IdxW]) < N && req_i[idx_o[IdxW*g +: IdxW]])
      else $error("rt_rr_arb: grant %0d to %0d, which does not request", g, idx_o[IdxW*g +: IdxW]);
    for (genvar h = 0; h < g; h++) begin : g_pair
      assert property (@(posedge clk_i) disable iff (!rst_ni)
                       valid_o[g] |-> valid_o[h] && idx_o[IdxW*h +: IdxW] != idx_o[IdxW*g +: IdxW])
        else $error("rt_rr_arb: grants %0d and %0d to one requester, or out of order", h, g);
    end
  end
`endif
endmodule
