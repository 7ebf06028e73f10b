// rt_fp_prod_class: class of the exact product of two classified operands:
// NaN for a NaN operand or 0 * inf, else inf, zero or normal.
module rt_fp_prod_class (
  input  rt_pkg::fp_class_e x_cls_i,
  input  rt_pkg::fp_class_e y_cls_i,
  output rt_pkg::fp_class_e cls_o
);
  always_comb begin
    if (x_cls_i == rt_pkg::FpNaN || y_cls_i == rt_pkg::FpNaN) begin
      cls_o = rt_pkg::FpNaN;
    end else if (x_cls_i == rt_pkg::FpInf || y_cls_i == rt_pkg::FpInf) begin
      cls_o = (x_cls_i == rt_pkg::FpZero || y_cls_i == rt_pkg::FpZero)
              ? rt_pkg::FpNaN : rt_pkg::FpInf;
    end else if (x_cls_i == rt_pkg::FpZero || y_cls_i == rt_pkg::FpZero) begin
      cls_o = rt_pkg::FpZero;
    end else begin
      cls_o = rt_pkg::FpNormal;
    end
  end
endmodule
