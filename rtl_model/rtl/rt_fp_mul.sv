// rt_fp_mul: binary32 a * b. Latency rt_pkg::FpMulLatency (2) cycles, one
// operation per cycle: stage 1 multiplies the significands exactly, stage 2
// normalises and rounds.
module rt_fp_mul (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        valid_i,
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

  // ---- stage 1 ----
  logic        sign;
  logic        special_d;
  logic [31:0] special_val_d;

  assign sign = a_sign ^ b_sign;

  rt_pkg::fp_class_e prod_cls;

  rt_fp_prod_class u_prod_class (
    .x_cls_i (a_cls),
    .y_cls_i (b_cls),
    .cls_o   (prod_cls)
  );

  always_comb begin
    special_d = 1'b1;
    unique case (prod_cls)
      rt_pkg::FpNaN:  special_val_d = rt_pkg::F32QNaN;
      rt_pkg::FpInf:  special_val_d = {sign, 8'hff, 23'd0};
      rt_pkg::FpZero: special_val_d = {sign, 31'd0};
      default: begin
        special_d     = 1'b0;
        special_val_d = rt_pkg::F32QNaN;
      end
    endcase
  end

  logic        valid_q1, special_q1, sign_q1;
  logic [31:0] special_val_q1;
  logic signed [rt_pkg::ExpW-1:0] exp_q1;
  logic [47:0] prod_q1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_q1 <= 1'b0;
    end else begin
      valid_q1 <= valid_i;
    end
  end

  always_ff @(posedge clk_i) begin
    special_q1     <= special_d;
    special_val_q1 <= special_val_d;
    sign_q1        <= sign;
    // Biased exponent of product bit 46 (1.0 * 1.0).
    exp_q1         <= $signed({4'd0, a_exp}) + $signed({4'd0, b_exp}) - 12'sd127;
    prod_q1        <= a_sig * b_sig;
  end

  // ---- stage 2 ----
  logic [47:0] prod_norm;
  logic signed [rt_pkg::ExpW-1:0] exp_norm;
  logic [31:0] rounded;

  assign prod_norm = prod_q1[47] ? prod_q1 : {prod_q1[46:0], 1'b0};
  assign exp_norm  = exp_q1 + {{(rt_pkg::ExpW-1){1'b0}}, prod_q1[47]};

  rt_fp_round #(
    .SigW (48)
  ) u_round (
    .sign_i   (sign_q1),
    .exp_i    (exp_norm),
    .sig_i    (prod_norm),
    .sticky_i (1'b0),
    .result_o (rounded)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_o <= 1'b0;
    end else begin
      valid_o <= valid_q1;
    end
  end

  always_ff @(posedge clk_i) begin
    result_o <= special_q1 ? special_val_q1 : rounded;
  end
endmodule
