// rt_fp_div: binary32 a / b, radix-2 restoring division, fully pipelined:
// rt_pkg::FpDivBitsPerStage quotient bits per stage, one operation accepted
// per cycle, latency rt_pkg::FpDivLatency (15) cycles. Each stage computes
// only for a valid operation (enable flops; the result holds otherwise).
// ExtValid: the stages' valid bits in valid_i (rt_fp_addcore).
module rt_fp_div #(
  parameter bit ExtValid = 1'b0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [(ExtValid ? rt_pkg::FpDivLatency : 0):0] valid_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  localparam int unsigned QuotBits = rt_pkg::FpDivQuotBits;
  localparam int unsigned BitsPerStage = rt_pkg::FpDivBitsPerStage;
  localparam int unsigned NumStages = QuotBits / BitsPerStage;

  // v[k]: the operation that entered k cycles ago (rt_valid_pipe)
  logic [rt_pkg::FpDivLatency:0] v;
  rt_valid_pipe #(.Latency (rt_pkg::FpDivLatency), .ExtValid (ExtValid)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (v)
  );

  // Pipeline registers: g_st[s] holds the state after s division stages
  // (g_st[0]: the operands aligned). Separate registers per stage, not
  // unpacked arrays, so that a simulator updates them directly.
  for (genvar s = 0; s <= NumStages; s++) begin : g_st
    logic        valid_q, special_q, sign_q;
    logic [31:0] special_val_q;
    logic signed [rt_pkg::ExpW-1:0] exp_q;
    /* verilator lint_off UNUSEDSIGNAL */
    logic [23:0] divisor_q;          // the last stage's is not read
    /* verilator lint_on UNUSEDSIGNAL */
    logic [25:0] rem_q;
    logic [QuotBits-1:0] quot_q;

    assign valid_q = v[s+1];

    if (s == 0) begin : g_align
      // ---- stage 0: special cases, exponent, operand alignment ----
      // tracing_off/on around a process: its block-local temporaries stay out
      // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
      /* verilator tracing_off */
      always_ff @(posedge clk_i) begin
        if (v[0]) begin
          rt_pkg::fp_class_e a_cls, b_cls;
          logic        sign, a_below_b, special;
          logic [31:0] special_val;
          logic [23:0] a_sig, b_sig;
          a_cls       = rt_pkg::fp_class(a_i[30:0]);
          b_cls       = rt_pkg::fp_class(b_i[30:0]);
          a_sig       = {1'b1, a_i[22:0]};
          b_sig       = {1'b1, b_i[22:0]};
          sign        = a_i[31] ^ b_i[31];
          a_below_b   = a_sig < b_sig;
          special     = 1'b1;
          special_val = rt_pkg::F32QNaN;
          if (a_cls == rt_pkg::FpNaN || b_cls == rt_pkg::FpNaN) begin
            special_val = rt_pkg::F32QNaN;
          end else if (a_cls == rt_pkg::FpInf) begin
            special_val = (b_cls == rt_pkg::FpInf) ? rt_pkg::F32QNaN : {sign, 8'hff, 23'd0};
          end else if (b_cls == rt_pkg::FpInf) begin
            special_val = {sign, 31'd0};
          end else if (b_cls == rt_pkg::FpZero) begin
            special_val = (a_cls == rt_pkg::FpZero) ? rt_pkg::F32QNaN : {sign, 8'hff, 23'd0};
          end else if (a_cls == rt_pkg::FpZero) begin
            special_val = {sign, 31'd0};
          end else begin
            special = 1'b0;
          end
          special_q     <= special;
          special_val_q <= special_val;
          sign_q        <= sign;
          // Quotient in [1, 2): a significand below b's is doubled first.
          exp_q         <= $signed({4'd0, a_i[30:23]}) - $signed({4'd0, b_i[30:23]}) + 12'sd127
                           - {{(rt_pkg::ExpW-1){1'b0}}, a_below_b};
          divisor_q     <= b_sig;
          rem_q         <= a_below_b ? {1'b0, a_sig, 1'b0} : {2'b00, a_sig};
          quot_q        <= '0;
        end
      end
      /* verilator tracing_on */
    end else begin : g_divide
      // ---- stages 1..NumStages: BitsPerStage quotient bits each ----
      /* verilator tracing_off */
      always_ff @(posedge clk_i) begin
        if (g_st[s-1].valid_q) begin
          logic [25:0] rem_next;
          logic [QuotBits-1:0] quot_next;
          rem_next  = g_st[s-1].rem_q;
          quot_next = g_st[s-1].quot_q;
          for (int unsigned k = 0; k < BitsPerStage; k++) begin
            quot_next = {quot_next[QuotBits-2:0], 1'b0};
            if (rem_next >= {2'b00, g_st[s-1].divisor_q}) begin
              rem_next     = rem_next - {2'b00, g_st[s-1].divisor_q};
              quot_next[0] = 1'b1;
            end
            rem_next = {rem_next[24:0], 1'b0};
          end
          special_q     <= g_st[s-1].special_q;
          special_val_q <= g_st[s-1].special_val_q;
          sign_q        <= g_st[s-1].sign_q;
          exp_q         <= g_st[s-1].exp_q;
          divisor_q     <= g_st[s-1].divisor_q;
          rem_q         <= rem_next;
          quot_q        <= quot_next;
        end
      end
      /* verilator tracing_on */
    end
  end

  // ---- final stage: round, with the remainder as the sticky bit ----
  assign valid_o = v[rt_pkg::FpDivLatency];

  always_ff @(posedge clk_i) begin
    if (g_st[NumStages].valid_q) begin
      result_o <= g_st[NumStages].special_q ? g_st[NumStages].special_val_q
                  : rt_pkg::fp_round(g_st[NumStages].sign_q, g_st[NumStages].exp_q,
                                     {g_st[NumStages].quot_q, {(64-QuotBits){1'b0}}},
                                     g_st[NumStages].rem_q != '0);
    end
  end
endmodule
