// rt_accel: the accelerator as the platform sees it. A CSR block
// (rt_regs_pkg, docs/registers.md), a launch engine and the traversal core
// (rt_trav_core) behind one memory port.
//
// A launch: the firmware writes the BVH, ray and hit buffer addresses and the
// mode, then CTRL.start. The launch engine reads the ray records from device
// memory (up to FetchDepth in flight), hands them to the core with their
// index as the ray id, and writes each result as a hit record at
// hit_base + 32 * id. When every ray has been written (or could not be read),
// STATUS.done is set and, if enabled, irq_o rises until CTRL.irq_ack.
//
// Under MODE exec 1 (packets) the packet engine (rt_packet_core) takes the
// launch instead of the core: the launch engine hands it the rays in launch
// order, each with the last-of-packet flag, and a ray it could not read as a
// hole, so that a packet holds the rays of its group that were read.
//
// Memory port tags: bit 7 = 0, a core slot or packet slot (bits 5:0); bit 7 = 1, the launch
// engine: bit 6 = 0 a ray fetch, bit 6 = 1 a hit write, bits 5:0 the entry
// (FetchDepth ray fetches and WriteDepth hit writes in flight).
// The port is shared by round robin between the core, ray fetches and hit
// writes. The first access that fails (mem_rsp_err_i) is recorded in
// ERR_ADDR and ERR_UNIT; the first ray that ends with an error status in
// ERR_STATUS and ERR_RAY; either sets STATUS.error.
module rt_accel #(
  parameter int unsigned NumSlots   = 16,
  parameter int unsigned StackDepth = 8,
  parameter int unsigned SlotStats  = 1,      // 1: the core's slot-cycle counters (LANES bit 24)
  parameter bit          Packets    = 1'b1,   // build the packet engine (MODE exec 1)
  parameter int unsigned PacketSlots = 2,     // packets in flight, 2 PacketSlots <= the spill areas
  parameter int unsigned BoxLanes   = 1,      // the packet engine's box and triangle lanes
  parameter int unsigned TriLanes   = 1,
  parameter int unsigned BoxUnits   = 1,      // the slot array's box and triangle units (UNITS)
  parameter int unsigned TriUnits   = 1,
  localparam int unsigned FetchDepth = 16,   // ray fetches in flight, <= 16 (rt_pkg::lowest16)
  localparam int unsigned WriteDepth = 16,   // hit writes in flight, <= 16
  localparam int unsigned EntW       = $clog2(FetchDepth),
  localparam int unsigned WrW        = $clog2(WriteDepth),
  localparam int unsigned CoreTagW   = (NumSlots > 1) ? $clog2(NumSlots) : 1
) (
  input  logic            clk_i,
  input  logic            rst_ni,

  // CSR port: a read returns csr_rdata_o in the same cycle (zero while
  // csr_valid_i is low); a write takes effect at the clock edge. csr_err_o
  // flags an unknown or misaligned address, or a write to a read-only
  // register.
  input  logic            csr_valid_i,
  input  logic            csr_we_i,
  input  logic [11:0]     csr_addr_i,
  input  logic [31:0]     csr_wdata_i,
  output logic [31:0]     csr_rdata_o,
  output logic            csr_err_o,
  output logic            irq_o,
  output logic            busy_o,       // STATUS.busy, for the platform's scheduler

  output logic            mem_req_valid_o,
  input  logic            mem_req_ready_i,
  output logic [31:0]     mem_req_addr_o,
  output logic [7:0]      mem_req_size_o,
  output logic [7:0]      mem_req_tag_o,
  output logic            mem_req_we_o,
  output logic [255:0]    mem_req_wdata_o,
  input  logic            mem_rsp_valid_i,
  output logic            mem_rsp_ready_o,
  input  logic [7:0]      mem_rsp_tag_i,
  input  logic            mem_rsp_err_i,
  input  logic [1023:0]   mem_rsp_data_i
);
  // ---- registers ----
  logic        busy_q, done_q, irq_q, irq_en_q, err_q;
  rt_pkg::mode_t mode_q, mode_wr;
  logic [31:0] node_base_q, node_count_q, tri_base_q, tri_count_q;
  logic [31:0] ray_base_q, ray_count_q, hit_base_q, spill_base_q, spill_stride_q;
  logic [31:0] stack_onchip_q, stack_capacity_q, max_visits_q, pass_switch_q;
  logic [447:0] c_stat_stencil;
  logic [223:0] c_stat_slots;
  logic [31:0] err_status_q, err_ray_q, err_addr_q, err_unit_q;
  logic        ray_err_seen_q, mem_err_seen_q;
  logic [31:0] cycles_q, mem_reqs_q, rd_bytes_q, wr_bytes_q;
  logic [31:0] fetch_idx_q, retired_q;
  logic        work_left;   // the launch has rays not yet handed to the traversal core

  logic csr_write, start, clear;
  assign csr_write = csr_valid_i && csr_we_i && !csr_err_o;
  assign start = csr_write && csr_addr_i == rt_regs_pkg::RegCtrl &&
                 csr_wdata_i[rt_regs_pkg::CtrlStart] && !busy_q;
  assign clear = start || (csr_write && csr_addr_i == rt_regs_pkg::RegCtrl &&
                           csr_wdata_i[rt_regs_pkg::CtrlClearStats] && !busy_q);

  // The execution scheme of the launch (MODE exec): packets go to the packet
  // engine; the stencil and simd:W are policies of the slot array's step
  // scheduler (docs/execution-schemes.md). simd_batch: a simd launch whose
  // groups take batches of W rays (not +persistent), which the slots take in
  // launch order, holes included.
  logic exec_packet, exec_stencil, exec_simd, simd_batch;
  assign exec_packet  = mode_q.exec == rt_pkg::ExecPacket;
  assign exec_stencil = mode_q.exec == rt_pkg::ExecStencil;
  assign exec_simd    = mode_q.exec == rt_pkg::ExecSimd;
  assign simd_batch   = exec_simd && mode_q.simd_refill == rt_pkg::RefillGroup;
  // simd's groups: W = 4 << MODE[13:12] slots, at most the largest power of
  // two the slot array holds (so every group it forms is whole)
  localparam int unsigned SlotsLog2 = $clog2(NumSlots + 1) - 1;   // floor(log2(NumSlots))
  logic [2:0] simd_log2;
  assign simd_log2 = (32'(mode_q.packet_wcode) + 32'd2 > SlotsLog2) ? 3'(SlotsLog2)
                                                                   : 3'd2 + 3'(mode_q.packet_wcode);

  // MODE as written: without the packet engine, exec packet is kept as mimd
  // (and reads back so)
  always_comb begin
    mode_wr = csr_wdata_i & rt_regs_pkg::ModeMask;
    if (!Packets && mode_wr.exec == rt_pkg::ExecPacket) begin
      mode_wr.exec         = rt_pkg::ExecMimd;
      mode_wr.packet_wcode = '0;
    end
  end

  // ---- traversal core ----
  logic            c_ray_valid, c_ray_ready, c_res_valid, c_res_ready, c_res_hit;
  logic [31:0]     c_ray_id, c_res_id, c_res_prim, c_res_t, c_res_u, c_res_v;
  logic [255:0]    c_ray;
  rt_pkg::trav_status_e c_res_status;
  rt_pkg::trav_ctr_t c_res_ctr, c_stat_ctr;
  logic            c_req_valid, c_req_ready, c_req_we, c_rsp_valid, c_busy;
  logic [31:0]     c_req_addr, c_stat_rays, c_stat_errors, c_box_busy, c_tri_busy;
  logic [7:0]      c_req_size;
  logic [CoreTagW-1:0] c_req_tag;
  logic [63:0]     c_req_wdata;

  /* verilator lint_off PINCONNECTEMPTY */
  rt_trav_core #(
    .NumSlots   (NumSlots),
    .StackDepth (StackDepth),
    .SlotStats  (SlotStats),
    .BoxUnits   (BoxUnits),
    .TriUnits   (TriUnits)
  ) u_core (
    .clk_i                (clk_i),
    .rst_ni               (rst_ni),
    .cfg_node_base_i      (node_base_q),
    .cfg_tri_base_i       (tri_base_q),
    .cfg_node_count_i     (node_count_q),
    .cfg_tri_count_i      (tri_count_q),
    .cfg_arity4_i         (mode_q.arity4),
    .cfg_scheme_i         (mode_q.scheme),
    .cfg_short_k_i        (mode_q.short_k),
    .cfg_stack_onchip_i   (stack_onchip_q[7:0]),
    .cfg_stack_capacity_i (stack_capacity_q[15:0]),
    .cfg_spill_base_i     (spill_base_q),
    .cfg_spill_stride_i   (spill_stride_q),
    .cfg_any_hit_i        (mode_q.any_hit),
    .cfg_max_visits_i     (max_visits_q),
    .cfg_policy_i         ((exec_stencil || exec_simd) ? rt_pkg::SchedStencil : rt_pkg::SchedMimd),
    .cfg_group_all_i      (!exec_simd),
    .cfg_group_log2_i     (simd_log2),
    .cfg_rule_i           (exec_simd ? mode_q.simd_rule : rt_pkg::RuleMajority),
    .cfg_refill_i         (exec_simd ? mode_q.simd_refill : rt_pkg::RefillLane),
    .cfg_pass_switch_i    (pass_switch_q[7:0]),
    .work_left_i          (work_left),
    .ray_valid_i          (c_ray_valid),
    .ray_ready_o          (c_ray_ready),
    .ray_hole_i           (p_ray_hole),
    .ray_last_i           (p_ray_last),
    .ray_id_i             (c_ray_id),
    .ray_org_i            (c_ray[95:0]),
    .ray_dir_i            (c_ray[191:96]),
    .ray_tmin_i           (c_ray[223:192]),
    .ray_tmax_i           (c_ray[255:224]),
    .res_valid_o          (c_res_valid),
    .res_ready_i          (c_res_ready),
    .res_id_o             (c_res_id),
    .res_status_o         (c_res_status),
    .res_hit_o            (c_res_hit),
    .res_prim_o           (c_res_prim),
    .res_t_o              (c_res_t),
    .res_u_o              (c_res_u),
    .res_v_o              (c_res_v),
    .res_ctr_o            (c_res_ctr),
    .mem_req_valid_o      (c_req_valid),
    .mem_req_ready_i      (c_req_ready),
    .mem_req_addr_o       (c_req_addr),
    .mem_req_size_o       (c_req_size),
    .mem_req_tag_o        (c_req_tag),
    .mem_req_we_o         (c_req_we),
    .mem_req_wdata_o      (c_req_wdata),
    .mem_rsp_valid_i      (c_rsp_valid),
    .mem_rsp_ready_o      (),
    .mem_rsp_tag_i        (mem_rsp_tag_i[CoreTagW-1:0]),
    .mem_rsp_err_i        (mem_rsp_err_i),
    .mem_rsp_data_i       (mem_rsp_data_i),
    .stat_clear_i         (clear),
    .stat_count_i         (busy_q),         // the cycles CYCLES counts
    .stat_slots_o         (c_stat_slots),
    .stat_ctr_o           (c_stat_ctr),
    .stat_rays_o          (c_stat_rays),
    .stat_errors_o        (c_stat_errors),
    .stat_box_busy_o      (c_box_busy),
    .stat_tri_busy_o      (c_tri_busy),
    .stat_cycles_o        (),
    .stat_stencil_o       (c_stat_stencil),
    .busy_o               (c_busy),
    .error_o              ()
  );
  /* verilator lint_on PINCONNECTEMPTY */

  // ---- packet engine ----
  // pk_mode: this launch runs packets; W = 4 << MODE[13:12]
  logic            pk_mode;
  logic [4:0]      pk_w;
  logic [7:0]      pk_entry_bytes;
  assign pk_mode        = Packets && exec_packet;
  assign pk_w           = 5'd4 << mode_q.packet_wcode;
  assign pk_entry_bytes = (pk_w == 5'd16) ? 8'd10 : 8'd9;
  localparam int unsigned PkTagW = (PacketSlots > 1) ? $clog2(PacketSlots) : 1;
  logic            p_ray_valid, p_ray_ready, p_ray_hole, p_ray_last, p_rsp_valid;
  logic            p_res_valid, p_res_hit, p_req_valid, p_req_we, p_busy;
  logic [31:0]     p_res_id, p_res_prim, p_res_t, p_res_u, p_res_v, p_req_addr;
  logic [31:0]     p_stat_rays, p_stat_errors;
  rt_pkg::trav_status_e p_res_status;
  rt_pkg::trav_ctr_t p_res_ctr, p_stat_ctr;
  logic [255:0]    p_stat_exec;
  logic [7:0]      p_req_size;
  logic [PkTagW-1:0] p_req_tag;
  logic [127:0]    p_req_wdata;
  if (Packets) begin : g_packets
    /* verilator lint_off PINCONNECTEMPTY */
    rt_packet_core #(
      .NumPackets (PacketSlots),
      .MaxW       (16),
      .BoxLanes   (BoxLanes),
      .TriLanes   (TriLanes),
      .StackDepth (StackDepth)
    ) u_packets (
      .clk_i                (clk_i),
      .rst_ni               (rst_ni),
      .enable_i             (pk_mode),
      .cfg_node_base_i      (node_base_q),
      .cfg_tri_base_i       (tri_base_q),
      .cfg_node_count_i     (node_count_q),
      .cfg_tri_count_i      (tri_count_q),
      .cfg_arity4_i         (mode_q.arity4),
      .cfg_scheme_i         (mode_q.scheme),
      .cfg_short_k_i        (mode_q.short_k),
      .cfg_stack_onchip_i   (stack_onchip_q[7:0]),
      .cfg_stack_capacity_i (stack_capacity_q[15:0]),
      .cfg_spill_base_i     (spill_base_q),
      .cfg_spill_stride_i   (spill_stride_q),
      .cfg_any_hit_i        (mode_q.any_hit),
      .cfg_max_visits_i     (max_visits_q),
      .cfg_entry_bytes_i    (pk_entry_bytes),
      .ray_valid_i          (p_ray_valid),
      .ray_ready_o          (p_ray_ready),
      .ray_hole_i           (p_ray_hole),
      .ray_last_i           (p_ray_last),
      .ray_id_i             (c_ray_id),
      .ray_org_i            (c_ray[95:0]),
      .ray_dir_i            (c_ray[191:96]),
      .ray_tmin_i           (c_ray[223:192]),
      .ray_tmax_i           (c_ray[255:224]),
      .res_valid_o          (p_res_valid),
      .res_ready_i          (c_res_ready),
      .res_id_o             (p_res_id),
      .res_status_o         (p_res_status),
      .res_hit_o            (p_res_hit),
      .res_prim_o           (p_res_prim),
      .res_t_o              (p_res_t),
      .res_u_o              (p_res_u),
      .res_v_o              (p_res_v),
      .res_ctr_o            (p_res_ctr),
      .mem_req_valid_o      (p_req_valid),
      .mem_req_ready_i      (c_req_ready),
      .mem_req_addr_o       (p_req_addr),
      .mem_req_size_o       (p_req_size),
      .mem_req_tag_o        (p_req_tag),
      .mem_req_we_o         (p_req_we),
      .mem_req_wdata_o      (p_req_wdata),
      .mem_rsp_valid_i      (p_rsp_valid),
      .mem_rsp_ready_o      (),
      .mem_rsp_tag_i        (mem_rsp_tag_i[PkTagW-1:0]),
      .mem_rsp_err_i        (mem_rsp_err_i),
      .mem_rsp_data_i       (mem_rsp_data_i),
      .stat_clear_i         (clear),
      .stat_ctr_o           (p_stat_ctr),
      .stat_exec_o          (p_stat_exec),
      .stat_rays_o          (p_stat_rays),
      .stat_errors_o        (p_stat_errors),
      .busy_o               (p_busy)
    );
    /* verilator lint_on PINCONNECTEMPTY */
  end else begin : g_no_packets
    assign p_ray_ready = 1'b0;
    assign {p_res_valid, p_res_hit, p_req_valid, p_req_we, p_busy} = '0;
    assign {p_res_id, p_res_prim, p_res_t, p_res_u, p_res_v, p_req_addr} = '0;
    assign {p_stat_rays, p_stat_errors, p_res_status, p_res_ctr, p_stat_ctr, p_stat_exec} = '0;
    assign {p_req_size, p_req_tag, p_req_wdata} = '0;
    /* verilator lint_off UNUSEDSIGNAL */
    logic unused_pk;
    /* verilator lint_on UNUSEDSIGNAL */
    assign unused_pk = ^{pk_entry_bytes, p_ray_hole, p_ray_last, p_rsp_valid};
  end

  // ---- launch engine: ray fetch buffer ----
  // entry state: free, fetch in flight (ent_pend_q), ray ready for the core
  // (ent_ready_q)
  logic [FetchDepth-1:0] ent_pend_q, ent_ready_q;
  logic [FetchDepth-1:0] ent_fail_q;   // packets: a ray not read, kept as a hole
  logic [31:0]  ent_id_q    [FetchDepth];
  logic [256*FetchDepth-1:0] ent_ray_q;   // entry e at bits 256 e
  logic [31:0]  ent_addr_q  [FetchDepth];
  logic [EntW-1:0] free_ent, ready_ent;
  assign work_left = busy_q && (fetch_idx_q < ray_count_q || ent_pend_q != '0 || ent_ready_q != '0);
  logic         have_free, have_ready;
  // the lowest free and the lowest ready entry
  assign have_free  = !(&(ent_pend_q | ent_ready_q | ent_fail_q));
  assign free_ent   = rt_pkg::lowest16(16'(~(ent_pend_q | ent_ready_q | ent_fail_q)));
  // Independent slots take the lowest ready entry; the packet engine and
  // simd's batches take the rays in launch order (take_idx_q), holes
  // included.
  logic [31:0]     take_idx_q;
  logic [FetchDepth-1:0] in_order;
  logic            by_order;
  assign by_order = pk_mode || simd_batch;
  always_comb begin
    in_order = '0;
    if (by_order) begin
      for (int e = 0; e < FetchDepth; e++) begin
        in_order[e] = (ent_ready_q[e] || ent_fail_q[e]) && ent_id_q[e] == take_idx_q;
      end
    end
  end
  assign have_ready = by_order ? |in_order : |ent_ready_q;
  assign ready_ent  = rt_pkg::lowest16(16'(by_order ? in_order : ent_ready_q));
  logic fetch_req;
  assign fetch_req   = busy_q && fetch_idx_q < ray_count_q && have_free;
  assign c_ray_valid = have_ready && !pk_mode;
  assign c_ray_id    = ent_id_q[ready_ent];
  assign c_ray       = ent_ray_q[256*ready_ent +: 256];
  assign p_ray_valid = have_ready && pk_mode;
  assign p_ray_hole  = ent_fail_q[ready_ent];
  // the last ray of a packet of W = 4 << MODE[13:12], or of a simd batch
  logic [4:0] batch_wmask;   // W - 1
  assign batch_wmask = exec_simd ? 5'((6'd1 << simd_log2) - 6'd1) : 5'((6'd4 << mode_q.packet_wcode) - 6'd1);
  assign p_ray_last  = (take_idx_q[4:0] | ~batch_wmask) == 5'h1f ||
                       take_idx_q + 32'd1 == ray_count_q;
  logic ray_taken;
  assign ray_taken = (c_ray_valid && c_ray_ready) || (p_ray_valid && p_ray_ready);

  // ---- launch engine: hit writes ----
  logic         res_buf_q;
  logic [255:0] res_rec_q;
  logic [31:0]  res_id_q;
  logic [WriteDepth-1:0] wr_busy_q;
  logic [31:0]  wr_addr_q [WriteDepth];
  logic [WrW-1:0] free_wr;
  logic         have_wr;
  assign have_wr = !(&wr_busy_q);
  assign free_wr = rt_pkg::lowest16(16'(~wr_busy_q));
  logic write_req;
  assign write_req   = res_buf_q && have_wr;
  assign c_res_ready = !res_buf_q;
  // the result being taken: the core's, or the packet engine's
  logic         r_valid, r_hit;
  logic [31:0]  r_id, r_prim, r_t, r_u, r_v;
  rt_pkg::trav_status_e r_status;
  rt_pkg::trav_ctr_t r_ctr;
  assign r_valid  = pk_mode ? p_res_valid : c_res_valid;
  assign r_hit    = pk_mode ? p_res_hit : c_res_hit;
  assign r_id     = pk_mode ? p_res_id : c_res_id;
  assign r_prim   = pk_mode ? p_res_prim : c_res_prim;
  assign r_t      = pk_mode ? p_res_t : c_res_t;
  assign r_u      = pk_mode ? p_res_u : c_res_u;
  assign r_v      = pk_mode ? p_res_v : c_res_v;
  assign r_status = pk_mode ? p_res_status : c_res_status;
  assign r_ctr    = pk_mode ? p_res_ctr : c_res_ctr;

  // ---- memory port: round robin over core, hit writes, ray fetches ----
  logic       arb_valid;
  logic [1:0] arb_idx;
  // the traversal side: the core's slots, or the packet engine's
  logic        t_req_valid, t_req_we;
  logic [31:0] t_req_addr;
  logic [7:0]  t_req_size, t_req_tag;
  logic [127:0] t_req_wdata;
  assign t_req_valid = pk_mode ? p_req_valid : c_req_valid;
  assign t_req_we    = pk_mode ? p_req_we : c_req_we;
  assign t_req_addr  = pk_mode ? p_req_addr : c_req_addr;
  assign t_req_size  = pk_mode ? p_req_size : c_req_size;
  assign t_req_tag   = pk_mode ? 8'(p_req_tag) : 8'(c_req_tag);
  assign t_req_wdata = pk_mode ? p_req_wdata : {64'b0, c_req_wdata};
  rt_rr_arb #(.N (3)) u_mem_arb (
    .clk_i (clk_i), .rst_ni (rst_ni), .req_i ({fetch_req, write_req, t_req_valid}),
    .advance_i (mem_req_ready_i), .valid_o (arb_valid), .idx_o (arb_idx)
  );
  logic gnt_core, gnt_write, gnt_fetch;
  assign gnt_core  = arb_valid && mem_req_ready_i && arb_idx == 2'd0;
  assign gnt_write = arb_valid && mem_req_ready_i && arb_idx == 2'd1;
  assign gnt_fetch = arb_valid && mem_req_ready_i && arb_idx == 2'd2;
  assign c_req_ready = mem_req_ready_i && arb_valid && arb_idx == 2'd0;

  always_comb begin
    mem_req_valid_o = arb_valid;
    mem_req_addr_o  = t_req_addr;
    mem_req_size_o  = t_req_size;
    mem_req_tag_o   = t_req_tag;
    mem_req_we_o    = t_req_we;
    mem_req_wdata_o = {128'b0, t_req_wdata};
    if (arb_idx == 2'd1) begin
      mem_req_addr_o  = hit_base_q + {res_id_q[26:0], 5'b0};
      mem_req_size_o  = 8'(rt_regs_pkg::HitBytes);
      mem_req_tag_o   = {2'b11, 6'(free_wr)};
      mem_req_we_o    = 1'b1;
      mem_req_wdata_o = res_rec_q;
    end else if (arb_idx == 2'd2) begin
      mem_req_addr_o  = ray_base_q + {fetch_idx_q[26:0], 5'b0};
      mem_req_size_o  = 8'(rt_regs_pkg::RayBytes);
      mem_req_tag_o   = {2'b10, 6'(free_ent)};
      mem_req_we_o    = 1'b0;
      mem_req_wdata_o = '0;
    end
  end

  assign mem_rsp_ready_o = 1'b1;
  assign c_rsp_valid = mem_rsp_valid_i && !mem_rsp_tag_i[7] && !pk_mode;
  assign p_rsp_valid = mem_rsp_valid_i && !mem_rsp_tag_i[7] && pk_mode;
  logic rsp_fetch, rsp_write;
  assign rsp_fetch = mem_rsp_valid_i && mem_rsp_tag_i[7:6] == 2'b10;
  assign rsp_write = mem_rsp_valid_i && mem_rsp_tag_i[7:6] == 2'b11;

  // the address of each core slot's request in flight, for ERR_ADDR
  logic [31:0] core_addr_q [NumSlots];
  always_ff @(posedge clk_i) begin
    if (gnt_core) core_addr_q[t_req_tag[CoreTagW-1:0]] <= t_req_addr;
  end

  // ---- launch engine and CSR state ----
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {busy_q, done_q, irq_q, irq_en_q, err_q, ray_err_seen_q, mem_err_seen_q} <= '0;
      {mode_q, node_base_q, node_count_q, tri_base_q, tri_count_q} <= '0;
      {ray_base_q, ray_count_q, hit_base_q, spill_base_q, spill_stride_q} <= '0;
      stack_onchip_q   <= 32'd8;
      stack_capacity_q <= 32'd256;
      max_visits_q     <= 32'd1048576;
      pass_switch_q    <= 32'd2;
      {err_status_q, err_ray_q, err_addr_q, err_unit_q} <= '0;
      {cycles_q, mem_reqs_q, rd_bytes_q, wr_bytes_q, fetch_idx_q, retired_q} <= '0;
      ent_pend_q  <= '0;
      ent_ready_q <= '0;
      ent_fail_q  <= '0;
      take_idx_q  <= '0;
      res_buf_q <= 1'b0;
      wr_busy_q <= '0;
    end else begin
      // configuration writes, ignored during a launch
      if (csr_write && !busy_q) begin
        unique case (csr_addr_i)
          rt_regs_pkg::RegIrqEnable:     irq_en_q         <= csr_wdata_i[0];
          // MODE: exec 1 (packets, with the width code) only when the engine is built
          rt_regs_pkg::RegMode:          mode_q           <= mode_wr;
          rt_regs_pkg::RegNodeBase:      node_base_q      <= csr_wdata_i;
          rt_regs_pkg::RegNodeCount:     node_count_q     <= csr_wdata_i;
          rt_regs_pkg::RegTriBase:       tri_base_q       <= csr_wdata_i;
          rt_regs_pkg::RegTriCount:      tri_count_q      <= csr_wdata_i;
          rt_regs_pkg::RegRayBase:       ray_base_q       <= csr_wdata_i;
          rt_regs_pkg::RegRayCount:      ray_count_q      <= csr_wdata_i;
          rt_regs_pkg::RegHitBase:       hit_base_q       <= csr_wdata_i;
          rt_regs_pkg::RegSpillBase:     spill_base_q     <= csr_wdata_i;
          rt_regs_pkg::RegSpillStride:   spill_stride_q   <= csr_wdata_i;
          rt_regs_pkg::RegStackOnchip:   stack_onchip_q   <= csr_wdata_i;
          rt_regs_pkg::RegStackCapacity: stack_capacity_q <= csr_wdata_i;
          rt_regs_pkg::RegMaxVisits:     max_visits_q     <= csr_wdata_i;
          rt_regs_pkg::RegPassSwitch:    pass_switch_q    <= {24'b0, csr_wdata_i[7:0]};
          default: ;
        endcase
      end
      if (csr_write && csr_addr_i == rt_regs_pkg::RegCtrl &&
          csr_wdata_i[rt_regs_pkg::CtrlIrqAck]) begin
        irq_q <= 1'b0;
      end
      if (clear) begin
        {cycles_q, mem_reqs_q, rd_bytes_q, wr_bytes_q} <= '0;
        {err_status_q, err_ray_q, err_addr_q, err_unit_q} <= '0;
        {err_q, ray_err_seen_q, mem_err_seen_q} <= '0;
      end
      if (start) begin
        busy_q      <= 1'b1;
        done_q      <= 1'b0;
        fetch_idx_q <= '0;
        retired_q   <= '0;
        take_idx_q  <= '0;
      end

      if (busy_q) cycles_q <= cycles_q + 32'd1;
      if (arb_valid && mem_req_ready_i) begin
        mem_reqs_q <= mem_reqs_q + 32'd1;
        if (mem_req_we_o) wr_bytes_q <= wr_bytes_q + 32'(mem_req_size_o);
        else rd_bytes_q <= rd_bytes_q + 32'(mem_req_size_o);
      end

      // ray fetches
      if (gnt_fetch) begin
        ent_pend_q[free_ent]  <= 1'b1;
        ent_id_q[free_ent]    <= fetch_idx_q;
        ent_addr_q[free_ent]  <= mem_req_addr_o;
        fetch_idx_q           <= fetch_idx_q + 32'd1;
      end
      if (rsp_fetch) begin
        ent_ray_q[256*mem_rsp_tag_i[EntW-1:0] +: 256] <= mem_rsp_data_i[255:0];
        ent_pend_q[mem_rsp_tag_i[EntW-1:0]]  <= 1'b0;
        ent_ready_q[mem_rsp_tag_i[EntW-1:0]] <= !mem_rsp_err_i;
        ent_fail_q[mem_rsp_tag_i[EntW-1:0]]  <= mem_rsp_err_i && by_order;
      end
      if (ray_taken) begin
        ent_ready_q[ready_ent] <= 1'b0;
        ent_fail_q[ready_ent]  <= 1'b0;
        take_idx_q <= take_idx_q + 32'd1;
      end

      // results into hit records
      if (r_valid && c_res_ready) begin
        res_buf_q <= 1'b1;
        res_id_q  <= r_id;
        res_rec_q <= {r_ctr.tri_tests, r_ctr.leaves, r_ctr.nodes,
                      rt_pkg::hit_flags(r_hit, r_status), r_prim, r_v, r_u, r_t};
        if (r_status != rt_pkg::StatusOk && !ray_err_seen_q) begin
          ray_err_seen_q <= 1'b1;
          err_status_q   <= {28'b0, r_status};
          err_ray_q      <= r_id;
          err_q          <= 1'b1;
        end
      end
      if (gnt_write) begin
        res_buf_q          <= 1'b0;
        wr_busy_q[free_wr] <= 1'b1;
        wr_addr_q[free_wr] <= mem_req_addr_o;
      end
      if (rsp_write) wr_busy_q[mem_rsp_tag_i[WrW-1:0]] <= 1'b0;

      // a ray retires when its hit record is written, or when it could not
      // be read
      if (rsp_write || (rsp_fetch && mem_rsp_err_i)) retired_q <= retired_q + 32'd1;

      // the first failed access
      if (mem_rsp_valid_i && mem_rsp_err_i && !mem_err_seen_q) begin
        mem_err_seen_q <= 1'b1;
        err_q          <= 1'b1;
        if (!mem_rsp_tag_i[7]) begin
          err_addr_q <= core_addr_q[mem_rsp_tag_i[CoreTagW-1:0]];
          err_unit_q <= rt_regs_pkg::UnitTraversal;
        end else if (!mem_rsp_tag_i[6]) begin
          err_addr_q <= ent_addr_q[mem_rsp_tag_i[EntW-1:0]];
          err_unit_q <= rt_regs_pkg::UnitRayFetch;
        end else begin
          err_addr_q <= wr_addr_q[mem_rsp_tag_i[WrW-1:0]];
          err_unit_q <= rt_regs_pkg::UnitHitWrite;
        end
      end

      // completion
      if (busy_q && !start && retired_q == ray_count_q) begin
        busy_q <= 1'b0;
        done_q <= 1'b1;
        if (irq_en_q) irq_q <= 1'b1;
      end
    end
  end

  // ---- CSR reads ----
  // The read mux works only while the CPU drives the port (csr_rdata_o is
  // zero otherwise), so a simulator skips it in the cycles between accesses.
  logic known, read_only;
  always_comb begin
    csr_rdata_o = '0;
    known       = 1'b1;
    read_only   = 1'b0;
    if (csr_valid_i) begin
      unique case (csr_addr_i)
        rt_regs_pkg::RegId:            begin csr_rdata_o = rt_regs_pkg::IdValue; read_only = 1'b1; end
        rt_regs_pkg::RegVersion:       begin csr_rdata_o = rt_regs_pkg::VersionValue; read_only = 1'b1; end
        rt_regs_pkg::RegCtrl:          csr_rdata_o = '0;
        rt_regs_pkg::RegStatus: begin
          csr_rdata_o[rt_regs_pkg::StatusBusy]  = busy_q;
          csr_rdata_o[rt_regs_pkg::StatusDone]  = done_q;
          csr_rdata_o[rt_regs_pkg::StatusError] = err_q;
          read_only = 1'b1;
        end
        rt_regs_pkg::RegIrqEnable:     csr_rdata_o = {31'b0, irq_en_q};
        rt_regs_pkg::RegMode:          csr_rdata_o = mode_q;
        rt_regs_pkg::RegNodeBase:      csr_rdata_o = node_base_q;
        rt_regs_pkg::RegNodeCount:     csr_rdata_o = node_count_q;
        rt_regs_pkg::RegTriBase:       csr_rdata_o = tri_base_q;
        rt_regs_pkg::RegTriCount:      csr_rdata_o = tri_count_q;
        rt_regs_pkg::RegRayBase:       csr_rdata_o = ray_base_q;
        rt_regs_pkg::RegRayCount:      csr_rdata_o = ray_count_q;
        rt_regs_pkg::RegHitBase:       csr_rdata_o = hit_base_q;
        rt_regs_pkg::RegSpillBase:     csr_rdata_o = spill_base_q;
        rt_regs_pkg::RegSpillStride:   csr_rdata_o = spill_stride_q;
        rt_regs_pkg::RegStackOnchip:   csr_rdata_o = stack_onchip_q;
        rt_regs_pkg::RegStackCapacity: csr_rdata_o = stack_capacity_q;
        rt_regs_pkg::RegMaxVisits:     csr_rdata_o = max_visits_q;
        rt_regs_pkg::RegPassSwitch:    csr_rdata_o = pass_switch_q;
        rt_regs_pkg::RegErrStatus:     begin csr_rdata_o = err_status_q; read_only = 1'b1; end
        rt_regs_pkg::RegErrRay:        begin csr_rdata_o = err_ray_q; read_only = 1'b1; end
        rt_regs_pkg::RegErrAddr:       begin csr_rdata_o = err_addr_q; read_only = 1'b1; end
        rt_regs_pkg::RegErrUnit:       begin csr_rdata_o = err_unit_q; read_only = 1'b1; end
        rt_regs_pkg::RegCycles:        begin csr_rdata_o = cycles_q; read_only = 1'b1; end
        rt_regs_pkg::RegRays:          begin csr_rdata_o = pk_mode ? p_stat_rays : c_stat_rays; read_only = 1'b1; end
        rt_regs_pkg::RegErrors:        begin csr_rdata_o = pk_mode ? p_stat_errors : c_stat_errors; read_only = 1'b1; end
        rt_regs_pkg::RegBoxBusy:       begin csr_rdata_o = pk_mode ? p_stat_exec[127:96] : c_box_busy; read_only = 1'b1; end
        rt_regs_pkg::RegTriBusy:       begin csr_rdata_o = pk_mode ? p_stat_exec[191:160] : c_tri_busy; read_only = 1'b1; end
        rt_regs_pkg::RegMemReqs:       begin csr_rdata_o = mem_reqs_q; read_only = 1'b1; end
        rt_regs_pkg::RegMemReadBytes:  begin csr_rdata_o = rd_bytes_q; read_only = 1'b1; end
        rt_regs_pkg::RegMemWriteBytes: begin csr_rdata_o = wr_bytes_q; read_only = 1'b1; end
        // The execution-scheme counters: the packet engine's own, or those of
        // the independent slots, where a node fetch serves one ray and a
        // unit issue carries one test (one lane).
        rt_regs_pkg::RegExecNodeFetches: begin csr_rdata_o = pk_mode ? p_stat_exec[31:0] : c_stat_ctr[31:0]; read_only = 1'b1; end
        rt_regs_pkg::RegExecLeafVisits:  begin csr_rdata_o = pk_mode ? p_stat_exec[63:32] : c_stat_ctr[63:32]; read_only = 1'b1; end
        rt_regs_pkg::RegExecTriFetches:  begin csr_rdata_o = pk_mode ? p_stat_exec[95:64] : c_stat_ctr[127:96]; read_only = 1'b1; end
        rt_regs_pkg::RegExecBoxIssues:   begin csr_rdata_o = pk_mode ? p_stat_exec[127:96] : c_box_busy; read_only = 1'b1; end
        rt_regs_pkg::RegExecBoxUseful:   begin csr_rdata_o = pk_mode ? p_stat_exec[159:128] : c_stat_ctr[95:64]; read_only = 1'b1; end
        rt_regs_pkg::RegExecTriIssues:   begin csr_rdata_o = pk_mode ? p_stat_exec[191:160] : c_tri_busy; read_only = 1'b1; end
        rt_regs_pkg::RegExecTriUseful:   begin csr_rdata_o = pk_mode ? p_stat_exec[223:192] : c_stat_ctr[127:96]; read_only = 1'b1; end
        rt_regs_pkg::RegExecPackets:     begin csr_rdata_o = pk_mode ? p_stat_exec[255:224] : '0; read_only = 1'b1; end
        // the lanes of the engine the mode selects (the core's units have one)
        rt_regs_pkg::RegLanes: begin
          csr_rdata_o = 32'(SlotStats != 0) << rt_regs_pkg::LanesSlotStats |
                        32'(NumSlots) << rt_regs_pkg::LanesSlotsShift |
                        32'(pk_mode ? TriLanes : 1) << rt_regs_pkg::LanesTriShift |
                        32'(pk_mode ? BoxLanes : 1) << rt_regs_pkg::LanesBoxShift;
          read_only   = 1'b1;
        end
        rt_regs_pkg::RegUnits: begin
          csr_rdata_o = 32'(TriUnits) << rt_regs_pkg::UnitsTriShift |
                        32'(BoxUnits) << rt_regs_pkg::UnitsBoxShift;
          read_only   = 1'b1;
        end
        default: begin
          known = 1'b0;
          if (csr_addr_i >= rt_regs_pkg::RegCtrBase &&
              csr_addr_i < rt_regs_pkg::RegCtrBase + 12'(4 * rt_pkg::TravCounters)) begin
            csr_rdata_o = pk_mode ? p_stat_ctr[32 * 32'(csr_addr_i[5:2]) +: 32]
                                  : c_stat_ctr[32 * 32'(csr_addr_i[5:2]) +: 32];
            known       = 1'b1;
            read_only   = 1'b1;
          end
          if (csr_addr_i >= rt_regs_pkg::RegSlotsBase &&
              csr_addr_i < rt_regs_pkg::RegSlotsBase + 4 * rt_regs_pkg::RegSlotsCount) begin
            csr_rdata_o = c_stat_slots[32 * 32'(csr_addr_i[4:2]) +: 32];
            known       = 1'b1;
            read_only   = 1'b1;
          end
          if (csr_addr_i >= rt_regs_pkg::RegStencilBase &&
              csr_addr_i < rt_regs_pkg::RegStencilBase + 4 * rt_regs_pkg::RegStencilCount) begin
            csr_rdata_o = c_stat_stencil[32 * 32'(csr_addr_i[5:2]) +: 32];
            known       = 1'b1;
            read_only   = 1'b1;
          end
        end
      endcase
    end
  end
  assign csr_err_o = csr_valid_i &&
                     (!known || csr_addr_i[1:0] != 2'b00 || (csr_we_i && read_only));
  assign irq_o  = irq_q;
  assign busy_o = busy_q;

  /* verilator lint_off UNUSEDSIGNAL */
  logic unused;
  /* verilator lint_on UNUSEDSIGNAL */
  assign unused = ^{c_busy, mem_rsp_tag_i[5:0], r_ctr[32*rt_pkg::TravCounters-1:128], r_ctr.box_tests, mode_q.reserved_hi, p_busy, mode_q.reserved_lo, pass_switch_q[31:8],
                    stack_onchip_q[31:8], stack_capacity_q[31:16], res_id_q[31:27],
                    fetch_idx_q[31:27]};
endmodule
