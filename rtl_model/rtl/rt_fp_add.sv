// rt_fp_add: binary32 a + b (sub_i = 0) or a - b (sub_i = 1).
// Latency rt_pkg::FpAddLatency (3) cycles, one operation per cycle.
module rt_fp_add (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        valid_i,
  input  logic        sub_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  rt_pkg::fp_class_e a_cls, b_cls;
  logic              a_sign, b_sign;
  logic [7:0]        a_exp, b_exp;
  logic [23:0]       a_sig, b_sig;

  rt_fp_unpack u_unpack_a (
    .x_i    (a_i),
    .cls_o  (a_cls),
    .sign_o (a_sign),
    .exp_o  (a_exp),
    .sig_o  (a_sig)
  );

  rt_fp_unpack u_unpack_b (
    .x_i    (b_i),
    .cls_o  (b_cls),
    .sign_o (b_sign),
    .exp_o  (b_exp),
    .sig_o  (b_sig)
  );

  rt_fp_addcore #(
    .SigW (24)
  ) u_core (
    .clk_i    (clk_i),
    .rst_ni   (rst_ni),
    .valid_i  (valid_i),
    .a_cls_i  (a_cls),
    .a_sign_i (a_sign),
    .a_exp_i  ({4'd0, a_exp}),
    .a_sig_i  (a_sig),
    .b_cls_i  (b_cls),
    .b_sign_i (b_sign ^ sub_i),
    .b_exp_i  ({4'd0, b_exp}),
    .b_sig_i  (b_sig),
    .valid_o  (valid_o),
    .result_o (result_o)
  );
endmodule
