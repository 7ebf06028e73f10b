// rt_pipe_gate: the gated clock of a pipelined unit that is idle in many
// cycles. clk_o runs while an operation is in the unit: from the cycle it
// enters (valid_i) to the edge after its result, which clears the unit's
// valid_o, and in every cycle of reset (the unit's valid flip-flops and ring
// pointers need those edges). in_flight_q keeps one bit per cycle of the
// unit's Latency. Enabled = 0 makes clk_o the input clock.
module rt_pipe_gate #(
  parameter int unsigned Latency = 2,
  parameter bit          Enabled = 1'b1
) (
  input  logic clk_i,
  input  logic rst_ni,
  input  logic valid_i,
  output logic clk_o
);
  logic [Latency-1:0] in_flight_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) in_flight_q <= '0;
    else         in_flight_q <= {in_flight_q[Latency-2:0], valid_i};
  end
  rt_clk_gate #(.Enabled (Enabled)) u_gate (
    .clk_i (clk_i), .en_i (valid_i || (|in_flight_q) || !rst_ni), .clk_o (clk_o)
  );
endmodule
