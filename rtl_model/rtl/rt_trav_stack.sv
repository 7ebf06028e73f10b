// rt_trav_stack: the traversal stack of one ray or packet, for the full
// stack and the short stack (docs/traversal.md): a ring of Depth on-chip
// entries and, for the full stack, the count of entries spilled to device
// memory. Used by the ray slot (rt_trav_slot) and the packet slot
// (rt_trav_packet); an entry is their packed record (child reference,
// entry distance, the short stack's level, position and last flag, the
// packet's mask), EntryW bits wide.
//
// One operation a cycle, chosen by the slot's sequencer from its own
// registers; the block takes it at the clock edge unless hold_i (the step
// scheduler holds the slot), and a spill or fill only with the memory
// response that completes it (mem_rsp_i without mem_err_i). The events are
// read only in the clocked process, so the sequencer's decision logic reads
// no signal of the core's (a simulator then evaluates it only when the
// slot's gated clock runs).
//   clear_i  empty the stack (a new ray or packet)
//   push_i   push_entry_i goes on top. Full stack (wrap_i low): one more
//            entry on chip and in all; the sequencer spills first when the
//            on-chip share is in use. Short stack (wrap_i high): at most
//            wrap_k_i entries are kept, the oldest overwritten by the ring.
//   pop_i    the top entry (top_o) leaves: one fewer on chip and, for the
//            full stack, in all
//   spill_i  the bottom on-chip entry (bot_o) is being written to memory:
//            with its response, one fewer on chip, one more spilled
//   fill_i   the top spilled entry is being read back: with its response,
//            one fewer spilled and in all
module rt_trav_stack #(
  parameter int unsigned Depth  = 8,     // on-chip entries, a power of two
  parameter int unsigned EntryW = 64,
  localparam int unsigned PW = $clog2(Depth)
) (
  input  logic              clk_i,
  input  logic              hold_i,
  input  logic              mem_rsp_i,
  input  logic              mem_err_i,
  input  logic              clear_i,
  input  logic              push_i,
  input  logic [EntryW-1:0] push_entry_i,
  input  logic              wrap_i,
  input  logic [3:0]        wrap_k_i,
  input  logic              pop_i,
  input  logic              spill_i,
  input  logic              fill_i,
  output logic [EntryW-1:0] top_o,        // the entry on top (on chip)
  output logic [EntryW-1:0] bot_o,        // the oldest entry on chip
  output logic [PW:0]       used_o,       // entries on chip
  output logic [15:0]       depth_o,      // full stack: entries in all
  output logic [15:0]       spilled_o     // full stack: entries in device memory
);
  logic [EntryW-1:0] ent_q [Depth];
  logic [PW-1:0]     top_q;               // the next free entry
  logic [PW:0]       used_q;
  logic [15:0]       depth_q, sp_q;

  always_ff @(posedge clk_i) begin
    if (hold_i) begin
      // the slot keeps its state
    end else if (clear_i) begin
      top_q   <= '0;
      used_q  <= '0;
      depth_q <= '0;
      sp_q    <= '0;
    end else if (push_i) begin
      ent_q[top_q] <= push_entry_i;
      top_q <= top_q + 1'b1;
      if (!wrap_i) begin
        used_q  <= used_q + 1'b1;
        depth_q <= depth_q + 16'd1;
      end else if (32'(used_q) < 32'(wrap_k_i)) begin
        used_q <= used_q + 1'b1;
      end
    end else if (pop_i) begin
      top_q  <= top_q - 1'b1;
      used_q <= used_q - 1'b1;
      if (!wrap_i) depth_q <= depth_q - 16'd1;
    end else if (spill_i && mem_rsp_i && !mem_err_i) begin
      used_q <= used_q - 1'b1;
      sp_q   <= sp_q + 16'd1;
    end else if (fill_i && mem_rsp_i && !mem_err_i) begin
      sp_q    <= sp_q - 16'd1;
      depth_q <= depth_q - 16'd1;
    end
  end

  assign top_o     = ent_q[top_q - 1'b1];
  assign bot_o     = ent_q[top_q - PW'(used_q)];
  assign used_o    = used_q;
  assign depth_o   = depth_q;
  assign spilled_o = sp_q;
endmodule
