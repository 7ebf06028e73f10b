// rt_packet_core: the packet engine (docs/execution-schemes.md, packet:W).
// NumPackets packet slots (rt_trav_packet), each traversing a packet of up to
// MaxW rays, share BoxLanes box units, TriLanes triangle units and one memory
// port through round-robin arbiters. A box issue carries one lane group of
// one packet (up to BoxLanes rays tested against one child box, one ray per
// unit); a triangle issue carries up to TriLanes rays against one triangle.
// The engine has its own ray set-up unit and tmax multiplier; rt_accel
// feeds it under MODE exec 1 and leaves its clock stopped otherwise
// (enable_i), so the independent-slot core's launches do not see it.
//
// Rays arrive in launch order, each with `last` on the final ray of its
// group of W (or of the launch); a ray the launch engine could not read
// arrives as a hole (no ray, its position only), so a packet holds the rays
// of its group that were read, in order, as the golden engine forms it.
// The lowest idle packet slot takes the next group.
//
// Memory port as rt_trav_core's (tag: the packet slot), with 16 bytes of
// write data: packet slot p spills its stack entries at cfg_spill_base_i +
// 2 p cfg_spill_stride_i + 16 i (it uses the spill areas of two slots, so
// 2 NumPackets must not exceed the slots the firmware sizes the area for),
// each access the entry's cfg_entry_bytes_i bytes.
module rt_packet_core #(
  parameter int unsigned NumPackets = 2,
  parameter int unsigned MaxW       = 16,
  parameter int unsigned BoxLanes   = 1,
  parameter int unsigned TriLanes   = 1,
  parameter int unsigned StackDepth = 8,
  localparam int unsigned TagW  = (NumPackets > 1) ? $clog2(NumPackets) : 1,
  localparam int unsigned LaneW = $clog2(MaxW),
  localparam int unsigned BGW   = (MaxW / BoxLanes > 1) ? $clog2(MaxW / BoxLanes) : 1,
  localparam int unsigned TGW   = (MaxW / TriLanes > 1) ? $clog2(MaxW / TriLanes) : 1
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic            enable_i,           // packet launches: the engine's clock runs

  input  logic [31:0]     cfg_node_base_i,
  input  logic [31:0]     cfg_tri_base_i,
  input  logic [31:0]     cfg_node_count_i,
  input  logic [31:0]     cfg_tri_count_i,
  input  logic            cfg_arity4_i,
  input  rt_pkg::trav_scheme_e cfg_scheme_i,
  input  logic [3:0]      cfg_short_k_i,
  input  logic [7:0]      cfg_stack_onchip_i,
  input  logic [15:0]     cfg_stack_capacity_i,
  input  logic [31:0]     cfg_spill_base_i,
  input  logic [31:0]     cfg_spill_stride_i,
  input  logic            cfg_any_hit_i,
  input  logic [31:0]     cfg_max_visits_i,
  input  logic [7:0]      cfg_entry_bytes_i,  // 8 + W/8

  input  logic            ray_valid_i,
  output logic            ray_ready_o,
  input  logic            ray_hole_i,         // a position without a ray
  input  logic            ray_last_i,         // the last position of its packet
  input  logic [31:0]     ray_id_i,
  input  logic [95:0]     ray_org_i,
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
  output logic [127:0]    mem_req_wdata_o,
  input  logic            mem_rsp_valid_i,
  output logic            mem_rsp_ready_o,    // always 1, as rt_trav_core's
  input  logic [TagW-1:0] mem_rsp_tag_i,
  input  logic            mem_rsp_err_i,
  input  logic [1023:0]   mem_rsp_data_i,

  input  logic            stat_clear_i,
  // launch counters as rt_trav_core's stat_ctr_o, except restarts (the
  // packets' returns to the root), max_depth (the deepest packet stack) and
  // the stack bytes (the packets' entries)
  output rt_pkg::trav_ctr_t stat_ctr_o,
  // node fetches, leaf visits, triangle fetches, box issues, box useful,
  // triangle issues, triangle useful, packets (32 bits each)
  output logic [255:0]    stat_exec_o,
  output logic [31:0]     stat_rays_o,
  output logic [31:0]     stat_errors_o,
  output logic            busy_o
);
  localparam int unsigned P = NumPackets;

  // The engine's clock runs in packet launches and in reset.
  logic clk;
  rt_clk_gate u_gate (.clk_i (clk_i), .en_i (enable_i || !rst_ni), .clk_o (clk));

  // ---- per-slot signals ----
  logic [P-1:0] p_idle, p_open, p_close, p_ld, p_init;
  logic [P-1:0] p_mem_req, p_mem_gnt, p_mem_we, p_mem_rsp;
  logic [P-1:0] p_box_req, p_box_gnt, p_box_rsp, p_tri_req, p_tri_gnt, p_tri_rsp;
  logic [P-1:0] p_res_valid, p_res_ack, p_res_last;
  rt_pkg::mem_kind_e p_mem_kind [P];
  logic [31:0]  p_mem_index [P];
  logic [127:0] p_mem_wdata [P];
  logic [191:0] p_box_pair [P];
  logic [1:0]   p_box_k [P];
  logic [BGW-1:0] p_box_g [P];
  logic [BoxLanes-1:0] p_box_lane [P];
  logic [96*BoxLanes-1:0] p_box_org [P];
  logic [96*BoxLanes-1:0] p_box_inv [P];
  logic [32*BoxLanes-1:0] p_box_tmin [P];
  logic [32*BoxLanes-1:0] p_box_tmax [P];
  logic [287:0] p_tri_vert [P];
  logic [31:0]  p_tri_prim [P];
  logic [TGW-1:0] p_tri_g [P];
  logic [TriLanes-1:0] p_tri_lane [P];
  logic [96*TriLanes-1:0] p_tri_org [P];
  logic [6*TriLanes-1:0]  p_tri_k [P];
  logic [96*TriLanes-1:0] p_tri_shear [P];
  logic [32*TriLanes-1:0] p_tri_tmin [P];
  logic [32*TriLanes-1:0] p_tri_tmax [P];
  logic [31:0]  p_res_id [P];
  rt_pkg::trav_status_e p_res_status [P];
  logic         p_res_hit [P];
  logic [31:0]  p_res_prim [P];
  logic [31:0]  p_res_t [P];
  logic [31:0]  p_res_u [P];
  logic [31:0]  p_res_v [P];
  // each packet slot's rt_pkg::trav_ctr_t (yosys 0.23 drops an array of structs' drivers)
  logic [32*rt_pkg::TravCounters-1:0] p_res_ctr [P];
  logic [415:0] p_pkt_ctr [P];

  // ---- forming packets: the group being received goes to form_q ----
  logic            form_valid_q;
  logic [TagW-1:0] form_q, free_idx, form_slot;
  logic [LaneW:0]  form_n_q;
  /* verilator tracing_off */
  always_comb begin
    free_idx = '0;
    for (int i = P - 1; i >= 0; i--) begin
      if (p_idle[i]) free_idx = TagW'(i);
    end
  end
  /* verilator tracing_on */
  assign ray_ready_o = form_valid_q || (|p_idle);
  assign form_slot   = form_valid_q ? form_q : free_idx;
  logic take, take_ray;
  assign take     = ray_valid_i && ray_ready_o;
  assign take_ray = take && !ray_hole_i;
  always_comb begin
    p_open  = '0;
    p_close = '0;
    if (take && !form_valid_q) p_open[free_idx] = 1'b1;
    if (take && ray_last_i) p_close[form_slot] = 1'b1;
  end
  logic [LaneW:0] close_n;
  assign close_n = form_n_q + (LaneW+1)'(take_ray);
  always_ff @(posedge clk or negedge rst_ni) begin
    if (!rst_ni) begin
      form_valid_q <= 1'b0;
      form_q       <= '0;
      form_n_q     <= '0;
    end else if (take) begin
      form_valid_q <= !ray_last_i;
      form_q       <= form_slot;
      form_n_q     <= ray_last_i ? '0 : close_n;
    end
  end

  // the ray set-up unit, then the first tmax product
  logic            su_valid;
  logic [TagW-1:0] su_slot;
  logic [LaneW-1:0] su_lane;
  logic [31:0]     su_id, su_tmin, su_tmax;
  logic [95:0]     su_org, su_inv, su_shear;
  logic [5:0]      su_k;
  rt_ray_setup #(.TagW (TagW + LaneW + 32)) u_setup (
    .clk_i (clk), .rst_ni (rst_ni), .valid_i (take_ray),
    .tag_i ({form_slot, form_n_q[LaneW-1:0], ray_id_i}),
    .org_i (ray_org_i), .dir_i (ray_dir_i), .tmin_i (ray_tmin_i), .tmax_i (ray_tmax_i),
    .valid_o (su_valid), .tag_o ({su_slot, su_lane, su_id}), .org_o (su_org),
    .inv_dir_o (su_inv), .tmin_o (su_tmin), .tmax_o (su_tmax), .k_o (su_k), .shear_o (su_shear)
  );
  logic            in_valid;
  logic [31:0]     in_tmax_s;
  logic [TagW-1:0] in_slot;
  logic [LaneW-1:0] in_lane;
  rt_fp_mul u_init_mul (
    .clk_i (clk), .rst_ni (rst_ni), .valid_i (su_valid), .a_i (su_tmax),
    .b_i (rt_pkg::BoxRobustScale), .valid_o (in_valid), .result_o (in_tmax_s)
  );
  rt_delay #(.Width (TagW + LaneW), .Depth (rt_pkg::FpMulLatency)) u_init_tag (
    .clk_i (clk), .valid_i (su_valid), .d_i ({su_slot, su_lane}), .q_o ({in_slot, in_lane})
  );
  always_comb begin
    p_ld   = '0;
    p_init = '0;
    if (su_valid) p_ld[su_slot] = 1'b1;
    if (in_valid) p_init[in_slot] = 1'b1;
  end

  // ---- arbiters ----
  logic            mem_valid, box_valid, tri_valid, res_valid;
  logic [TagW-1:0] mem_idx, box_idx, tri_idx, res_idx;
  rt_rr_arb #(.N (P)) u_mem_arb (
    .clk_i (clk), .rst_ni (rst_ni), .req_i (p_mem_req), .advance_i (mem_req_ready_i),
    .valid_o (mem_valid), .idx_o (mem_idx)
  );
  rt_rr_arb #(.N (P)) u_box_arb (
    .clk_i (clk), .rst_ni (rst_ni), .req_i (p_box_req), .advance_i (1'b1),
    .valid_o (box_valid), .idx_o (box_idx)
  );
  rt_rr_arb #(.N (P)) u_tri_arb (
    .clk_i (clk), .rst_ni (rst_ni), .req_i (p_tri_req), .advance_i (1'b1),
    .valid_o (tri_valid), .idx_o (tri_idx)
  );
  rt_rr_arb #(.N (P)) u_res_arb (
    .clk_i (clk), .rst_ni (rst_ni), .req_i (p_res_valid), .advance_i (res_ready_i),
    .valid_o (res_valid), .idx_o (res_idx)
  );
  always_comb begin
    p_mem_gnt = '0;
    p_box_gnt = '0;
    p_tri_gnt = '0;
    p_res_ack = '0;
    if (mem_valid && mem_req_ready_i) p_mem_gnt[mem_idx] = 1'b1;
    if (box_valid) p_box_gnt[box_idx] = 1'b1;
    if (tri_valid) p_tri_gnt[tri_idx] = 1'b1;
    if (res_valid && res_ready_i) p_res_ack[res_idx] = 1'b1;
  end

  // ---- memory port ----
  /* verilator tracing_off */
  always_comb begin
    logic [31:0] ix;
    ix = p_mem_index[mem_idx];
    unique case (p_mem_kind[mem_idx])
      rt_pkg::MemTri: begin
        mem_req_addr_o = cfg_tri_base_i + ix * 32'd48;
        mem_req_size_o = 8'd48;
      end
      rt_pkg::MemStack: begin
        mem_req_addr_o = cfg_spill_base_i + 32'(mem_idx) * 32'd2 * cfg_spill_stride_i + {ix[27:0], 4'b0};
        mem_req_size_o = cfg_entry_bytes_i;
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
  assign mem_req_we_o    = p_mem_we[mem_idx];
  assign mem_req_wdata_o = p_mem_wdata[mem_idx];
  assign mem_rsp_ready_o = 1'b1;
  always_comb begin
    p_mem_rsp = '0;
    if (mem_rsp_valid_i) p_mem_rsp[mem_rsp_tag_i] = 1'b1;
  end

  // ---- box lanes: BoxLanes units, lane l tests ray g BoxLanes + l ----
  localparam int unsigned BTagW = TagW + 2 + BGW + BoxLanes;
  logic [BoxLanes-1:0] bl_hit;
  logic [32*BoxLanes-1:0] bl_tnear;
  logic [BoxLanes-1:0] b_lane;
  assign b_lane = p_box_lane[box_idx];
  logic [rt_pkg::BoxLatency:0] b_v;
  rt_valid_pipe #(.Latency (rt_pkg::BoxLatency)) u_box_v (
    .clk_i (clk), .rst_ni (rst_ni), .valid_i (box_valid), .v_o (b_v)
  );
  logic [BTagW-1:0] b_tag;
  rt_delay #(.Width (BTagW), .Depth (rt_pkg::BoxLatency), .Ring (1'b1)) u_box_tag (
    .clk_i (clk), .valid_i (box_valid),
    .d_i ({box_idx, p_box_k[box_idx], p_box_g[box_idx], b_lane}), .q_o (b_tag)
  );
  for (genvar l = 0; l < BoxLanes; l++) begin : g_box_lane
    logic v_o;
    /* verilator lint_off PINCONNECTEMPTY */
    rt_box_unit u_box (
      .clk_i     (clk),
      .rst_ni    (rst_ni),
      .valid_i   (box_valid && b_lane[l]),
      .org_i     (p_box_org[box_idx][96*l +: 96]),
      .inv_dir_i (p_box_inv[box_idx][96*l +: 96]),
      .tmin_i    (p_box_tmin[box_idx][32*l +: 32]),
      .tmax_i    (p_box_tmax[box_idx][32*l +: 32]),
      .lo_i      (p_box_pair[box_idx][95:0]),
      .hi_i      (p_box_pair[box_idx][191:96]),
      .valid_o   (v_o),
      .hit_o     (bl_hit[l]),
      .tnear_o   (bl_tnear[32*l +: 32]),
      .tfar_o    ()
    );
    /* verilator lint_on PINCONNECTEMPTY */
    /* verilator lint_off UNUSEDSIGNAL */
    logic unused_v;
    /* verilator lint_on UNUSEDSIGNAL */
    assign unused_v = v_o;
  end
  logic [TagW-1:0] b_rsp_slot;
  logic [1:0]      b_rsp_k;
  logic [BGW-1:0]  b_rsp_g;
  logic [BoxLanes-1:0] b_rsp_lane;
  assign {b_rsp_slot, b_rsp_k, b_rsp_g, b_rsp_lane} = b_tag;
  always_comb begin
    p_box_rsp = '0;
    if (b_v[rt_pkg::BoxLatency]) p_box_rsp[b_rsp_slot] = 1'b1;
  end

  // ---- triangle lanes ----
  localparam int unsigned TTagW = TagW + 32 + TGW + TriLanes;
  logic [TriLanes-1:0] tl_hit;
  logic [32*TriLanes-1:0] tl_t, tl_u, tl_v;
  logic [TriLanes-1:0] t_lane;
  assign t_lane = p_tri_lane[tri_idx];
  logic [rt_pkg::TriLatency:0] t_v;
  rt_valid_pipe #(.Latency (rt_pkg::TriLatency)) u_tri_v (
    .clk_i (clk), .rst_ni (rst_ni), .valid_i (tri_valid), .v_o (t_v)
  );
  logic [TTagW-1:0] t_tag;
  rt_delay #(.Width (TTagW), .Depth (rt_pkg::TriLatency), .Ring (1'b1)) u_tri_tag (
    .clk_i (clk), .valid_i (tri_valid),
    .d_i ({tri_idx, p_tri_prim[tri_idx], p_tri_g[tri_idx], t_lane}), .q_o (t_tag)
  );
  for (genvar l = 0; l < TriLanes; l++) begin : g_tri_lane
    logic v_o;
    rt_tri_unit u_tri (
      .clk_i   (clk),
      .rst_ni  (rst_ni),
      .valid_i (tri_valid && t_lane[l]),
      .org_i   (p_tri_org[tri_idx][96*l +: 96]),
      .kx_i    (p_tri_k[tri_idx][6*l +: 2]),
      .ky_i    (p_tri_k[tri_idx][6*l+2 +: 2]),
      .kz_i    (p_tri_k[tri_idx][6*l+4 +: 2]),
      .sx_i    (p_tri_shear[tri_idx][96*l +: 32]),
      .sy_i    (p_tri_shear[tri_idx][96*l+32 +: 32]),
      .sz_i    (p_tri_shear[tri_idx][96*l+64 +: 32]),
      .tmin_i  (p_tri_tmin[tri_idx][32*l +: 32]),
      .tmax_i  (p_tri_tmax[tri_idx][32*l +: 32]),
      .vert_i  (p_tri_vert[tri_idx]),
      .valid_o (v_o),
      .hit_o   (tl_hit[l]),
      .t_o     (tl_t[32*l +: 32]),
      .u_o     (tl_u[32*l +: 32]),
      .v_o     (tl_v[32*l +: 32])
    );
    /* verilator lint_off UNUSEDSIGNAL */
    logic unused_v;
    /* verilator lint_on UNUSEDSIGNAL */
    assign unused_v = v_o;
  end
  logic [TagW-1:0] t_rsp_slot;
  logic [31:0]     t_rsp_prim;
  logic [TGW-1:0]  t_rsp_g;
  logic [TriLanes-1:0] t_rsp_lane;
  assign {t_rsp_slot, t_rsp_prim, t_rsp_g, t_rsp_lane} = t_tag;
  always_comb begin
    p_tri_rsp = '0;
    if (t_v[rt_pkg::TriLatency]) p_tri_rsp[t_rsp_slot] = 1'b1;
  end

  // ---- packet slots ----
  for (genvar s = 0; s < P; s++) begin : g_pkt
    rt_trav_packet #(
      .MaxW (MaxW), .BoxLanes (BoxLanes), .TriLanes (TriLanes), .StackDepth (StackDepth)
    ) u_pkt (
      .clk_i                (clk),
      .rst_ni               (rst_ni),
      .cfg_node_count_i     (cfg_node_count_i),
      .cfg_tri_count_i      (cfg_tri_count_i),
      .cfg_arity4_i         (cfg_arity4_i),
      .cfg_scheme_i         (cfg_scheme_i),
      .cfg_short_k_i        (cfg_short_k_i),
      .cfg_stack_onchip_i   (cfg_stack_onchip_i),
      .cfg_stack_capacity_i (cfg_stack_capacity_i),
      .cfg_any_hit_i        (cfg_any_hit_i),
      .cfg_max_visits_i     (cfg_max_visits_i),
      .cfg_entry_bytes_i    (cfg_entry_bytes_i),
      .idle_o               (p_idle[s]),
      .open_i               (p_open[s]),
      .close_i              (p_close[s]),
      .close_n_i            (close_n),
      .ld_i                 (p_ld[s]),
      .ld_lane_i            (su_lane),
      .ld_id_i              (su_id),
      .ld_org_i             (su_org),
      .ld_inv_i             (su_inv),
      .ld_tmin_i            (su_tmin),
      .ld_tmax_i            (su_tmax),
      .ld_k_i               (su_k),
      .ld_shear_i           (su_shear),
      .init_i               (p_init[s]),
      .init_lane_i          (in_lane),
      .init_tmax_s_i        (in_tmax_s),
      .mem_req_o            (p_mem_req[s]),
      .mem_gnt_i            (p_mem_gnt[s]),
      .mem_kind_o           (p_mem_kind[s]),
      .mem_index_o          (p_mem_index[s]),
      .mem_we_o             (p_mem_we[s]),
      .mem_wdata_o          (p_mem_wdata[s]),
      .mem_rsp_i            (p_mem_rsp[s]),
      .mem_err_i            (mem_rsp_err_i),
      .mem_data_i           (mem_rsp_data_i),
      .box_req_o            (p_box_req[s]),
      .box_gnt_i            (p_box_gnt[s]),
      .box_pair_o           (p_box_pair[s]),
      .box_k_o              (p_box_k[s]),
      .box_g_o              (p_box_g[s]),
      .box_lane_o           (p_box_lane[s]),
      .box_org_o            (p_box_org[s]),
      .box_inv_o            (p_box_inv[s]),
      .box_tmin_o           (p_box_tmin[s]),
      .box_tmax_o           (p_box_tmax[s]),
      .box_rsp_i            (p_box_rsp[s]),
      .box_rsp_k_i          (b_rsp_k),
      .box_rsp_g_i          (b_rsp_g),
      .box_rsp_lane_i       (b_rsp_lane),
      .box_rsp_hit_i        (bl_hit),
      .box_rsp_tnear_i      (bl_tnear),
      .tri_req_o            (p_tri_req[s]),
      .tri_gnt_i            (p_tri_gnt[s]),
      .tri_vert_o           (p_tri_vert[s]),
      .tri_prim_o           (p_tri_prim[s]),
      .tri_g_o              (p_tri_g[s]),
      .tri_lane_o           (p_tri_lane[s]),
      .tri_org_o            (p_tri_org[s]),
      .tri_k_o              (p_tri_k[s]),
      .tri_shear_o          (p_tri_shear[s]),
      .tri_tmin_o           (p_tri_tmin[s]),
      .tri_tmax_o           (p_tri_tmax[s]),
      .tri_rsp_i            (p_tri_rsp[s]),
      .tri_rsp_prim_i       (t_rsp_prim),
      .tri_rsp_g_i          (t_rsp_g),
      .tri_rsp_lane_i       (t_rsp_lane),
      .tri_rsp_hit_i        (tl_hit),
      .tri_rsp_t_i          (tl_t),
      .tri_rsp_u_i          (tl_u),
      .tri_rsp_v_i          (tl_v),
      .res_valid_o          (p_res_valid[s]),
      .res_ack_i            (p_res_ack[s]),
      .res_last_o           (p_res_last[s]),
      .res_id_o             (p_res_id[s]),
      .res_status_o         (p_res_status[s]),
      .res_hit_o            (p_res_hit[s]),
      .res_prim_o           (p_res_prim[s]),
      .res_t_o              (p_res_t[s]),
      .res_u_o              (p_res_u[s]),
      .res_v_o              (p_res_v[s]),
      .res_ctr_o            (p_res_ctr[s]),
      .pkt_ctr_o            (p_pkt_ctr[s])
    );
  end

  // ---- result port ----
  assign res_valid_o  = res_valid;
  assign res_id_o     = p_res_id[res_idx];
  assign res_status_o = p_res_status[res_idx];
  assign res_hit_o    = p_res_hit[res_idx];
  assign res_prim_o   = p_res_prim[res_idx];
  assign res_t_o      = p_res_t[res_idx];
  assign res_u_o      = p_res_u[res_idx];
  assign res_v_o      = p_res_v[res_idx];
  assign res_ctr_o    = p_res_ctr[res_idx];

  // ---- launch counters: the rays' shares as each result is taken, the
  // packet's own counters with its last result ----
  rt_pkg::trav_ctr_t sum_q;
  logic [31:0] ex_q [8];
  logic [31:0] rays_q, errors_q;
  /* verilator tracing_off */
  always_ff @(posedge clk or negedge rst_ni) begin
    if (!rst_ni) begin
      sum_q <= '0;
      for (int i = 0; i < 8; i++) ex_q[i] <= '0;
      rays_q   <= '0;
      errors_q <= '0;
    end else if (stat_clear_i) begin
      sum_q <= '0;
      for (int i = 0; i < 8; i++) ex_q[i] <= '0;
      rays_q   <= '0;
      errors_q <= '0;
    end else if (res_valid && res_ready_i) begin
      logic [415:0] pc;
      pc = p_pkt_ctr[res_idx];
      // the ray's share: its visits and tests
      sum_q.nodes     <= sum_q.nodes + res_ctr_o.nodes;
      sum_q.leaves    <= sum_q.leaves + res_ctr_o.leaves;
      sum_q.box_tests <= sum_q.box_tests + res_ctr_o.box_tests;
      sum_q.tri_tests <= sum_q.tri_tests + res_ctr_o.tri_tests;
      rays_q <= rays_q + 32'd1;
      if (res_status_o != rt_pkg::StatusOk) errors_q <= errors_q + 32'd1;
      // the packet's restarts and stack traffic, with its last ray
      if (p_res_last[res_idx]) begin
        for (int i = 0; i < 7; i++) ex_q[i] <= ex_q[i] + pc[32*i +: 32];
        ex_q[7]  <= ex_q[7] + 32'd1;
        sum_q.restarts <= sum_q.restarts + pc[32*7 +: 32];
        if (pc[32*12 +: 32] > sum_q.max_depth) sum_q.max_depth <= pc[32*12 +: 32];
        sum_q.push_bytes  <= sum_q.push_bytes + pc[32*8 +: 32];
        sum_q.pop_bytes   <= sum_q.pop_bytes + pc[32*9 +: 32];
        sum_q.spill_bytes <= sum_q.spill_bytes + pc[32*10 +: 32];
        sum_q.fill_bytes  <= sum_q.fill_bytes + pc[32*11 +: 32];
      end
    end
  end
  /* verilator tracing_on */
  assign stat_ctr_o = sum_q;
  for (genvar i = 0; i < 8; i++) begin : g_ex
    assign stat_exec_o[32*i +: 32] = ex_q[i];
  end
  assign stat_rays_o   = rays_q;
  assign stat_errors_o = errors_q;
  assign busy_o        = !(&p_idle) || form_valid_q;
endmodule
