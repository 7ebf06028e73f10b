// rt_trav_core: the traversal core. NumSlots ray slots (rt_trav_slot), each
// traversing its own ray, share BoxUnits box units, TriUnits triangle units
// and one memory port through round-robin arbiters, and one node decoder
// at the memory response (for the slot whose node arrives); the step scheduler
// (rt_step_sched) says which slots may issue: any slot that is ready (the
// independent-slot, MIMD execution scheme) or, under the stencil, the slots
// at the step kind the array runs. docs/traversal.md draws the blocks.
//
// Each slot has its own gated clock (ClockGate): it runs only in the cycles
// in which it can change, i.e. when it is not stalled (rt_trav_slot's
// stall_o) or when one of its events arrives: a ray, its first tmax
// product, a grant, a memory or triangle response, the end of its node's box
// phase (which the core runs), the acknowledge of its result, and every
// cycle of reset (the slots reset synchronously). The ray set-up unit and
// the triangle unit have gated clocks too, which run while an operation is
// in them (the box unit is busy in most cycles and keeps the core's clock).
// Gating changes no cycle of the behaviour (tests/check_clock_gate.sh
// compares both builds); it saves the power of the slots that wait, most of
// them in most cycles, and of idle units, and a simulator the time to
// evaluate them.
//
// Memory port: a request carries address, size in bytes (<= 128), tag (the
// slot), a write flag and 8 bytes of write data (stack spills); every request
// gets one response with its tag, in any order and after any latency. A read
// response carries the bytes at data[8*i +: 8] for byte i; rsp_err_i marks an
// access outside device memory. Requests and responses are valid/ready
// handshakes; the core is always ready for a response.
//
// Rays enter as origin, direction, tmin and tmax on the ray port; the ray
// set-up unit (rt_ray_setup) prepares them for the box and triangle units on
// the way to the slot reserved for them when they were taken. They leave with
// their hit, status and per-ray counters on the result port; the launch
// counters sum the per-ray counters of every result taken since stat_clear_i.
module rt_trav_core #(
  parameter int unsigned NumSlots   = 4,
  parameter int unsigned StackDepth = 8,
  parameter bit          ClockGate  = 1'b1,
  parameter int unsigned SlotStats  = 1,     // 1: build the slot-cycle counters
  parameter int unsigned BoxUnits   = 1,     // box units shared by the slots, 1 .. NumSlots
  parameter int unsigned TriUnits   = 1,     // triangle units, 1 .. NumSlots
  localparam int unsigned TagW = (NumSlots > 1) ? $clog2(NumSlots) : 1
) (
  input  logic            clk_i,
  input  logic            rst_ni,

  input  logic [31:0]     cfg_node_base_i,
  input  logic [31:0]     cfg_tri_base_i,
  input  logic [31:0]     cfg_node_count_i,
  input  logic [31:0]     cfg_tri_count_i,
  input  logic            cfg_arity4_i,
  input  rt_pkg::trav_scheme_e cfg_scheme_i,
  input  logic [3:0]      cfg_short_k_i,
  input  logic [7:0]      cfg_stack_onchip_i,
  input  logic [15:0]     cfg_stack_capacity_i,
  input  logic [31:0]     cfg_spill_base_i,   // slot s spills at base + s * stride
  input  logic [31:0]     cfg_spill_stride_i,
  input  logic            cfg_any_hit_i,
  input  logic [31:0]     cfg_max_visits_i,
  // the step scheduler (rt_step_sched): mimd, or groups of slots running one
  // step kind at a time: the stencil (one group of every slot) or simd:W
  input  rt_pkg::sched_policy_e cfg_policy_i,
  input  logic            cfg_group_all_i,
  input  logic [2:0]      cfg_group_log2_i,
  input  rt_pkg::sched_rule_e cfg_rule_i,
  input  rt_pkg::sched_refill_e cfg_refill_i,
  input  logic [7:0]      cfg_pass_switch_i,  // cycles between two passes
  input  logic            work_left_i,        // the launch has rays not yet on the ray port's way

  input  logic            ray_valid_i,
  output logic            ray_ready_o,
  input  logic            ray_hole_i,         // a ray the launch could not read (RefillGroup only)
  input  logic            ray_last_i,         // the last ray of its batch of W (RefillGroup only)
  input  logic [31:0]     ray_id_i,
  input  logic [95:0]     ray_org_i,          // {z, y, x}
  input  logic [95:0]     ray_dir_i,
  input  logic [31:0]     ray_tmin_i,
  input  logic [31:0]     ray_tmax_i,

  output logic            res_valid_o,
  input  logic            res_ready_i,
  output logic [31:0]     res_id_o,
  output rt_pkg::trav_status_e res_status_o,
  output logic            res_hit_o,
  output logic [31:0]     res_prim_o,
  output logic [31:0]     res_t_o,
  output logic [31:0]     res_u_o,
  output logic [31:0]     res_v_o,
  output rt_pkg::trav_ctr_t res_ctr_o,

  output logic            mem_req_valid_o,
  input  logic            mem_req_ready_i,
  output logic [31:0]     mem_req_addr_o,
  output logic [7:0]      mem_req_size_o,
  output logic [TagW-1:0] mem_req_tag_o,
  output logic            mem_req_we_o,
  output logic [63:0]     mem_req_wdata_o,
  input  logic            mem_rsp_valid_i,
  output logic            mem_rsp_ready_o,    // always 1: see below
  input  logic [TagW-1:0] mem_rsp_tag_i,
  input  logic            mem_rsp_err_i,
  input  logic [1023:0]   mem_rsp_data_i,

  input  logic            stat_clear_i,
  /* verilator lint_off UNUSEDSIGNAL */
  input  logic            stat_count_i,       // a launch cycle: count the slot-cycles (SlotStats)
  /* verilator lint_on UNUSEDSIGNAL */
  output rt_pkg::trav_ctr_t stat_ctr_o,   // sums of res_ctr_o
  output logic [31:0]     stat_rays_o,        // results taken
  output logic [31:0]     stat_errors_o,      // results with a status other than ok
  output logic [31:0]     stat_box_busy_o,    // tests the box units accepted (unit-cycles)
  output logic [31:0]     stat_tri_busy_o,    // tests the triangle units accepted
  output logic [31:0]     stat_cycles_o,      // cycles with a slot busy
  output logic [447:0]    stat_stencil_o,     // per pass kind k: passes at 32 k, enabled
                                              // slots at 32 (4 + k), occupied at 32 (8 + k);
                                              // empty slots of the passes at 32 x 12 (rays
                                              // left) and 32 x 13 (none left)
  output logic [223:0]    stat_slots_o,       // slot-cycles while stat_count_i: busy, waiting
                                              // for memory, for a grant, for unit results,
                                              // for the result port, held by the stencil, idle
  output logic            busy_o,             // a slot holds a ray
  output logic            error_o             // sticky: a result had an error status
);
  localparam int unsigned R = NumSlots;
  localparam int unsigned SpW = $clog2(StackDepth);   // a slot's on-chip stack index

  // ---- per-slot signals ----
  logic [R-1:0]  s_idle, s_start, s_mem_req, s_mem_gnt, s_mem_we, s_mem_rsp;
  logic [R-1:0]  s_box_req, s_tri_req, s_tri_gnt, s_tri_rsp;
  logic [R-1:0]  bx_issued_q, bx_done_q;   // box phase, see below
  logic [R-1:0]  s_done, s_ack, s_stall, s_clk_en;
  rt_pkg::mem_kind_e s_mem_kind [R];
  logic [31:0]   s_mem_index [R];
  logic [63:0]   s_mem_wdata [R];
  logic [95:0]   s_org [R];
  logic [95:0]   s_inv [R];
  logic [31:0]   s_tmin [R];
  logic [31:0]   s_tmax [R];
  logic [5:0]    s_k [R];
  logic [95:0]   s_shear [R];
  logic [2:0]    s_box_cnt [R];
  logic [R-1:0]  s_node_wait;
  logic [287:0]  s_tri_vert [R];
  logic [31:0]   s_tri_prim [R];
  logic [31:0]   s_res_id [R];
  rt_pkg::trav_status_e s_res_status [R];
  logic          s_res_hit [R];
  logic [31:0]   s_res_prim [R];
  logic [31:0]   s_res_t [R];
  logic [31:0]   s_res_u [R];
  logic [31:0]   s_res_v [R];
  // each slot's rt_pkg::trav_ctr_t (yosys 0.23 drops an array of structs' drivers)
  logic [32*rt_pkg::TravCounters-1:0] s_res_ctr [R];

  // box and triangle results of each unit, routed by the tag that travels
  // beside them
  localparam int unsigned BU = BoxUnits;
  localparam int unsigned TU = TriUnits;
  localparam int unsigned TUW = (TU > 1) ? $clog2(TU) : 1;
  logic [BU-1:0]   box_valid_o, box_hit_o;
  logic [31:0]     box_tnear_o [BU];
  logic [TagW+1:0] box_tag_d [BU];
  logic [TU-1:0]   tri_valid_o, tri_hit_o;
  logic [31:0]     tri_t_o [TU];
  logic [31:0]     tri_u_o [TU];
  logic [31:0]     tri_v_o [TU];
  logic [TagW+31:0] tri_tag_d [TU];

  logic [R-1:0]  s_hold, s_step_valid, s_step_fresh;
  rt_pkg::step_kind_e s_step_kind [R];
  logic [2*R-1:0] s_step_kinds;   // slot s's at 2 s, for the step scheduler
  /* verilator lint_off UNUSEDSIGNAL */
  rt_pkg::slot_activity_e s_activity [R];   // read only when SlotStats != 0
  /* verilator lint_on UNUSEDSIGNAL */

  // ---- ray port: the lowest idle slot not yet promised that the step
  // scheduler lets take a ray (any, or one of the group a batch fills) ----
  logic [R-1:0]    reserved_q, init_q, free, take, pending;
  logic            hole_ok;
  logic [TagW-1:0] free_idx;
  assign free    = s_idle & ~reserved_q;
  assign pending = reserved_q | init_q;   // promised, or in set-up, or waiting for its tmax product
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    free_idx = '0;
    for (int i = R - 1; i >= 0; i--) begin
      if (take[i]) free_idx = TagW'(i);
    end
  end
  /* verilator tracing_on */
  // a hole takes no slot
  assign ray_ready_o = ray_hole_i ? hole_ok : |take;

  logic            setup_valid;
  logic [TagW-1:0] setup_slot;
  logic [31:0]     setup_id, setup_tmin, setup_tmax;
  logic [95:0]     setup_org, setup_inv, setup_shear;
  logic [5:0]      setup_k;
  // The set-up unit has its own gated clock (ClockGate), running while a ray
  // is in it (rt_pipe_gate).
  logic setup_in, setup_clk;
  assign setup_in = ray_valid_i && ray_ready_o && !ray_hole_i;
  rt_pipe_gate #(.Latency (rt_pkg::RaySetupLatency), .Enabled (ClockGate)) u_setup_gate (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (setup_in), .clk_o (setup_clk)
  );
  rt_ray_setup #(.TagW (TagW + 32)) u_setup (
    .clk_i     (setup_clk),
    .rst_ni    (rst_ni),
    .valid_i   (setup_in),
    .tag_i     ({free_idx, ray_id_i}),
    .org_i     (ray_org_i),
    .dir_i     (ray_dir_i),
    .tmin_i    (ray_tmin_i),
    .tmax_i    (ray_tmax_i),
    .valid_o   (setup_valid),
    .tag_o     ({setup_slot, setup_id}),
    .org_o     (setup_org),
    .inv_dir_o (setup_inv),
    .tmin_o    (setup_tmin),
    .tmax_o    (setup_tmax),
    .k_o       (setup_k),
    .shear_o   (setup_shear)
  );
  always_comb begin
    s_start = '0;
    if (setup_valid) s_start[setup_slot] = 1'b1;
  end

  // tmax * (1 + 2^-21) of each ray as it reaches its slot, which waits for
  // it in SInit: one multiplier for all slots (a slot keeps its own for the
  // tmax of its hits).
  logic            init_valid;
  logic [31:0]     init_tmax_s;
  logic [TagW-1:0] init_slot;
  logic [R-1:0]    s_init;
  rt_fp_mul u_init_mul (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (setup_valid), .a_i (setup_tmax),
    .b_i (rt_pkg::BoxRobustScale), .valid_o (init_valid), .result_o (init_tmax_s)
  );
  rt_delay #(.Width (TagW), .Depth (rt_pkg::FpMulLatency)) u_init_slot (
    .clk_i (clk_i), .valid_i (setup_valid), .d_i (setup_slot), .q_o (init_slot)
  );
  always_comb begin
    s_init = '0;
    if (init_valid) s_init[init_slot] = 1'b1;
  end
  /* verilator tracing_off */
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      reserved_q <= '0;
      init_q     <= '0;
    end else begin
      for (int i = 0; i < R; i++) begin
        if (setup_in && free_idx == TagW'(i)) reserved_q[i] <= 1'b1;
        else if (s_start[i]) reserved_q[i] <= 1'b0;
        if (s_start[i]) init_q[i] <= 1'b1;
        else if (s_init[i]) init_q[i] <= 1'b0;
      end
    end
  end
  /* verilator tracing_on */

  // ---- arbiters ----
  // one grant per box unit and per triangle unit (unit u tests for slot
  // box_idx[u] when box_valid[u])
  logic            mem_valid, res_valid;
  logic [TagW-1:0] mem_idx, res_idx;
  logic [BU-1:0]   box_valid;
  logic [TU-1:0]   tri_valid;
  logic [TagW-1:0] box_idx [BU];
  logic [TagW-1:0] tri_idx [TU];
  logic [BU*TagW-1:0] box_idx_v;
  logic [TU*TagW-1:0] tri_idx_v;
  for (genvar u = 0; u < BU; u++) begin : g_box_idx
    assign box_idx[u] = box_idx_v[TagW*u +: TagW];
  end
  for (genvar u = 0; u < TU; u++) begin : g_tri_idx
    assign tri_idx[u] = tri_idx_v[TagW*u +: TagW];
  end

  rt_rr_arb #(.N (R)) u_mem_arb (
    .clk_i (clk_i), .rst_ni (rst_ni), .req_i (s_mem_req & ~s_hold),
    .advance_i (mem_req_ready_i), .valid_o (mem_valid), .idx_o (mem_idx)
  );
  rt_rr_arb #(.N (R), .Grants (BU)) u_box_arb (
    .clk_i (clk_i), .rst_ni (rst_ni), .req_i (s_box_req & ~bx_issued_q & ~s_hold),
    .advance_i (1'b1), .valid_o (box_valid), .idx_o (box_idx_v)
  );
  rt_rr_arb #(.N (R), .Grants (TU)) u_tri_arb (
    .clk_i (clk_i), .rst_ni (rst_ni), .req_i (s_tri_req & ~s_hold),
    .advance_i (1'b1), .valid_o (tri_valid), .idx_o (tri_idx_v)
  );
  rt_rr_arb #(.N (R)) u_res_arb (
    .clk_i (clk_i), .rst_ni (rst_ni), .req_i (s_done),
    .advance_i (res_ready_i), .valid_o (res_valid), .idx_o (res_idx)
  );

  always_comb begin
    s_mem_gnt = '0;
    s_tri_gnt = '0;
    s_ack     = '0;
    if (mem_valid && mem_req_ready_i) s_mem_gnt[mem_idx] = 1'b1;
    for (int u = 0; u < TU; u++) begin
      if (tri_valid[u]) s_tri_gnt[tri_idx[u]] = 1'b1;
    end
    if (res_valid && res_ready_i) s_ack[res_idx] = 1'b1;
  end

  // The granted slot's request: its node, triangle or stack entry (slot s
  // spills at cfg_spill_base_i + s * cfg_spill_stride_i, 8 bytes an entry).
  /* verilator tracing_off */
  always_comb begin
    logic [31:0] ix;
    ix = s_mem_index[mem_idx];
    unique case (s_mem_kind[mem_idx])
      rt_pkg::MemTri: begin
        mem_req_addr_o = cfg_tri_base_i + ix * 32'd48;
        mem_req_size_o = 8'd48;
      end
      rt_pkg::MemStack: begin
        mem_req_addr_o = cfg_spill_base_i + 32'(mem_idx) * cfg_spill_stride_i + {ix[28:0], 3'b0};
        mem_req_size_o = 8'd8;
      end
      default: begin
        mem_req_addr_o = cfg_node_base_i + (cfg_arity4_i ? {ix[24:0], 7'b0} : {ix[25:0], 6'b0});
        mem_req_size_o = cfg_arity4_i ? 8'd128 : 8'd64;
      end
    endcase
  end
  /* verilator tracing_on */
  assign mem_req_valid_o = mem_valid;
  assign mem_req_tag_o   = mem_idx;
  assign mem_req_we_o    = s_mem_we[mem_idx];
  assign mem_req_wdata_o = s_mem_wdata[mem_idx];

  // A slot with a request outstanding always waits in a state that takes the
  // response, so the core accepts a response every cycle.
  assign mem_rsp_ready_o = 1'b1;

  // A slot issues at most one triangle a cycle and every unit has the same
  // latency, so at most one unit answers a slot in a cycle: s_tri_unit.
  logic [TUW-1:0] s_tri_unit [R];
  always_comb begin
    s_mem_rsp = '0;
    s_tri_rsp = '0;
    for (int i = 0; i < R; i++) s_tri_unit[i] = '0;
    if (mem_rsp_valid_i) s_mem_rsp[mem_rsp_tag_i] = 1'b1;
    for (int u = 0; u < TU; u++) begin
      if (tri_valid_o[u]) begin
        s_tri_rsp[tri_tag_d[u][TagW+31:32]] = 1'b1;
        s_tri_unit[tri_tag_d[u][TagW+31:32]] = TUW'(u);
      end
    end
  end

  // ---- node decoder: the node a slot waits for, as its ray reads it ----
  // One decoder at the memory response (rt_pkg::node_decode): the counts,
  // the references checked against the BVH, the ray's sign order (from the
  // slot's inverse direction) and, for parent backtracking, the check that
  // the order names each child once. The slot keeps what it needs.
  rt_pkg::node_dec_t rsp_node;
  logic              rsp_parent_ok;   // the parent reference is within the BVH
  logic [2:0]        rsp_signs;       // the sign bits {z, y, x} of the slot's inverse direction
  assign rsp_signs = {s_inv[mem_rsp_tag_i][95], s_inv[mem_rsp_tag_i][63], s_inv[mem_rsp_tag_i][31]};
  /* verilator tracing_off */
  always_comb begin
    rsp_node      = '0;
    rsp_parent_ok = 1'b0;
    if (mem_rsp_valid_i && s_node_wait[mem_rsp_tag_i]) begin
      rsp_node = rt_pkg::node_decode(mem_rsp_data_i, cfg_arity4_i, rsp_signs, cfg_node_count_i,
                                     cfg_tri_count_i);
      if (rsp_node.err == rt_pkg::StatusOk && cfg_scheme_i == rt_pkg::TravParentBacktrack &&
          !rsp_node.order_ok)
        rsp_node.err = rt_pkg::StatusNode;
      rsp_parent_ok = rsp_node.parent < cfg_node_count_i;
    end
  end
  /* verilator tracing_on */

  // The launch configuration's check, which a ray fails at its start: an
  // empty BVH, a full stack's on-chip share of 0 or more than the slot
  // holds, a short stack of 0 or more than 8 entries.
  rt_pkg::trav_status_e cfg_status;
  always_comb begin
    if (cfg_node_count_i == '0)
      cfg_status = rt_pkg::StatusNodeIndex;
    else if ((cfg_scheme_i == rt_pkg::TravFullStack &&
              (cfg_stack_onchip_i == '0 || 32'(cfg_stack_onchip_i) > StackDepth)) ||
             (cfg_scheme_i == rt_pkg::TravShortStack && (cfg_short_k_i == '0 || cfg_short_k_i > 4'd8)))
      cfg_status = rt_pkg::StatusStack;
    else
      cfg_status = rt_pkg::StatusOk;
  end

  // ---- box phase ----
  // A slot in SBox has decoded a node of s_box_cnt boxes, which the core
  // took from the node's memory response (bx_node_q). The core issues
  // them in order (bx_k_q: the next box; bx_issued_q: all issued), keeps the
  // results (bx_hit_q, bx_tnear_q) and counts them (bx_rcv_q); in the cycle
  // after the last, bx_done_q wakes the slot, which then reads the results
  // until it holds its next node. The slot sleeps through the whole phase,
  // as it would in hardware that lets the unit's front end walk the node.
  logic [767:0] bx_node_q [R];     // the held node's boxes
  logic [1:0]   bx_k_q [R];
  logic [1:0]   bx_rcv_q [R];
  logic [3:0]   bx_hit_q [R];
  logic [127:0] bx_tnear_q [R];
  logic [1:0]   box_k [BU];
  logic [1:0]   rsp_k [BU];
  logic [TagW-1:0] rsp_slot [BU];
  // box k {hi, lo} of each unit's slot's node
  logic [191:0] box_pair [BU];
  for (genvar u = 0; u < BU; u++) begin : g_box_pair
    assign box_k[u] = bx_k_q[box_idx[u]];
    always_comb begin
      unique case (box_k[u])
        2'd0:    box_pair[u] = bx_node_q[box_idx[u]][191:0];
        2'd1:    box_pair[u] = bx_node_q[box_idx[u]][383:192];
        2'd2:    box_pair[u] = bx_node_q[box_idx[u]][575:384];
        default: box_pair[u] = bx_node_q[box_idx[u]][767:576];
      endcase
    end
    assign rsp_k[u]    = box_tag_d[u][1:0];
    assign rsp_slot[u] = box_tag_d[u][TagW+1:2];
  end
  // The arbiter grants a slot at most one unit a cycle, and every unit has
  // the same latency, so a slot gets at most one result a cycle.
  /* verilator tracing_off */
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      bx_issued_q <= '0;
      bx_done_q   <= '0;
      for (int i = 0; i < R; i++) begin
        bx_k_q[i]   <= '0;
        bx_rcv_q[i] <= '0;
      end
    end else begin
      bx_done_q   <= '0;
      bx_issued_q <= bx_issued_q & ~bx_done_q;
      for (int u = 0; u < BU; u++) begin
        if (box_valid[u]) begin
          if (3'(box_k[u]) + 3'd1 == s_box_cnt[box_idx[u]]) begin
            bx_k_q[box_idx[u]] <= '0;
            bx_issued_q[box_idx[u]] <= 1'b1;
          end else begin
            bx_k_q[box_idx[u]] <= box_k[u] + 2'd1;
          end
        end
        if (box_valid_o[u]) begin
          if (3'(bx_rcv_q[rsp_slot[u]]) + 3'd1 == s_box_cnt[rsp_slot[u]]) begin
            bx_rcv_q[rsp_slot[u]] <= '0;
            bx_done_q[rsp_slot[u]] <= 1'b1;
          end else begin
            bx_rcv_q[rsp_slot[u]] <= bx_rcv_q[rsp_slot[u]] + 2'd1;
          end
        end
      end
    end
  end
  /* verilator tracing_on */
  // The node's boxes, taken from the memory response of a slot waiting for
  // its node (docs/memory-formats.md: box k {hi, lo} at 192 k); the slot
  // keeps the rest of the node.
  always_ff @(posedge clk_i) begin
    if (mem_rsp_valid_i && s_node_wait[mem_rsp_tag_i])
      bx_node_q[mem_rsp_tag_i] <= mem_rsp_data_i[767:0];
  end
  // The results (no reset: a slot reads them only after its node's phase).
  always_ff @(posedge clk_i) begin
    for (int u = 0; u < BU; u++) begin
      if (box_valid[u] && box_k[u] == 2'd0) bx_hit_q[box_idx[u]] <= '0;
      if (box_valid_o[u]) begin
        bx_hit_q[rsp_slot[u]][rsp_k[u]] <= box_hit_o[u];
        bx_tnear_q[rsp_slot[u]][32*rsp_k[u] +: 32] <= box_tnear_o[u];
      end
    end
  end

  // ---- shared units ----
  // A box unit reads the ray's inverse direction, tmin and tmax from the
  // slot in the cycles its stages use them (LateRay): the slot sleeps through
  // its node's box phase, so they hold still, and the unit needs no delay
  // lines for them.
  for (genvar u = 0; u < BU; u++) begin : g_box_unit
    logic [TagW-1:0] idx_inv, idx_tmin, idx_tmax;
    rt_delay #(.Width (TagW), .Depth (rt_pkg::BoxInvDelay)) u_idx_inv (
      .clk_i (clk_i), .valid_i (box_valid[u]), .d_i (box_idx[u]), .q_o (idx_inv)
    );
    rt_delay #(.Width (TagW), .Depth (rt_pkg::BoxTminDelay - rt_pkg::BoxInvDelay)) u_idx_tmin (
      .clk_i (clk_i), .valid_i (1'b1), .d_i (idx_inv), .q_o (idx_tmin)
    );
    rt_delay #(.Width (TagW), .Depth (rt_pkg::BoxTmaxDelay - rt_pkg::BoxTminDelay)) u_idx_tmax (
      .clk_i (clk_i), .valid_i (1'b1), .d_i (idx_tmin), .q_o (idx_tmax)
    );
    rt_box_unit #(.LateRay (1'b1)) u_box (
      .clk_i     (clk_i),
      .rst_ni    (rst_ni),
      .valid_i   (box_valid[u]),
      .org_i     (s_org[box_idx[u]]),
      .inv_dir_i (s_inv[idx_inv]),
      .tmin_i    (s_tmin[idx_tmin]),
      .tmax_i    (s_tmax[idx_tmax]),
      .lo_i      (box_pair[u][95:0]),
      .hi_i      (box_pair[u][191:96]),
      .valid_o   (box_valid_o[u]),
      .hit_o     (box_hit_o[u]),
      .tnear_o   (box_tnear_o[u]),
      .tfar_o    ()
    );
    rt_delay #(.Width (TagW + 2), .Depth (rt_pkg::BoxLatency)) u_box_tag (
      .clk_i (clk_i), .valid_i (box_valid[u]), .d_i ({box_idx[u], box_k[u]}), .q_o (box_tag_d[u])
    );
  end

  // Each triangle unit and its tag line have their own gated clock, running
  // while a test is in the unit.
  for (genvar u = 0; u < TU; u++) begin : g_tri_unit
    logic tri_clk;
    rt_pipe_gate #(.Latency (rt_pkg::TriLatency), .Enabled (ClockGate)) u_tri_gate (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (tri_valid[u]), .clk_o (tri_clk)
    );
    rt_tri_unit u_tri (
      .clk_i   (tri_clk),
      .rst_ni  (rst_ni),
      .valid_i (tri_valid[u]),
      .org_i   (s_org[tri_idx[u]]),
      .kx_i    (s_k[tri_idx[u]][1:0]),
      .ky_i    (s_k[tri_idx[u]][3:2]),
      .kz_i    (s_k[tri_idx[u]][5:4]),
      .sx_i    (s_shear[tri_idx[u]][31:0]),
      .sy_i    (s_shear[tri_idx[u]][63:32]),
      .sz_i    (s_shear[tri_idx[u]][95:64]),
      .tmin_i  (s_tmin[tri_idx[u]]),
      .tmax_i  (s_tmax[tri_idx[u]]),
      .vert_i  (s_tri_vert[tri_idx[u]]),
      .valid_o (tri_valid_o[u]),
      .hit_o   (tri_hit_o[u]),
      .t_o     (tri_t_o[u]),
      .u_o     (tri_u_o[u]),
      .v_o     (tri_v_o[u])
    );
    rt_delay #(.Width (TagW + 32), .Depth (rt_pkg::TriLatency), .Ring (1'b1)) u_tri_tag (
      .clk_i (tri_clk), .valid_i (tri_valid[u]), .d_i ({tri_idx[u], s_tri_prim[tri_idx[u]]}),
      .q_o (tri_tag_d[u])
    );
  end

  // ---- step scheduler: which slots may issue (mimd: all; stencil: the
  // slots at the step kind the array runs, docs/execution-schemes.md) ----
  logic [R-1:0] tick;
  for (genvar s = 0; s < R; s++) begin : g_step_kind
    assign s_step_kinds[2*s +: 2] = s_step_kind[s];
  end
  // the cycles a slot's state machine takes an edge
  assign tick = ClockGate ? s_clk_en : {R{1'b1}};
  rt_step_sched #(
    .NumSlots  (R)
  ) u_sched (
    .clk_i             (clk_i),
    .rst_ni            (rst_ni),
    .cfg_policy_i      (cfg_policy_i),
    .cfg_group_all_i   (cfg_group_all_i),
    .cfg_group_log2_i  (cfg_group_log2_i),
    .cfg_rule_i        (cfg_rule_i),
    .cfg_refill_i      (cfg_refill_i),
    .cfg_pass_switch_i (cfg_pass_switch_i),
    .step_valid_i      (s_step_valid),
    .step_kind_i       (s_step_kinds),
    .step_fresh_i      (s_step_fresh),
    .tick_i            (tick),
    .hold_o            (s_hold),
    .free_i            (free),
    .pending_i         (pending),
    .ray_take_i        (ray_valid_i && ray_ready_o),
    .ray_last_i        (ray_last_i),
    .take_o            (take),
    .hole_ok_o         (hole_ok),
    .work_left_i       (work_left_i || ray_valid_i || reserved_q != '0),
    .stat_clear_i      (stat_clear_i),
    .stat_stencil_o    (stat_stencil_o)
  );

  // ---- slot-cycles by what the slots do ----
  // Every slot in every cycle of a launch (stat_count_i) is in exactly one
  // of seven classes, so the counters sum to NumSlots x those cycles. The
  // classes are worked out inside the counters' clocked process: no logic
  // between the slots' activity and the counters.
  // SlotStats = 0 leaves them out (they read 0): a simulator evaluates the
  // classes of all slots in every cycle, about 8% of the Verilated frame.
  if (SlotStats != 0) begin : g_slot_stats
    logic [31:0] sc_q [7];
    /* verilator tracing_off */
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        for (int c = 0; c < 7; c++) sc_q[c] <= '0;
      end else if (stat_clear_i) begin
        for (int c = 0; c < 7; c++) sc_q[c] <= '0;
      end else if (stat_count_i) begin
        logic [31:0] n [7];
        for (int c = 0; c < 7; c++) n[c] = '0;
        for (int i = 0; i < R; i++) begin
          rt_pkg::slot_cycle_e c;
          unique case (s_activity[i])
            rt_pkg::SlotMem:    c = rt_pkg::CycMem;
            rt_pkg::SlotMemReq: c = s_mem_gnt[i] ? rt_pkg::CycBusy : rt_pkg::CycGrant;
            rt_pkg::SlotTriReq: c = s_tri_gnt[i] ? rt_pkg::CycBusy : rt_pkg::CycGrant;
            rt_pkg::SlotUnit:   c = rt_pkg::CycUnit;
            rt_pkg::SlotResult: c = rt_pkg::CycResult;
            rt_pkg::SlotIdle:   c = reserved_q[i] ? rt_pkg::CycBusy : rt_pkg::CycIdle;   // reserved: its ray is in set-up
            default:            c = rt_pkg::CycBusy;
          endcase
          if (s_hold[i]) c = rt_pkg::CycHeld;
          n[c] = n[c] + 32'd1;
        end
        for (int c = 0; c < 7; c++) sc_q[c] <= sc_q[c] + n[c];
      end
    end
    /* verilator tracing_on */
    for (genvar c = 0; c < 7; c++) begin : g_slot_stat
      assign stat_slots_o[32*c +: 32] = sc_q[c];
    end
  end else begin : g_no_slot_stats
    // nothing reads stat_count_i or the slots' activity: both are removed
    assign stat_slots_o = '0;
  end

  // ---- slots ----
  // Every slot is clocked during reset: the slots reset synchronously. A
  // held slot is not clocked (its events come only while it runs).
  assign s_clk_en = ((~s_stall | s_start | s_init | s_mem_gnt | s_mem_rsp | bx_done_q |
                      s_tri_gnt | s_tri_rsp | s_ack) & ~s_hold) | {R{~rst_ni}};
  for (genvar s = 0; s < R; s++) begin : g_slot
    logic slot_clk;
    // the triangle unit answering the slot (the only one with one unit)
    logic [TUW-1:0] rsp_unit;
    assign rsp_unit = (TU > 1) ? s_tri_unit[s] : '0;
    rt_clk_gate #(.Enabled (ClockGate)) u_clk_gate (
      .clk_i (clk_i), .en_i (s_clk_en[s]), .clk_o (slot_clk)
    );
    rt_trav_slot #(
      .StackDepth (StackDepth)
    ) u_slot (
      .clk_i                (slot_clk),
      .rst_ni               (rst_ni),
      .cfg_scheme_i         (cfg_scheme_i),
      .cfg_status_i         (cfg_status),
      .cfg_short_k_i        (cfg_short_k_i),
      .cfg_stack_onchip_i   ((SpW+1)'(cfg_stack_onchip_i)),
      .cfg_stack_capacity_i (cfg_stack_capacity_i),
      .cfg_any_hit_i        (cfg_any_hit_i),
      .cfg_max_visits_i     (cfg_max_visits_i),
      .start_i              (s_start[s]),
      .ray_id_i             (setup_id),
      .ray_org_i            (setup_org),
      .ray_inv_dir_i        (setup_inv),
      .ray_tmin_i           (setup_tmin),
      .ray_tmax_i           (setup_tmax),
      .ray_k_i              (setup_k),
      .ray_shear_i          (setup_shear),
      .idle_o               (s_idle[s]),
      .init_i               (s_init[s]),
      .init_tmax_s_i        (init_tmax_s),
      .stall_o              (s_stall[s]),
      .hold_i               (s_hold[s]),
      .step_valid_o         (s_step_valid[s]),
      .step_kind_o          (s_step_kind[s]),
      .step_fresh_o         (s_step_fresh[s]),
      .activity_o           (s_activity[s]),
      .org_o                (s_org[s]),
      .inv_dir_o            (s_inv[s]),
      .tmin_o               (s_tmin[s]),
      .tmax_o               (s_tmax[s]),
      .k_o                  (s_k[s]),
      .shear_o              (s_shear[s]),
      .mem_req_o            (s_mem_req[s]),
      .mem_gnt_i            (s_mem_gnt[s]),
      .mem_kind_o           (s_mem_kind[s]),
      .mem_index_o          (s_mem_index[s]),
      .mem_we_o             (s_mem_we[s]),
      .mem_wdata_o          (s_mem_wdata[s]),
      .mem_rsp_i            (s_mem_rsp[s]),
      .mem_err_i            (mem_rsp_err_i),
      .mem_data_i           (mem_rsp_data_i[319:0]),
      .node_i               (rsp_node),
      .node_parent_ok_i     (rsp_parent_ok),
      .box_req_o            (s_box_req[s]),
      .box_cnt_o            (s_box_cnt[s]),
      .node_wait_o          (s_node_wait[s]),
      .box_done_i           (bx_done_q[s]),
      .box_hit_i            (bx_hit_q[s]),
      .box_tnear_i          (bx_tnear_q[s]),
      .tri_req_o            (s_tri_req[s]),
      .tri_gnt_i            (s_tri_gnt[s]),
      .tri_vert_o           (s_tri_vert[s]),
      .tri_prim_o           (s_tri_prim[s]),
      .tri_rsp_i            (s_tri_rsp[s]),
      .tri_rsp_prim_i       (tri_tag_d[rsp_unit][31:0]),
      .tri_rsp_hit_i        (tri_hit_o[rsp_unit]),
      .tri_rsp_t_i          (tri_t_o[rsp_unit]),
      .tri_rsp_u_i          (tri_u_o[rsp_unit]),
      .tri_rsp_v_i          (tri_v_o[rsp_unit]),
      .done_o               (s_done[s]),
      .done_ack_i           (s_ack[s]),
      .res_id_o             (s_res_id[s]),
      .res_status_o         (s_res_status[s]),
      .res_hit_o            (s_res_hit[s]),
      .res_prim_o           (s_res_prim[s]),
      .res_t_o              (s_res_t[s]),
      .res_u_o              (s_res_u[s]),
      .res_v_o              (s_res_v[s]),
      .res_ctr_o            (s_res_ctr[s])
    );
  end

  // ---- result port ----
  assign res_valid_o  = res_valid;
  assign res_id_o     = s_res_id[res_idx];
  assign res_status_o = s_res_status[res_idx];
  assign res_hit_o    = s_res_hit[res_idx];
  assign res_prim_o   = s_res_prim[res_idx];
  assign res_t_o      = s_res_t[res_idx];
  assign res_u_o      = s_res_u[res_idx];
  assign res_v_o      = s_res_v[res_idx];
  assign res_ctr_o    = s_res_ctr[res_idx];

  // ---- launch counters ----
  // tests the units accept in this cycle
  logic [31:0] box_tests, tri_tests;
  always_comb begin
    box_tests = '0;
    tri_tests = '0;
    for (int u = 0; u < BU; u++) box_tests = box_tests + 32'(box_valid[u]);
    for (int u = 0; u < TU; u++) tri_tests = tri_tests + 32'(tri_valid[u]);
  end
  rt_pkg::trav_ctr_t sum_q;
  logic [31:0]  rays_q, errors_q, box_busy_q, tri_busy_q, cycles_q;
  logic         error_q;
  /* verilator tracing_off */
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      sum_q <= '0;
      {rays_q, errors_q, box_busy_q, tri_busy_q, cycles_q} <= '0;
      error_q <= 1'b0;
    end else if (stat_clear_i) begin
      sum_q <= '0;
      {rays_q, errors_q, box_busy_q, tri_busy_q, cycles_q} <= '0;
      error_q <= 1'b0;
    end else begin
      if (res_valid && res_ready_i) begin
        for (int i = 0; i < rt_pkg::TravCounters; i++) sum_q[32*i +: 32] <= sum_q[32*i +: 32] + res_ctr_o[32*i +: 32];
        rays_q <= rays_q + 32'd1;
        if (res_status_o != rt_pkg::StatusOk) begin
          errors_q <= errors_q + 32'd1;
          error_q  <= 1'b1;
        end
      end
      box_busy_q <= box_busy_q + box_tests;
      tri_busy_q <= tri_busy_q + tri_tests;
      if (busy_o) cycles_q <= cycles_q + 32'd1;
    end
  end
  /* verilator tracing_on */
  assign stat_ctr_o      = sum_q;
  assign stat_rays_o     = rays_q;
  assign stat_errors_o   = errors_q;
  assign stat_box_busy_o = box_busy_q;
  assign stat_tri_busy_o = tri_busy_q;
  assign stat_cycles_o   = cycles_q;
  assign busy_o          = !(&s_idle) || (|reserved_q);
  assign error_o         = error_q;

`ifdef RT_ASSERTIONS
  // ---- assertions (built with Verilator --assert) ----
  // The memory port: a slot has at most one request outstanding, and every
  // response answers one (none dropped, none duplicated).
  logic [R-1:0] mem_out_q;     // slots with a memory request outstanding
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) mem_out_q <= '0;
    else         mem_out_q <= (mem_out_q | s_mem_gnt) & ~s_mem_rsp;
  end
  assert property (@(posedge clk_i) disable iff (!rst_ni) (s_mem_gnt & mem_out_q) == '0)
    else $error("rt_trav_core: memory request of slots %0h granted while one is outstanding",
                s_mem_gnt & mem_out_q);
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   mem_rsp_valid_i |-> 32'(mem_rsp_tag_i) < R && mem_out_q[mem_rsp_tag_i])
    else $error("rt_trav_core: memory response to slot %0d, which has no request outstanding",
                mem_rsp_tag_i);
  // each box unit's result goes to a slot in its box phase
  for (genvar u = 0; u < BU; u++) begin : g_box_assert
    logic in_phase;
    assign in_phase = s_box_req[rsp_slot[u]];
    assert property (@(posedge clk_i) disable iff (!rst_ni) box_valid_o[u] |-> in_phase)
      else $error("rt_trav_core: box unit %0d result for slot %0d, not in its box phase", u,
                  rsp_slot[u]);
  end
  // the launch counters only grow between two clears
  assert property (@(posedge clk_i) disable iff (!rst_ni)
                   !stat_clear_i |=> sum_q.nodes >= $past(sum_q.nodes) && rays_q >= $past(rays_q) &&
                                     cycles_q >= $past(cycles_q))
    else $error("rt_trav_core: a launch counter went down");
`endif
endmodule
