// rt_fp_round: round a normalised significand to binary32, nearest-even.
// The value is sig_i / 2^(SigW-1) * 2^(exp_i - 127) (sig_i[SigW-1] = 1),
// plus a sticky bit for anything below sig_i. Overflow gives infinity;
// a rounded result below 2^-126 becomes zero of the same sign (FTZ).
module rt_fp_round #(
  parameter int unsigned SigW = 28
) (
  input  logic                            sign_i,
  input  logic signed [rt_pkg::ExpW-1:0]  exp_i,
  input  logic [SigW-1:0]                 sig_i,
  input  logic                            sticky_i,
  output logic [31:0]                     result_o
);
  logic [23:0] mant;
  logic        round_bit, rest, inc;
  logic [24:0] mant_r;
  logic signed [rt_pkg::ExpW-1:0] exp_r;

  assign mant      = sig_i[SigW-1 -: 24];
  assign round_bit = sig_i[SigW-25];
  if (SigW > 25) begin : g_rest
    assign rest = (|sig_i[SigW-26:0]) | sticky_i;
  end else begin : g_no_rest
    assign rest = sticky_i;
  end
  assign inc    = round_bit & (rest | mant[0]);
  assign mant_r = {1'b0, mant} + {24'd0, inc};
  // On a carry mant_r is 2^24: its low 23 bits are already the zero fraction.
  assign exp_r  = exp_i + {{(rt_pkg::ExpW-1){1'b0}}, mant_r[24]};

  // The hidden one of mant_r is implied by the exponent field.
  /* verilator lint_off UNUSEDSIGNAL */
  logic unused_hidden;
  assign unused_hidden = mant_r[23];
  /* verilator lint_on UNUSEDSIGNAL */

  always_comb begin
    if (exp_r >= 255) begin
      result_o = {sign_i, 8'hff, 23'd0};
    end else if (exp_r <= 0) begin
      result_o = {sign_i, 31'd0};
    end else begin
      result_o = {sign_i, exp_r[7:0], mant_r[22:0]};
    end
  end
endmodule
