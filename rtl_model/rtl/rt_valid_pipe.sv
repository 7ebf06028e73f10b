// rt_valid_pipe: the valid bits of a pipeline's stages, v_o[k] for the
// operation that entered k cycles ago (v_o[0] = valid_i[0], the one
// entering; v_o[Latency] the one leaving). By default it is a shift register
// of its own, reset asynchronously or, with SyncReset = 1, at a clock edge
// (for a clock domain that runs through reset and should need no reset
// trigger in a simulator). ExtValid = 1 is for an operator inside a unit
// that keeps one such register for all its operators (the unit's valid
// tracker): valid_i then carries all Latency + 1 bits and passes through.
// Left out of waveforms (tracing_off): its bits are there as the v_o it
// drives, an operator's v or a unit's vt.
/* verilator tracing_off */
module rt_valid_pipe #(
  parameter int unsigned Latency   = 1,
  parameter bit          ExtValid  = 1'b0,
  parameter bit          SyncReset = 1'b0
) (
  // unread with ExtValid = 1 (a simulator must not see the clock as data)
  /* verilator lint_off UNUSEDSIGNAL */
  input  logic                            clk_i,
  input  logic                            rst_ni,
  /* verilator lint_on UNUSEDSIGNAL */
  input  logic [(ExtValid ? Latency : 0):0] valid_i,
  output logic [Latency:0]                v_o
);
  if (ExtValid) begin : g_ext
    assign v_o = valid_i;
  end else begin : g_own
    logic [Latency-1:0] v_q;
    if (SyncReset) begin : g_sync
      always_ff @(posedge clk_i) v_q <= rst_ni ? v_o[Latency-1:0] : '0;
    end else begin : g_async
      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) v_q <= '0;
        else         v_q <= v_o[Latency-1:0];
      end
    end
    assign v_o = {v_q, valid_i[0]};
  end
endmodule
