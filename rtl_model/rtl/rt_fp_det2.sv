// rt_fp_det2: a*b - c*d with exact products and one rounding, so the sign
// of the result is always exact (the edge functions of the watertight
// triangle test). Latency rt_pkg::FpDet2Latency (4): one stage of
// multipliers, then rt_fp_addcore on the 48-bit products. Each stage
// computes only for a valid operation (enable flops). ExtValid: the stages'
// valid bits in valid_i (rt_fp_addcore).
module rt_fp_det2 #(
  parameter bit ExtValid = 1'b0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [(ExtValid ? rt_pkg::FpDet2Latency : 0):0] valid_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  input  logic [31:0] c_i,
  input  logic [31:0] d_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  rt_pkg::fp_class_e p_cls_q1, q_cls_q1;
  logic p_sign_q1, q_sign_q1;
  logic signed [rt_pkg::ExpW-1:0] p_exp_q1, q_exp_q1;
  logic [47:0] p_q1, q_q1;

  // v[k]: the operation that entered k cycles ago (rt_valid_pipe)
  logic [rt_pkg::FpDet2Latency:0] v;
  rt_valid_pipe #(.Latency (rt_pkg::FpDet2Latency), .ExtValid (ExtValid)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (v)
  );

  // Class of each exact product: NaN for a NaN operand or 0 * inf.
  always_ff @(posedge clk_i) begin
    if (v[0]) begin
      p_cls_q1  <= rt_pkg::prod_class(rt_pkg::fp_class(a_i[30:0]), rt_pkg::fp_class(b_i[30:0]));
      q_cls_q1  <= rt_pkg::prod_class(rt_pkg::fp_class(c_i[30:0]), rt_pkg::fp_class(d_i[30:0]));
      p_sign_q1 <= a_i[31] ^ b_i[31];
      q_sign_q1 <= ~(c_i[31] ^ d_i[31]);      // the term is -(c*d)
      p_exp_q1  <= $signed({4'd0, a_i[30:23]}) + $signed({4'd0, b_i[30:23]}) - 12'sd127;
      q_exp_q1  <= $signed({4'd0, c_i[30:23]}) + $signed({4'd0, d_i[30:23]}) - 12'sd127;
      p_q1      <= {1'b1, a_i[22:0]} * {1'b1, b_i[22:0]};
      q_q1      <= {1'b1, c_i[22:0]} * {1'b1, d_i[22:0]};
    end
  end

  // Normalise each product so that its leading one is at bit 47.
  logic [47:0] p_norm, q_norm;
  logic signed [rt_pkg::ExpW-1:0] p_exp, q_exp;

  assign p_norm = p_q1[47] ? p_q1 : {p_q1[46:0], 1'b0};
  assign q_norm = q_q1[47] ? q_q1 : {q_q1[46:0], 1'b0};
  assign p_exp  = p_exp_q1 + {{(rt_pkg::ExpW-1){1'b0}}, p_q1[47]};
  assign q_exp  = q_exp_q1 + {{(rt_pkg::ExpW-1){1'b0}}, q_q1[47]};

  rt_fp_addcore #(
    .SigW     (48),
    .ExtValid (1'b1)            // its stages' valid bits: v from stage 1 on
  ) u_core (
    .clk_i    (clk_i),
    .rst_ni   (rst_ni),
    .valid_i  (v[rt_pkg::FpDet2Latency:1]),
    .a_cls_i  (p_cls_q1),
    .a_sign_i (p_sign_q1),
    .a_exp_i  (p_exp),
    .a_sig_i  (p_norm),
    .b_cls_i  (q_cls_q1),
    .b_sign_i (q_sign_q1),
    .b_exp_i  (q_exp),
    .b_sig_i  (q_norm),
    .valid_o  (valid_o),
    .result_o (result_o)
  );
endmodule
