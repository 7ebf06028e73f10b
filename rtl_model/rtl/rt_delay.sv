// rt_delay: Depth-cycle delay line (Depth = 0 is a wire) for the operands
// that travel beside a pipeline. valid_i marks the cycles whose d_i belongs
// to an operation. In a long line a stage loads only when the stage before
// it holds one, so the line costs nothing while the pipeline is empty, and
// q_o is defined in the cycles the pipeline's own valid marks (it holds
// stale data otherwise); each stage is its own register in a generate block
// rather than an element of an unpacked array, which a simulator updates
// directly instead of through a per-element update flag. A short line (at
// most 128 bits in all) is one shift register that moves every cycle.
// Ring = 1 (for lines of three stages or more) makes the line a ring of
// Depth entries instead, with a pointer that advances every cycle: the entry
// under the pointer is read (it was written Depth cycles ago) and, for a
// valid operation, rewritten in the same cycle. A cycle then costs one read
// and at most one write at any depth, and no stage needs a clock of its own
// (a latency-matching register file; its read multiplexer costs area).
// ExtValid = 1 takes the stages' valid bits from the unit's valid tracker
// (as rt_fp_addcore's ExtValid): valid_i[k] marks the operation that entered
// k cycles ago, for k < Depth, and a long line keeps no valid bits of its own.
module rt_delay #(
  parameter int unsigned Width    = 32,
  parameter int unsigned Depth    = 1,
  parameter bit          Ring     = 1'b0,
  parameter bit          ExtValid = 1'b0
) (
  input  logic             clk_i,
  input  logic [((ExtValid && Depth > 1) ? Depth - 1 : 0):0] valid_i,
  input  logic [Width-1:0] d_i,
  output logic [Width-1:0] q_o
);
  if (Depth == 0) begin : g_wire
    assign q_o = d_i;
    /* verilator lint_off UNUSEDSIGNAL */
    logic unused_valid;
    /* verilator lint_on UNUSEDSIGNAL */
    assign unused_valid = ^valid_i;
  end else if (Ring && Depth >= 3) begin : g_ring
    localparam int unsigned PtrW = $clog2(Depth);
    // The pointer needs no reset: any value is back in range after the first
    // clock edge, and reset lasts longer than that.
    logic [PtrW-1:0]  ptr_q;
    logic [Width-1:0] ring_q [Depth];
    always_ff @(posedge clk_i) begin
      ptr_q <= (ptr_q >= PtrW'(Depth - 1)) ? '0 : ptr_q + 1'b1;
      if (valid_i[0]) ring_q[ptr_q] <= d_i;
    end
    assign q_o = ring_q[ptr_q];
  end else if (Width * Depth <= 128) begin : g_packed
    // a short line: one shift register, a single operation per cycle
    /* verilator lint_off UNUSEDSIGNAL */
    logic unused_valid;
    /* verilator lint_on UNUSEDSIGNAL */
    assign unused_valid = ^valid_i;
    logic [Width*Depth-1:0] sh;
    if (Depth == 1) begin : g_one
      always_ff @(posedge clk_i) sh <= d_i;
    end else begin : g_many
      always_ff @(posedge clk_i) sh <= {sh[Width*(Depth-1)-1:0], d_i};
    end
    assign q_o = sh[Width*Depth-1 -: Width];
  end else begin : g_regs
    // v[i]: stage i - 1 holds an operation (v[0]: the input does)
    logic [Depth-1:0] v;
    if (Depth == 1 || ExtValid) begin : g_v1
      assign v = valid_i;
    end else begin : g_vn
      logic [Depth-2:0] v_q;
      always_ff @(posedge clk_i) v_q <= v[Depth-2:0];
      assign v = {v_q, valid_i};
    end
    for (genvar i = 0; i < Depth; i++) begin : g_stage
      logic [Width-1:0] q;
      if (i == 0) begin : g_first
        always_ff @(posedge clk_i) if (v[0]) q <= d_i;
      end else begin : g_next
        always_ff @(posedge clk_i) if (v[i]) q <= g_stage[i-1].q;
      end
    end
    assign q_o = g_stage[Depth-1].q;
  end
endmodule
