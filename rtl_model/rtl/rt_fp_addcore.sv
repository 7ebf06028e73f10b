// rt_fp_addcore: the correctly rounded sum of two exact terms, in three
// stages (align, add + normalise, round). A term is a class, a sign and, when
// normal, a significand with its leading one at bit SigW-1 and the biased
// exponent of that bit. rt_fp_add feeds it operands (SigW = 24) and
// rt_fp_det2 exact products (SigW = 48). Each stage computes only for a
// valid operation (enable flops; the result holds otherwise).
// ExtValid = 1 takes the valid bits of the stages from the unit's valid
// tracker instead of flip-flops of its own: valid_i then carries one bit per
// stage, valid_i[k] for the operation that entered k cycles ago (valid_i[0]
// the one entering, valid_i[Latency] = valid_o; rt_valid_pipe).
module rt_fp_addcore #(
  parameter int unsigned SigW     = 24,
  parameter bit          ExtValid = 1'b0    // stage valid bits in valid_i
) (
  input  logic                            clk_i,
  input  logic                            rst_ni,
  input  logic [(ExtValid ? rt_pkg::FpAddLatency : 0):0] valid_i,
  input  rt_pkg::fp_class_e               a_cls_i,
  input  logic                            a_sign_i,
  input  logic signed [rt_pkg::ExpW-1:0]  a_exp_i,
  input  logic [SigW-1:0]                 a_sig_i,
  input  rt_pkg::fp_class_e               b_cls_i,
  input  logic                            b_sign_i,
  input  logic signed [rt_pkg::ExpW-1:0]  b_exp_i,
  input  logic [SigW-1:0]                 b_sig_i,
  output logic                            valid_o,
  output logic [31:0]                     result_o
);
  // carry bit, significand, guard, round and sticky bits
  localparam int unsigned ExtW = SigW + 4;
  localparam int unsigned CntW = $clog2(ExtW + 1);
  localparam int unsigned ShiftW = $clog2(ExtW + 1);

  logic        valid_q1, special_q1, sign_q1, sub_q1;
  logic [31:0] special_val_q1;
  logic signed [rt_pkg::ExpW-1:0] exp_q1;
  logic [ExtW-1:0] big_q1, small_q1;
  logic        valid_q2, special_q2, sign_q2;
  logic [31:0] special_val_q2;
  logic signed [rt_pkg::ExpW-1:0] exp_q2;
  logic [ExtW-1:0] sig_q2;

  // v[k]: the operation that entered k cycles ago (rt_valid_pipe)
  logic [rt_pkg::FpAddLatency:0] v;
  rt_valid_pipe #(.Latency (rt_pkg::FpAddLatency), .ExtValid (ExtValid)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (v)
  );
  assign {valid_o, valid_q2, valid_q1} = v[3:1];

  // ---- stage 1: special cases, order by magnitude, align ----
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
  /* verilator tracing_off */
  always_ff @(posedge clk_i) begin
    if (v[0]) begin
      logic              special, a_is_big, small_zero;
      logic [31:0]       special_val;
      logic signed [rt_pkg::ExpW-1:0] exp_diff;
      logic [SigW-1:0]   small_sig;
      logic [ShiftW-1:0] shift;
      logic [ExtW-1:0]   small_ext, lost_mask;

      special     = 1'b1;
      special_val = rt_pkg::F32QNaN;
      if (a_cls_i == rt_pkg::FpNaN || b_cls_i == rt_pkg::FpNaN) begin
        special_val = rt_pkg::F32QNaN;
      end else if (a_cls_i == rt_pkg::FpInf && b_cls_i == rt_pkg::FpInf) begin
        special_val = (a_sign_i != b_sign_i) ? rt_pkg::F32QNaN : {a_sign_i, 8'hff, 23'd0};
      end else if (a_cls_i == rt_pkg::FpInf) begin
        special_val = {a_sign_i, 8'hff, 23'd0};
      end else if (b_cls_i == rt_pkg::FpInf) begin
        special_val = {b_sign_i, 8'hff, 23'd0};
      end else if (a_cls_i == rt_pkg::FpZero && b_cls_i == rt_pkg::FpZero) begin
        special_val = {a_sign_i & b_sign_i, 31'd0};
      end else begin
        special = 1'b0;
      end

      if (b_cls_i != rt_pkg::FpNormal) begin
        a_is_big = 1'b1;
      end else if (a_cls_i != rt_pkg::FpNormal) begin
        a_is_big = 1'b0;
      end else begin
        a_is_big = (a_exp_i > b_exp_i) || (a_exp_i == b_exp_i && a_sig_i >= b_sig_i);
      end

      small_sig  = a_is_big ? b_sig_i : a_sig_i;
      small_zero = a_is_big ? (b_cls_i != rt_pkg::FpNormal) : (a_cls_i != rt_pkg::FpNormal);
      exp_diff   = a_is_big ? a_exp_i - b_exp_i : b_exp_i - a_exp_i;
      // Shifting by ExtW or more leaves only the sticky bit.
      shift      = (exp_diff >= rt_pkg::ExpW'(ExtW)) ? ShiftW'(ExtW) : exp_diff[ShiftW-1:0];
      small_ext  = small_zero ? '0 : {1'b0, small_sig, 3'b000};
      lost_mask  = ~({ExtW{1'b1}} << shift);

      special_q1     <= special;
      special_val_q1 <= special_val;
      sign_q1        <= a_is_big ? a_sign_i : b_sign_i;
      sub_q1         <= a_sign_i ^ b_sign_i;
      exp_q1         <= a_is_big ? a_exp_i : b_exp_i;
      big_q1         <= {1'b0, (a_is_big ? a_sig_i : b_sig_i), 3'b000};
      small_q1       <= (small_ext >> shift) | {{(ExtW-1){1'b0}}, |(small_ext & lost_mask)};
    end
  end
  /* verilator tracing_on */

  // ---- stage 2: add or subtract, normalise ----
  /* verilator tracing_off */
  always_ff @(posedge clk_i) begin
    if (valid_q1) begin
      logic [ExtW-1:0] sum;
      logic [CntW-1:0] lead_zeros;

      sum        = sub_q1 ? (big_q1 - small_q1) : (big_q1 + small_q1);
      // ones below the sum stop the count at ExtW for a zero sum
      lead_zeros = CntW'(rt_pkg::lzc64({sum, {(64-ExtW){1'b1}}}));

      // Exact cancellation gives +0.
      special_q2     <= special_q1 | (sum == '0);
      special_val_q2 <= special_q1 ? special_val_q1 : 32'd0;
      sign_q2        <= sign_q1;
      // The leading one of big_q1 sits at bit ExtW-2, one below the carry.
      exp_q2         <= exp_q1 + 1 - rt_pkg::ExpW'(lead_zeros);
      sig_q2         <= sum << lead_zeros;
    end
  end
  /* verilator tracing_on */

  // ---- stage 3: round ----
  always_ff @(posedge clk_i) begin
    if (valid_q2) begin
      result_o <= special_q2 ? special_val_q2
                             : rt_pkg::fp_round(sign_q2, exp_q2, {sig_q2, {(64-ExtW){1'b0}}}, 1'b0);
    end
  end
endmodule
