// rt_lzc: count of leading zeros of x_i (Width when x_i is zero).
module rt_lzc #(
  parameter int unsigned Width = 28,
  parameter int unsigned CntW  = $clog2(Width + 1)
) (
  input  logic [Width-1:0] x_i,
  output logic [CntW-1:0]  cnt_o
);
  always_comb begin
    cnt_o = CntW'(Width);
    // Scanning upwards, the last one found is the leading one.
    for (int unsigned i = 0; i < Width; i++) begin
      if (x_i[i]) begin
        cnt_o = CntW'(Width - 1 - i);
      end
    end
  end
endmodule
