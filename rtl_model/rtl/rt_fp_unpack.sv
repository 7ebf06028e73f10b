// rt_fp_unpack: classify a binary32 operand; denormals read as zero (DAZ).
module rt_fp_unpack (
  input  logic [31:0]        x_i,
  output rt_pkg::fp_class_e  cls_o,
  output logic               sign_o,
  output logic [7:0]         exp_o,   // biased exponent field
  output logic [23:0]        sig_o    // significand with the hidden one
);
  logic [7:0]  exp_field;
  logic [22:0] frac;

  assign exp_field = x_i[30:23];
  assign frac      = x_i[22:0];
  assign sign_o    = x_i[31];
  assign exp_o     = exp_field;
  assign sig_o     = {1'b1, frac};

  always_comb begin
    if (exp_field == 8'd0) begin
      cls_o = rt_pkg::FpZero;
    end else if (exp_field == 8'hff) begin
      cls_o = (frac != 23'd0) ? rt_pkg::FpNaN : rt_pkg::FpInf;
    end else begin
      cls_o = rt_pkg::FpNormal;
    end
  end
endmodule
