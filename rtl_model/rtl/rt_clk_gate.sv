// rt_clk_gate: integrated clock gate. The enable is taken through a latch
// that is open while the clock is low, so a change of en_i during the high
// phase cannot cut a pulse short or make a glitch; clk_o pulses in the
// cycles whose enable was high before the rising edge. In synthesis this is
// the library's ICG cell. Enabled = 0 makes it a wire (no gating).
module rt_clk_gate #(
  parameter bit Enabled = 1'b1
) (
  input  logic clk_i,
  input  logic en_i,
  output logic clk_o
);
  if (Enabled) begin : g_gate
    logic en_q;
    always_latch begin
      if (!clk_i) en_q = en_i;
    end
    assign clk_o = clk_i & en_q;
  end else begin : g_wire
    assign clk_o = clk_i;
    logic unused;
    assign unused = en_i;
  end
endmodule
