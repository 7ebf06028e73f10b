// rt_fp_cmp: binary32 comparisons, min and max, latency rt_pkg::FpCmpLatency (1).
// Operands are read with denormals as zero; -0 == +0. A NaN operand makes
// lt/le/eq false and unordered true. min/max are IEEE 754-2019
// minimumNumber/maximumNumber: a NaN operand (quiet or signalling) is
// ignored, two NaNs give the canonical NaN, and -0 orders below +0; their
// result is the DAZ-flushed operand.
// ExtValid: the stages' valid bits in valid_i (rt_fp_addcore).
module rt_fp_cmp #(
  parameter bit Order    = 1'b1,   // lt_o, le_o, eq_o, unordered_o
  parameter bit MinMax   = 1'b1,   // min_o, max_o
  parameter bit ExtValid = 1'b0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [(ExtValid ? rt_pkg::FpCmpLatency : 0):0] valid_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  output logic        valid_o,
  output logic        lt_o,
  output logic        le_o,
  output logic        eq_o,
  output logic        unordered_o,
  output logic [31:0] min_o,
  output logic [31:0] max_o
);
  // v[k]: the operation that entered k cycles ago (rt_valid_pipe)
  logic [rt_pkg::FpCmpLatency:0] v;
  rt_valid_pipe #(.Latency (rt_pkg::FpCmpLatency), .ExtValid (ExtValid)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (v)
  );
  assign valid_o = v[rt_pkg::FpCmpLatency];

  // Computed only for a valid operation (enable flops). Order = 0 leaves
  // lt, le, eq and unordered out, MinMax = 0 min and max (their outputs read
  // zero): a unit builds only the results it reads.
  if (Order) begin : g_order
    // tracing_off/on around a process: its block-local temporaries stay out
    // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
    /* verilator tracing_off */
    always_ff @(posedge clk_i) begin
      if (v[0]) begin
        logic lt, eq;
        // the comparisons of the slots and the ray set-up (rt_pkg)
        eq = rt_pkg::fp_eq(a_i, b_i);
        lt = rt_pkg::fp_lt(a_i, b_i);
        lt_o        <= lt;
        le_o        <= lt | eq;
        eq_o        <= eq;
        unordered_o <= rt_pkg::fp_is_nan(a_i[30:0]) | rt_pkg::fp_is_nan(b_i[30:0]);
      end
    end
    /* verilator tracing_on */
  end else begin : g_no_order
    assign {lt_o, le_o, eq_o, unordered_o} = '0;
  end

  if (MinMax) begin : g_minmax
    /* verilator tracing_off */
    always_ff @(posedge clk_i) begin
      if (v[0]) begin
        logic        a_nan, b_nan;
        logic [31:0] a_flush, b_flush;
        logic        a_below;   // total order on flushed values, -0 below +0

        a_nan     = rt_pkg::fp_is_nan(a_i[30:0]);
        b_nan     = rt_pkg::fp_is_nan(b_i[30:0]);
        a_flush   = (a_i[30:23] == 8'd0) ? {a_i[31], 31'd0} : a_i;
        b_flush   = (b_i[30:23] == 8'd0) ? {b_i[31], 31'd0} : b_i;
        unique case ({a_flush[31], b_flush[31]})
          2'b00:   a_below = a_flush[30:0] < b_flush[30:0];
          2'b11:   a_below = a_flush[30:0] > b_flush[30:0];
          2'b10:   a_below = 1'b1;
          default: a_below = 1'b0;   // 2'b01
        endcase
        if (a_nan && b_nan) begin
          min_o <= rt_pkg::F32QNaN;
          max_o <= rt_pkg::F32QNaN;
        end else if (a_nan) begin
          min_o <= b_flush;
          max_o <= b_flush;
        end else if (b_nan) begin
          min_o <= a_flush;
          max_o <= a_flush;
        end else begin
          min_o <= (a_below || a_flush == b_flush) ? a_flush : b_flush;
          max_o <= a_below ? b_flush : a_flush;
        end
      end
    end
    /* verilator tracing_on */
  end else begin : g_no_minmax
    assign {min_o, max_o} = '0;
  end
endmodule
