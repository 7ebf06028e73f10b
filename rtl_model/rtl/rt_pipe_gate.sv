// rt_pipe_gate: the gated clock of a pipelined unit that is idle in many
// cycles. clk_o runs while an operation is in the unit: from the cycle it
// enters (valid_i) to the edge after its result, which clears the unit's
// valid_o, and in every cycle of reset (the unit's valid tracker and ring
// pointers need those edges). in_flight[k] marks an operation that entered k
// cycles ago, for every cycle of the unit's Latency (rt_valid_pipe). Enabled
// = 0 makes clk_o the input clock.
module rt_pipe_gate #(
  parameter int unsigned Latency = 2,
  parameter bit          Enabled = 1'b1
) (
  input  logic clk_i,
  input  logic rst_ni,
  input  logic valid_i,
  output logic clk_o
);
  logic [Latency:0] in_flight;
  rt_valid_pipe #(.Latency (Latency)) u_in_flight (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (in_flight)
  );
  rt_clk_gate #(.Enabled (Enabled)) u_gate (
    .clk_i (clk_i), .en_i ((|in_flight) || !rst_ni), .clk_o (clk_o)
  );
endmodule
