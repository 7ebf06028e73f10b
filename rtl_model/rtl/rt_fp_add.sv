// rt_fp_add: binary32 a + b (sub_i = 0) or a - b (sub_i = 1).
// Latency rt_pkg::FpAddLatency (3) cycles, one operation per cycle, each
// stage computing only for a valid one; ExtValid: the stages' valid bits in
// valid_i (rt_fp_addcore).
module rt_fp_add #(
  parameter bit ExtValid = 1'b0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [(ExtValid ? rt_pkg::FpAddLatency : 0):0] valid_i,
  input  logic        sub_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  // Operands unpacked: class (denormals read as zero), sign, biased
  // exponent, significand with the hidden one.
  rt_fp_addcore #(
    .SigW     (24),
    .ExtValid (ExtValid)
  ) u_core (
    .clk_i    (clk_i),
    .rst_ni   (rst_ni),
    .valid_i  (valid_i),
    .a_cls_i  (rt_pkg::fp_class(a_i[30:0])),
    .a_sign_i (a_i[31]),
    .a_exp_i  ({4'd0, a_i[30:23]}),
    .a_sig_i  ({1'b1, a_i[22:0]}),
    .b_cls_i  (rt_pkg::fp_class(b_i[30:0])),
    .b_sign_i (b_i[31] ^ sub_i),
    .b_exp_i  ({4'd0, b_i[30:23]}),
    .b_sig_i  ({1'b1, b_i[22:0]}),
    .valid_o  (valid_o),
    .result_o (result_o)
  );
endmodule
