// rt_tri_unit: watertight ray-triangle test (Woop, Benthin and Wald 2013),
// one test per cycle, latency rt_pkg::TriLatency (36). The ray arrives set up
// (rt_ray_setup() in the C model): axis permutation kx, ky, kz and shear
// constants sx, sy, sz. The operations and their order are those of
// rt_tri_test() in rtl_model/cmodel/rt_isect.c:
//   a = v[kx] - org[kx], b = v[ky] - org[ky], c = v[kz] - org[kz]  per vertex
//   px = a - sx*c, py = b - sy*c, pz = sz*c
//   U = det2(px2, py1, py2, px1), V = det2(px0, py2, py0, px2),
//   W = det2(px1, py0, py1, px0)                  (exact-sign edge functions)
//   det = (U + V) + W, T = (U*pz0 + V*pz1) + W*pz2, rcp = 1 / det
//   t = T*rcp, u = V*rcp, v = W*rcp
//   n = (v1 - v0) x (v2 - v0)                   (zero-area guard, in parallel)
//   hit = U, V, W not of mixed signs, n != 0, det != 0, tmin <= t <= tmax
module rt_tri_unit (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             valid_i,
  input  logic [95:0]      org_i,      // {z, y, x}
  input  logic [1:0]       kx_i,
  input  logic [1:0]       ky_i,
  input  logic [1:0]       kz_i,
  input  logic [31:0]      sx_i,
  input  logic [31:0]      sy_i,
  input  logic [31:0]      sz_i,
  input  logic [31:0]      tmin_i,
  input  logic [31:0]      tmax_i,
  input  logic [287:0]     vert_i,     // vertex j, axis k at bits 32*(3j+k)
  output logic             valid_o,
  output logic             hit_o,
  output logic [31:0]      t_o,
  output logic [31:0]      u_o,
  output logic [31:0]      v_o
);
  localparam int unsigned LAdd  = rt_pkg::FpAddLatency;
  localparam int unsigned LMul  = rt_pkg::FpMulLatency;
  localparam int unsigned LDet2 = rt_pkg::FpDet2Latency;
  localparam int unsigned LDiv  = rt_pkg::FpDivLatency;
  localparam int unsigned LCmp  = rt_pkg::FpCmpLatency;
  // Cycle at which each step's inputs are ready.
  localparam int unsigned TShear = LAdd;
  localparam int unsigned TProj  = TShear + LMul;
  localparam int unsigned TEdge  = TProj + LAdd;
  localparam int unsigned TSum   = TEdge + LDet2;
  localparam int unsigned TRcp   = TSum + 2 * LAdd;
  localparam int unsigned TScale = TRcp + LDiv;
  localparam int unsigned TRange = TScale + LMul;

  // The valid tracker: vt[i] marks the operation that entered i cycles ago
  // (vt[0] = valid_i). Every operator and delay line takes its stages' valid
  // bits from it (ExtValid) instead of keeping copies of its own. Its reset
  // is synchronous: rt_pipe_gate runs the unit's clock through reset.
  logic [rt_pkg::TriLatency:0] vt;
  rt_valid_pipe #(.Latency (rt_pkg::TriLatency), .SyncReset (1'b1)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (vt)
  );

  // Component of a {z, y, x} vector selected by a 2-bit axis index (3 reads z).
  function automatic logic [1:0] comp(logic [1:0] axis);
    comp = (axis == 2'd3) ? 2'd2 : axis;
  endfunction

  // ---- translate: 3 vertices x 3 axes (x = kx, y = ky, z = kz) ----
  logic [31:0] rel [9];      // rel[3*vertex + 0..2] = a, b, c

  for (genvar j = 0; j < 3; j++) begin : g_vert
    for (genvar c = 0; c < 3; c++) begin : g_axis
      logic [1:0] axis;
      assign axis = (c == 0) ? kx_i : ((c == 1) ? ky_i : kz_i);
      rt_fp_add #(.ExtValid (1'b1)) u_sub (
        .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[0 +: LAdd+1]),
        .sub_i (1'b1),
        .a_i (vert_i[96*j + 32*comp(axis) +: 32]), .b_i (org_i[32*comp(axis) +: 32]),
        .valid_o (), .result_o (rel[3*j+c])
      );
    end
  end

  // ---- shear ----
  logic [31:0] sx_d, sy_d, sz_d;
  rt_delay #(.Width (96), .Depth (TShear), .ExtValid (1'b1)) u_dly_shear (
    .clk_i (clk_i), .valid_i (vt[0 +: TShear]), .d_i ({sx_i, sy_i, sz_i}), .q_o ({sx_d, sy_d, sz_d})
  );

  logic [31:0] px [3];
  logic [31:0] py [3];
  logic [31:0] pz [3];
  logic [31:0] sxc [3];
  logic [31:0] syc [3];
  logic [31:0] ab_x [3];
  logic [31:0] ab_y [3];

  for (genvar j = 0; j < 3; j++) begin : g_shear
    rt_fp_mul #(.ExtValid (1'b1)) u_mul_x (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TShear +: LMul+1]),
      .a_i (sx_d), .b_i (rel[3*j+2]), .valid_o (), .result_o (sxc[j])
    );
    rt_fp_mul #(.ExtValid (1'b1)) u_mul_y (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TShear +: LMul+1]),
      .a_i (sy_d), .b_i (rel[3*j+2]), .valid_o (), .result_o (syc[j])
    );
    rt_fp_mul #(.ExtValid (1'b1)) u_mul_z (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TShear +: LMul+1]),
      .a_i (sz_d), .b_i (rel[3*j+2]), .valid_o (), .result_o (pz[j])
    );
    rt_delay #(.Width (64), .Depth (LMul)) u_dly_ab (
      .clk_i (clk_i), .valid_i (vt[LAdd]), .d_i ({rel[3*j+0], rel[3*j+1]}), .q_o ({ab_x[j], ab_y[j]})
    );
    rt_fp_add #(.ExtValid (1'b1)) u_proj_x (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TProj +: LAdd+1]),
      .sub_i (1'b1),
      .a_i (ab_x[j]), .b_i (sxc[j]), .valid_o (), .result_o (px[j])
    );
    rt_fp_add #(.ExtValid (1'b1)) u_proj_y (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TProj +: LAdd+1]),
      .sub_i (1'b1),
      .a_i (ab_y[j]), .b_i (syc[j]), .valid_o (), .result_o (py[j])
    );
  end

  // ---- edge functions ----
  logic [31:0] edge_u, edge_v, edge_w;

  rt_fp_det2 #(.ExtValid (1'b1)) u_det_u (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TEdge +: LDet2+1]),
    .a_i (px[2]), .b_i (py[1]), .c_i (py[2]), .d_i (px[1]),
    .valid_o (), .result_o (edge_u)
  );
  rt_fp_det2 #(.ExtValid (1'b1)) u_det_v (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TEdge +: LDet2+1]),
    .a_i (px[0]), .b_i (py[2]), .c_i (py[0]), .d_i (px[2]),
    .valid_o (), .result_o (edge_v)
  );
  rt_fp_det2 #(.ExtValid (1'b1)) u_det_w (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TEdge +: LDet2+1]),
    .a_i (px[1]), .b_i (py[0]), .c_i (py[1]), .d_i (px[0]),
    .valid_o (), .result_o (edge_w)
  );

  // ---- determinant and scaled distance ----
  logic [95:0] pz_d;
  rt_delay #(.Width (96), .Depth (TEdge - TProj + LDet2), .ExtValid (1'b1)) u_dly_pz (
    .clk_i (clk_i), .valid_i (vt[TProj +: TEdge - TProj + LDet2]), .d_i ({pz[2], pz[1], pz[0]}), .q_o (pz_d)
  );

  logic [31:0] sum_uv, w_d, det, uz, vz, wz, t_uv, wz_d, tscaled;

  rt_fp_add #(.ExtValid (1'b1)) u_sum_uv (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum +: LAdd+1]),
    .sub_i (1'b0),
    .a_i (edge_u), .b_i (edge_v), .valid_o (), .result_o (sum_uv)
  );
  rt_delay #(.Width (32), .Depth (LAdd)) u_dly_w (
    .clk_i (clk_i), .valid_i (vt[TSum]), .d_i (edge_w), .q_o (w_d)
  );
  rt_fp_add #(.ExtValid (1'b1)) u_det (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum+LAdd +: LAdd+1]), .sub_i (1'b0),
    .a_i (sum_uv), .b_i (w_d), .valid_o (), .result_o (det)
  );

  rt_fp_mul #(.ExtValid (1'b1)) u_uz (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum +: LMul+1]),
    .a_i (edge_u), .b_i (pz_d[31:0]), .valid_o (), .result_o (uz)
  );
  rt_fp_mul #(.ExtValid (1'b1)) u_vz (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum +: LMul+1]),
    .a_i (edge_v), .b_i (pz_d[63:32]), .valid_o (), .result_o (vz)
  );
  rt_fp_mul #(.ExtValid (1'b1)) u_wz (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum +: LMul+1]),
    .a_i (edge_w), .b_i (pz_d[95:64]), .valid_o (), .result_o (wz)
  );
  rt_fp_add #(.ExtValid (1'b1)) u_t_uv (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum+LMul +: LAdd+1]), .sub_i (1'b0),
    .a_i (uz), .b_i (vz), .valid_o (), .result_o (t_uv)
  );
  rt_delay #(.Width (32), .Depth (LAdd)) u_dly_wz (
    .clk_i (clk_i), .valid_i (vt[TSum+LMul]), .d_i (wz), .q_o (wz_d)
  );
  rt_fp_add #(.ExtValid (1'b1)) u_t (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TSum+LMul+LAdd +: LAdd+1]), .sub_i (1'b0),
    .a_i (t_uv), .b_i (wz_d), .valid_o (), .result_o (tscaled)
  );

  // ---- reciprocal of the determinant and the final scaling ----
  logic [31:0] rcp, tscaled_d, v_edge_d, w_edge_d;

  rt_fp_div #(.ExtValid (1'b1)) u_rcp (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRcp +: LDiv+1]),
    .a_i (rt_pkg::F32One), .b_i (det), .valid_o (), .result_o (rcp)
  );
  // T is ready one adder latency after the determinant (TSum + LMul + 2 LAdd).
  rt_delay #(.Width (32), .Depth (TScale - (TSum + LMul + 2 * LAdd)), .ExtValid (1'b1)) u_dly_t (
    .clk_i (clk_i), .valid_i (vt[TSum+LMul+2*LAdd +: TScale - (TSum + LMul + 2 * LAdd)]), .d_i (tscaled), .q_o (tscaled_d)
  );
  rt_delay #(.Width (64), .Depth (TScale - TSum), .ExtValid (1'b1)) u_dly_vw (
    .clk_i (clk_i), .valid_i (vt[TSum +: TScale - TSum]), .d_i ({edge_v, edge_w}), .q_o ({v_edge_d, w_edge_d})
  );

  logic [31:0] t_hit, u_bary, v_bary;
  rt_fp_mul #(.ExtValid (1'b1)) u_t_hit (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TScale +: LMul+1]),
    .a_i (tscaled_d), .b_i (rcp), .valid_o (), .result_o (t_hit)
  );
  rt_fp_mul #(.ExtValid (1'b1)) u_u_bary (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TScale +: LMul+1]),
    .a_i (v_edge_d), .b_i (rcp), .valid_o (), .result_o (u_bary)
  );
  rt_fp_mul #(.ExtValid (1'b1)) u_v_bary (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TScale +: LMul+1]),
    .a_i (w_edge_d), .b_i (rcp), .valid_o (), .result_o (v_bary)
  );

  // ---- zero-area guard: the 3D edge cross product, in parallel ----
  // n = (v1 - v0) x (v2 - v0) is exactly zero whenever the edge vectors are
  // exactly parallel (repeated vertices, collinear grid points).
  logic [31:0]           edges [6];
  logic [31:0]           cross_a [3];
  logic [31:0]           cross_b [3];
  logic [31:0]           normal [3];

  for (genvar e = 0; e < 2; e++) begin : g_edge
    for (genvar k = 0; k < 3; k++) begin : g_comp
      rt_fp_add #(.ExtValid (1'b1)) u_edge (
        .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[0 +: LAdd+1]),
        .sub_i (1'b1),
        .a_i (vert_i[32*(3*(e+1)+k) +: 32]), .b_i (vert_i[32*k +: 32]),
        .valid_o (), .result_o (edges[3*e+k])
      );
    end
  end
  for (genvar k = 0; k < 3; k++) begin : g_cross
    localparam int unsigned K1 = (k + 1) % 3;
    localparam int unsigned K2 = (k + 2) % 3;
    rt_fp_mul #(.ExtValid (1'b1)) u_cross_a (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[LAdd +: LMul+1]),
      .a_i (edges[K1]), .b_i (edges[3+K2]), .valid_o (), .result_o (cross_a[k])
    );
    rt_fp_mul #(.ExtValid (1'b1)) u_cross_b (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[LAdd +: LMul+1]),
      .a_i (edges[K2]), .b_i (edges[3+K1]), .valid_o (), .result_o (cross_b[k])
    );
    rt_fp_add #(.ExtValid (1'b1)) u_cross (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[LAdd+LMul +: LAdd+1]), .sub_i (1'b1),
      .a_i (cross_a[k]), .b_i (cross_b[k]), .valid_o (), .result_o (normal[k])
    );
  end

  logic degenerate, degenerate_d;
  // n == 0 as rt_fp_eq computes it, per component
  assign degenerate = (normal[0][30:23] == 8'd0) && (normal[1][30:23] == 8'd0) &&
                      (normal[2][30:23] == 8'd0);
  rt_delay #(.Width (1), .Depth (TRange + LCmp - TEdge)) u_dly_degenerate (
    .clk_i (clk_i), .valid_i (1'b1), .d_i (degenerate), .q_o (degenerate_d)
  );

  // ---- inside test (sign logic) and range test ----
  // x < 0 and 0 < x as rt_fp_lt computes them: denormals read as zero, NaN
  // compares false.
  function automatic logic is_neg(logic [31:0] x);
    is_neg = x[31] && (x[30:23] != 8'd0) && !rt_pkg::fp_is_nan(x[30:0]);
  endfunction
  function automatic logic is_pos(logic [31:0] x);
    is_pos = !x[31] && (x[30:23] != 8'd0) && !rt_pkg::fp_is_nan(x[30:0]);
  endfunction

  logic in_tri, in_tri_d, det_nonzero, det_nonzero_d;
  assign in_tri = !((is_neg(edge_u) || is_neg(edge_v) || is_neg(edge_w)) &&
                    (is_pos(edge_u) || is_pos(edge_v) || is_pos(edge_w)));
  rt_delay #(.Width (1), .Depth (TRange + LCmp - TSum)) u_dly_inside (
    .clk_i (clk_i), .valid_i (1'b1), .d_i (in_tri), .q_o (in_tri_d)
  );
  // det == 0 as rt_fp_eq computes it: zero or denormal
  assign det_nonzero = det[30:23] != 8'd0;
  rt_delay #(.Width (1), .Depth (TRange + LCmp - TRcp)) u_dly_det (
    .clk_i (clk_i), .valid_i (1'b1), .d_i (det_nonzero), .q_o (det_nonzero_d)
  );

  logic [31:0] tmin_d, tmax_d;
  // a ring: one read and at most one write a cycle at this depth
  rt_delay #(.Width (64), .Depth (TRange), .Ring (1'b1)) u_dly_range (
    .clk_i (clk_i), .valid_i (valid_i), .d_i ({tmin_i, tmax_i}), .q_o ({tmin_d, tmax_d})
  );

  logic above_tmin, below_tmax;
  rt_fp_cmp #(.MinMax (1'b0), .ExtValid (1'b1)) u_cmp_tmin (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRange +: LCmp+1]),
    .a_i (tmin_d), .b_i (t_hit),
    .valid_o (), .lt_o (), .le_o (above_tmin), .eq_o (), .unordered_o (),
    .min_o (), .max_o ()
  );
  rt_fp_cmp #(.MinMax (1'b0), .ExtValid (1'b1)) u_cmp_tmax (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRange +: LCmp+1]),
    .a_i (t_hit), .b_i (tmax_d),
    .valid_o (), .lt_o (), .le_o (below_tmax), .eq_o (), .unordered_o (),
    .min_o (), .max_o ()
  );
  rt_delay #(.Width (96), .Depth (LCmp)) u_dly_out (
    .clk_i (clk_i), .valid_i (vt[TRange]), .d_i ({t_hit, u_bary, v_bary}), .q_o ({t_o, u_o, v_o})
  );

  assign valid_o = vt[rt_pkg::TriLatency];
  assign hit_o = in_tri_d && !degenerate_d && det_nonzero_d && above_tmin && below_tmax;
endmodule
