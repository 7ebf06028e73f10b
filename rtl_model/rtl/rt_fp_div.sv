// rt_fp_div: binary32 a / b, radix-2 restoring division, fully pipelined:
// rt_pkg::FpDivBitsPerStage quotient bits per stage, one operation accepted
// per cycle, latency rt_pkg::FpDivLatency (15) cycles.
module rt_fp_div (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        valid_i,
  input  logic [31:0] a_i,
  input  logic [31:0] b_i,
  output logic        valid_o,
  output logic [31:0] result_o
);
  localparam int unsigned QuotBits = rt_pkg::FpDivQuotBits;
  localparam int unsigned BitsPerStage = rt_pkg::FpDivBitsPerStage;
  localparam int unsigned NumStages = QuotBits / BitsPerStage;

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

  rt_pkg::fp_class_e a_cls, b_cls;
  logic              a_sign, b_sign;
  logic [7:0]        a_exp, b_exp;
  logic [23:0]       a_sig, b_sig;

  // ---- stage 0: special cases, exponent, operand alignment ----
  logic        sign;
  logic        special_d;
  logic [31:0] special_val_d;
  logic        a_below_b;

  assign sign      = a_sign ^ b_sign;
  assign a_below_b = a_sig < b_sig;

  always_comb begin
    special_d     = 1'b1;
    special_val_d = rt_pkg::F32QNaN;
    if (a_cls == rt_pkg::FpNaN || b_cls == rt_pkg::FpNaN) begin
      special_val_d = rt_pkg::F32QNaN;
    end else if (a_cls == rt_pkg::FpInf) begin
      special_val_d = (b_cls == rt_pkg::FpInf) ? rt_pkg::F32QNaN : {sign, 8'hff, 23'd0};
    end else if (b_cls == rt_pkg::FpInf) begin
      special_val_d = {sign, 31'd0};
    end else if (b_cls == rt_pkg::FpZero) begin
      special_val_d = (a_cls == rt_pkg::FpZero) ? rt_pkg::F32QNaN : {sign, 8'hff, 23'd0};
    end else if (a_cls == rt_pkg::FpZero) begin
      special_val_d = {sign, 31'd0};
    end else begin
      special_d = 1'b0;
    end
  end

  // Pipeline registers; index s holds the state after s division stages.
  logic        valid_q   [NumStages+1];
  logic        special_q [NumStages+1];
  logic [31:0] special_val_q [NumStages+1];
  logic        sign_q    [NumStages+1];
  logic signed [rt_pkg::ExpW-1:0] exp_q [NumStages+1];
  logic [23:0] divisor_q [NumStages+1];
  logic [25:0] rem_q     [NumStages+1];
  logic [QuotBits-1:0] quot_q [NumStages+1];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_q[0] <= 1'b0;
    end else begin
      valid_q[0] <= valid_i;
    end
  end

  always_ff @(posedge clk_i) begin
    special_q[0]     <= special_d;
    special_val_q[0] <= special_val_d;
    sign_q[0]        <= sign;
    // Quotient in [1, 2): a significand below b's is doubled first.
    exp_q[0]         <= $signed({4'd0, a_exp}) - $signed({4'd0, b_exp}) + 12'sd127
                        - {{(rt_pkg::ExpW-1){1'b0}}, a_below_b};
    divisor_q[0]     <= b_sig;
    rem_q[0]         <= a_below_b ? {1'b0, a_sig, 1'b0} : {2'b00, a_sig};
    quot_q[0]        <= '0;
  end

  // ---- stages 1..NumStages: BitsPerStage quotient bits each ----
  for (genvar s = 0; s < NumStages; s++) begin : g_stage
    logic [25:0] rem_next;
    logic [QuotBits-1:0] quot_next;

    always_comb begin
      rem_next  = rem_q[s];
      quot_next = quot_q[s];
      for (int unsigned k = 0; k < BitsPerStage; k++) begin
        quot_next = {quot_next[QuotBits-2:0], 1'b0};
        if (rem_next >= {2'b00, divisor_q[s]}) begin
          rem_next     = rem_next - {2'b00, divisor_q[s]};
          quot_next[0] = 1'b1;
        end
        rem_next = {rem_next[24:0], 1'b0};
      end
    end

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        valid_q[s+1] <= 1'b0;
      end else begin
        valid_q[s+1] <= valid_q[s];
      end
    end

    always_ff @(posedge clk_i) begin
      special_q[s+1]     <= special_q[s];
      special_val_q[s+1] <= special_val_q[s];
      sign_q[s+1]        <= sign_q[s];
      exp_q[s+1]         <= exp_q[s];
      divisor_q[s+1]     <= divisor_q[s];
      rem_q[s+1]         <= rem_next;
      quot_q[s+1]        <= quot_next;
    end
  end

  // ---- final stage: round, with the remainder as the sticky bit ----
  logic [31:0] rounded;

  rt_fp_round #(
    .SigW (QuotBits)
  ) u_round (
    .sign_i   (sign_q[NumStages]),
    .exp_i    (exp_q[NumStages]),
    .sig_i    (quot_q[NumStages]),
    .sticky_i (rem_q[NumStages] != '0),
    .result_o (rounded)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_o <= 1'b0;
    end else begin
      valid_o <= valid_q[NumStages];
    end
  end

  always_ff @(posedge clk_i) begin
    result_o <= special_q[NumStages] ? special_val_q[NumStages] : rounded;
  end
endmodule
