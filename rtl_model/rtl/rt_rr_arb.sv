// rt_rr_arb: round-robin arbiter. Grants the first requester at or after the
// priority pointer; the pointer moves past the winner when advance_i says the
// grant was used, so every requester is served within N grants.
module rt_rr_arb #(
  parameter int unsigned N = 4,
  localparam int unsigned IdxW = (N > 1) ? $clog2(N) : 1
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic [N-1:0]    req_i,
  input  logic            advance_i,
  output logic            valid_o,
  output logic [IdxW-1:0] idx_o
);
  logic [IdxW-1:0] ptr_q;

  // Rotate the requests so that the pointer's requester is bit 0, find the
  // lowest requester of the rotated vector by halving (log2 N steps of
  // selects, no loop over the requesters), and rotate its index back.
  localparam int unsigned P = 1 << IdxW;   // N rounded up to a power of two
  logic [P-1:0]    rot;
  logic [IdxW-1:0] first;
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    logic [P-1:0] v;
    rot   = P'(N'({req_i, req_i} >> ptr_q));
    v     = rot;
    first = '0;
    for (int unsigned b = IdxW; b > 0; b--) begin
      // no requester in the lower half of what is left: look at the upper
      first[b-1] = (v & ((P'(1) << (1 << (b - 1))) - P'(1))) == '0;
      v          = first[b-1] ? v >> (1 << (b - 1)) : v;
    end
    valid_o = |req_i;
    // (index 0 while nothing is requested)
    idx_o   = !valid_o ? '0 : (32'(ptr_q) + 32'(first) >= N) ? IdxW'(32'(ptr_q) + 32'(first) - N)
                                                               : ptr_q + first;
  end
  /* verilator tracing_on */

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      ptr_q <= '0;
    end else if (advance_i && valid_o) begin
      ptr_q <= IdxW'((32'(idx_o) + 1) % N);
    end
  end
endmodule
