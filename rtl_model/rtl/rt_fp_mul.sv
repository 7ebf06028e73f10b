// rt_fp_mul: binary32 a * b. Latency rt_pkg::FpMulLatency (2) cycles, one
// operation per cycle: stage 1 multiplies the significands exactly, stage 2
// normalises and rounds. Each stage computes only for a valid operation
// (enable flops; the result holds otherwise). SyncReset = 1 resets the valid
// flops at a clock edge instead of asynchronously (for a traversal slot,
// whose whole clock domain then needs no reset trigger of its own).
// ExtValid: the stages' valid bits in valid_i (rt_fp_addcore).
module rt_fp_mul #(
  parameter bit SyncReset = 1'b0,
  parameter bit ExtValid  = 1'b0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [(ExtValid ? rt_pkg::FpMulLatency : 0):0] valid_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  logic        valid_q1, special_q1, sign_q1;
  logic [31:0] special_val_q1;
  logic signed [rt_pkg::ExpW-1:0] exp_q1;
  logic [47:0] prod_q1;

  // v[k]: the operation that entered k cycles ago (rt_valid_pipe)
  logic [rt_pkg::FpMulLatency:0] v;
  rt_valid_pipe #(.Latency (rt_pkg::FpMulLatency), .ExtValid (ExtValid), .SyncReset (SyncReset)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (v)
  );
  assign {valid_o, valid_q1} = v[2:1];

  // ---- stage 1 ----
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
  /* verilator tracing_off */
  always_ff @(posedge clk_i) begin
    if (v[0]) begin
      logic sign;
      rt_pkg::fp_class_e cls;
      sign = a_i[31] ^ b_i[31];
      cls  = rt_pkg::prod_class(rt_pkg::fp_class(a_i[30:0]), rt_pkg::fp_class(b_i[30:0]));
      special_q1     <= 1'b1;
      special_val_q1 <= rt_pkg::F32QNaN;
      unique case (cls)
        rt_pkg::FpNaN:  special_val_q1 <= rt_pkg::F32QNaN;
        rt_pkg::FpInf:  special_val_q1 <= {sign, 8'hff, 23'd0};
        rt_pkg::FpZero: special_val_q1 <= {sign, 31'd0};
        default:        special_q1     <= 1'b0;
      endcase
      sign_q1 <= sign;
      // Biased exponent of product bit 46 (1.0 * 1.0).
      exp_q1  <= $signed({4'd0, a_i[30:23]}) + $signed({4'd0, b_i[30:23]}) - 12'sd127;
      prod_q1 <= {1'b1, a_i[22:0]} * {1'b1, b_i[22:0]};
    end
  end
  /* verilator tracing_on */

  // ---- stage 2 ----
  /* verilator tracing_off */
  always_ff @(posedge clk_i) begin
    if (valid_q1) begin
      logic [47:0] prod_norm;
      logic signed [rt_pkg::ExpW-1:0] exp_norm;
      prod_norm = prod_q1[47] ? prod_q1 : {prod_q1[46:0], 1'b0};
      exp_norm  = exp_q1 + {{(rt_pkg::ExpW-1){1'b0}}, prod_q1[47]};
      result_o <= special_q1 ? special_val_q1
                             : rt_pkg::fp_round(sign_q1, exp_norm, {prod_norm, 16'd0}, 1'b0);
    end
  end
  /* verilator tracing_on */
endmodule
