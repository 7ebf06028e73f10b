// rt_fp_det2: a*b - c*d with exact products and one rounding, so the sign
// of the result is always exact (the edge functions of the watertight
// triangle test). Latency rt_pkg::FpDet2Latency (4): one stage of
// multipliers, then rt_fp_addcore on the 48-bit products.
module rt_fp_det2 (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        valid_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  input  logic [31:0] c_i,
  input  logic [31:0] d_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  rt_pkg::fp_class_e cls [4];
  logic              sgn [4];
  logic [7:0]        exps [4];
  logic [23:0]       sigs [4];
  logic [31:0]       ops [4];

  assign ops[0] = a_i;
  assign ops[1] = b_i;
  assign ops[2] = c_i;
  assign ops[3] = d_i;

  for (genvar k = 0; k < 4; k++) begin : g_unpack
    rt_fp_unpack u_unpack (
      .x_i    (ops[k]),
      .cls_o  (cls[k]),
      .sign_o (sgn[k]),
      .exp_o  (exps[k]),
      .sig_o  (sigs[k])
    );
  end

  // Class of each exact product: NaN for a NaN operand or 0 * inf.
  rt_pkg::fp_class_e prod_cls [2];

  for (genvar k = 0; k < 2; k++) begin : g_prod_class
    rt_fp_prod_class u_prod_class (
      .x_cls_i (cls[2*k]),
      .y_cls_i (cls[2*k+1]),
      .cls_o   (prod_cls[k])
    );
  end

  logic valid_q1;
  rt_pkg::fp_class_e p_cls_q1, q_cls_q1;
  logic p_sign_q1, q_sign_q1;
  logic signed [rt_pkg::ExpW-1:0] p_exp_q1, q_exp_q1;
  logic [47:0] p_q1, q_q1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_q1 <= 1'b0;
    end else begin
      valid_q1 <= valid_i;
    end
  end

  always_ff @(posedge clk_i) begin
    p_cls_q1  <= prod_cls[0];
    q_cls_q1  <= prod_cls[1];
    p_sign_q1 <= sgn[0] ^ sgn[1];
    q_sign_q1 <= ~(sgn[2] ^ sgn[3]);      // the term is -(c*d)
    p_exp_q1  <= $signed({4'd0, exps[0]}) + $signed({4'd0, exps[1]}) - 12'sd127;
    q_exp_q1  <= $signed({4'd0, exps[2]}) + $signed({4'd0, exps[3]}) - 12'sd127;
    p_q1      <= sigs[0] * sigs[1];
    q_q1      <= sigs[2] * sigs[3];
  end

  // Normalise each product so that its leading one is at bit 47.
  logic [47:0] p_norm, q_norm;
  logic signed [rt_pkg::ExpW-1:0] p_exp, q_exp;

  assign p_norm = p_q1[47] ? p_q1 : {p_q1[46:0], 1'b0};
  assign q_norm = q_q1[47] ? q_q1 : {q_q1[46:0], 1'b0};
  assign p_exp  = p_exp_q1 + {{(rt_pkg::ExpW-1){1'b0}}, p_q1[47]};
  assign q_exp  = q_exp_q1 + {{(rt_pkg::ExpW-1){1'b0}}, q_q1[47]};

  rt_fp_addcore #(
    .SigW (48)
  ) u_core (
    .clk_i    (clk_i),
    .rst_ni   (rst_ni),
    .valid_i  (valid_q1),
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
