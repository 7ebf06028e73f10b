// rt_box_unit: ray-box slab test, one test per cycle, latency
// rt_pkg::BoxLatency (20). The operations and their order are those of
// rt_box_test() in rtl_model/cmodel/rt_isect.c:
//   dlo = lo - org, dhi = hi - org                            per axis
//   g = max(max(e0, e1), e2) * 2^-18, e_k = max(|dlo_k|, |dhi_k|)
//   t0 = (dlo - g) * inv_dir, t1 = (dhi + g) * inv_dir       per axis
//   min_k, max_k = min(t0, t1), max(t0, t1), or -inf, +inf if t0 or t1 is NaN
//   tnear = max(max(min0, min1), max(min2, tmin))
//   tfar  = min(min(min(max0, max1), max2), tmax) * (1 + 2^-21)
//   hit   = tnear <= tfar
// An axis whose slab distances are NaN (0 * inf: an axis-parallel ray whose
// origin lies on a slab plane) does not constrain the interval: its entry is
// -inf and its exit +inf, so rays grazing a face hit (conservative).
// The growth g keeps the entry distance below the t the triangle unit returns
// for any triangle inside the box, whose error scales with the vertices'
// offsets from the origin rather than with t (docs/datapath.md).
// Each stage computes only for a valid test (enable flops): the operators
// and delay lines take their stages' valid bits from the unit's valid
// tracker (ExtValid), one shift register for the whole unit.
// LateRay = 1 takes inv_dir_i, tmin_i and tmax_i not with the test but in
// the cycles its stages read them, rt_pkg::BoxInvDelay, BoxTminDelay and
// BoxTmaxDelay cycles after valid_i, so that a parent whose ray state holds
// still during the test (rt_trav_core: the slot sleeps in its box phase)
// reads it there instead of the unit carrying it in delay lines.
module rt_box_unit #(
  parameter bit LateRay = 1'b0
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             valid_i,
  input  logic [95:0]      org_i,      // {z, y, x}
  input  logic [95:0]      inv_dir_i,
  input  logic [31:0]      tmin_i,
  input  logic [31:0]      tmax_i,
  input  logic [95:0]      lo_i,
  input  logic [95:0]      hi_i,
  output logic             valid_o,
  output logic             hit_o,
  output logic [31:0]      tnear_o,
  output logic [31:0]      tfar_o
);
  localparam int unsigned LAdd = rt_pkg::FpAddLatency;
  localparam int unsigned LMul = rt_pkg::FpMulLatency;
  localparam int unsigned LCmp = rt_pkg::FpCmpLatency;
  // growth stage: |offset| max tree, the 2^-18 product, the add
  localparam int unsigned TGrow = 3 * LCmp + LMul + LAdd;
  // Cycle at which each step's inputs are ready.
  localparam int unsigned TExt   = LAdd;
  localparam int unsigned TScale = LAdd + 3 * LCmp;
  localparam int unsigned TSlab  = TScale + LMul;
  localparam int unsigned TMul   = LAdd + TGrow;
  localparam int unsigned TAxis  = TMul + LMul;
  localparam int unsigned TRed   = TAxis + LCmp;
  localparam int unsigned TRobust = TRed + 3 * LCmp;
  localparam int unsigned THit   = TRobust + LMul;

  // The valid tracker: vt[i] marks the test that entered i cycles ago
  // (vt[0] = valid_i); the operators take their valid bits from it
  // (ExtValid) instead of keeping copies of their own.
  logic [rt_pkg::BoxLatency:0] vt;
  rt_valid_pipe #(.Latency (rt_pkg::BoxLatency), .SyncReset (1'b1)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (vt)
  );
  assign valid_o = vt[rt_pkg::BoxLatency];

  // ---- offsets of the slab planes from the origin: 2 x 3 subtractions ----
  logic [31:0]       diff [6];
  logic [31:0]       diff_d [6];
  logic [31:0]       grown [6];
  logic [31:0]       tslab [6];
  logic [95:0]       inv_dir_d;

  logic [31:0] tmin_d, tmax_d;
  if (LateRay) begin : g_late_ray
    assign inv_dir_d = inv_dir_i;
    assign tmin_d    = tmin_i;
    assign tmax_d    = tmax_i;
  end else begin : g_ray_lines
    rt_delay #(.Width (96), .Depth (rt_pkg::BoxInvDelay), .ExtValid (1'b1)) u_dly_inv (
      .clk_i (clk_i), .valid_i (vt[0 +: rt_pkg::BoxInvDelay]), .d_i (inv_dir_i), .q_o (inv_dir_d)
    );
    rt_delay #(.Width (32), .Depth (rt_pkg::BoxTminDelay), .ExtValid (1'b1)) u_dly_tmin (
      .clk_i (clk_i), .valid_i (vt[0 +: rt_pkg::BoxTminDelay]), .d_i (tmin_i), .q_o (tmin_d)
    );
    rt_delay #(.Width (32), .Depth (rt_pkg::BoxTmaxDelay), .ExtValid (1'b1)) u_dly_tmax (
      .clk_i (clk_i), .valid_i (vt[0 +: rt_pkg::BoxTmaxDelay]), .d_i (tmax_i), .q_o (tmax_d)
    );
  end

  for (genvar k = 0; k < 6; k++) begin : g_diff
    // k = 0..2: lo planes of axes 0..2; k = 3..5: hi planes
    rt_fp_add #(.ExtValid (1'b1)) u_sub (
      .clk_i    (clk_i),
      .rst_ni   (rst_ni),
      .valid_i  (vt[0 +: LAdd+1]),
      .sub_i    (1'b1),
      .a_i      ((k < 3) ? lo_i[32*(k%3) +: 32] : hi_i[32*(k%3) +: 32]),
      .b_i      (org_i[32*(k%3) +: 32]),
      .valid_o  (),
      .result_o (diff[k])
    );
    rt_delay #(.Width (32), .Depth (TGrow - LAdd), .ExtValid (1'b1)) u_dly_diff (
      .clk_i (clk_i), .valid_i (vt[TExt +: TGrow - LAdd]), .d_i (diff[k]), .q_o (diff_d[k])
    );
  end

  // ---- growth: 2^-18 of the largest |offset| ----
  logic [31:0] ext [3];
  logic [31:0] ext01, ext2_d, ext_max, grow;
  for (genvar a = 0; a < 3; a++) begin : g_ext
    rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_ext (
      .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TExt +: LCmp+1]),
      .a_i ({1'b0, diff[a][30:0]}), .b_i ({1'b0, diff[a+3][30:0]}),
      .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
      .min_o (), .max_o (ext[a])
    );
  end
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_ext01 (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TExt+LCmp +: LCmp+1]),
    .a_i (ext[0]), .b_i (ext[1]),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (), .max_o (ext01)
  );
  rt_delay #(.Width (32), .Depth (LCmp)) u_dly_ext2 (
    .clk_i (clk_i), .valid_i (vt[TExt+LCmp]), .d_i (ext[2]), .q_o (ext2_d)
  );
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_ext_max (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TExt+2*LCmp +: LCmp+1]),
    .a_i (ext01), .b_i (ext2_d),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (), .max_o (ext_max)
  );
  rt_fp_mul #(.ExtValid (1'b1)) u_grow (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TScale +: LMul+1]),
    .a_i (ext_max), .b_i (rt_pkg::BoxGrow),
    .valid_o (), .result_o (grow)
  );

  // ---- slab distances of the grown box ----
  for (genvar k = 0; k < 6; k++) begin : g_slab
    rt_fp_add #(.ExtValid (1'b1)) u_grow_add (
      .clk_i    (clk_i),
      .rst_ni   (rst_ni),
      .valid_i  (vt[TSlab +: LAdd+1]),
      .sub_i    (k < 3),             // lo planes move down, hi planes up
      .a_i      (diff_d[k]),
      .b_i      (grow),
      .valid_o  (),
      .result_o (grown[k])
    );
    rt_fp_mul #(.ExtValid (1'b1)) u_mul (
      .clk_i    (clk_i),
      .rst_ni   (rst_ni),
      .valid_i  (vt[TMul +: LMul+1]),
      .a_i      (grown[k]),
      .b_i      (inv_dir_d[32*(k%3) +: 32]),
      .valid_o  (),
      .result_o (tslab[k])
    );
  end

  // ---- per-axis entry and exit ----
  logic [2:0]       axis_in_plane;
  logic [31:0]      axis_min [3];
  logic [31:0]      axis_max [3];
  logic [31:0]      axis_near [3];
  logic [31:0]      axis_far [3];

  for (genvar a = 0; a < 3; a++) begin : g_axis
    rt_fp_cmp #(.ExtValid (1'b1)) u_cmp (
      .clk_i       (clk_i),
      .rst_ni      (rst_ni),
      .valid_i     (vt[TAxis +: LCmp+1]),
      .a_i         (tslab[a]),
      .b_i         (tslab[a+3]),
      .valid_o     (),
      .lt_o        (),
      .le_o        (),
      .eq_o        (),
      .unordered_o (axis_in_plane[a]),
      .min_o       (axis_min[a]),
      .max_o       (axis_max[a])
    );
    // NaN (0 * inf): the ray lies in a slab plane, which bounds nothing.
    assign axis_near[a] = axis_in_plane[a] ? rt_pkg::F32NegInf : axis_min[a];
    assign axis_far[a]  = axis_in_plane[a] ? rt_pkg::F32PosInf : axis_max[a];
  end

  // ---- reduction tree ----
  logic [31:0] far2_d;
  logic [31:0] near01, near2m, far01, tnear, far_box, far_clip, tfar, tnear_d, tfar_d;

  rt_delay #(.Width (32), .Depth (LCmp)) u_dly_far2 (
    .clk_i (clk_i), .valid_i (vt[TRed]), .d_i (axis_far[2]), .q_o (far2_d)
  );

  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_near01 (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRed +: LCmp+1]),
    .a_i (axis_near[0]), .b_i (axis_near[1]),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (), .max_o (near01)
  );
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_near2m (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRed +: LCmp+1]),
    .a_i (axis_near[2]), .b_i (tmin_d),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (), .max_o (near2m)
  );
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_far01 (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRed +: LCmp+1]),
    .a_i (axis_far[0]), .b_i (axis_far[1]),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (far01), .max_o ()
  );
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_tnear (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRed+LCmp +: LCmp+1]),
    .a_i (near01), .b_i (near2m),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (), .max_o (tnear)
  );
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_far_box (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRed+LCmp +: LCmp+1]),
    .a_i (far01), .b_i (far2_d),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (far_box), .max_o ()
  );
  rt_fp_cmp #(.Order (1'b0), .ExtValid (1'b1)) u_far_clip (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRed+2*LCmp +: LCmp+1]),
    .a_i (far_box), .b_i (tmax_d),
    .valid_o (), .lt_o (), .le_o (), .eq_o (), .unordered_o (),
    .min_o (far_clip), .max_o ()
  );
  // Widen the exit distance so rounding cannot lose a box the ray touches.
  rt_fp_mul #(.ExtValid (1'b1)) u_robust (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[TRobust +: LMul+1]),
    .a_i (far_clip), .b_i (rt_pkg::BoxRobustScale),
    .valid_o (), .result_o (tfar)
  );
  rt_delay #(.Width (32), .Depth (LCmp + LMul)) u_dly_tnear (
    .clk_i (clk_i), .valid_i (vt[TRed+LCmp]), .d_i (tnear), .q_o (tnear_d)
  );
  rt_fp_cmp #(.MinMax (1'b0), .ExtValid (1'b1)) u_hit (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (vt[THit +: LCmp+1]),
    .a_i (tnear_d), .b_i (tfar),
    .valid_o (), .lt_o (), .le_o (hit_o), .eq_o (), .unordered_o (),
    .min_o (), .max_o ()
  );
  rt_delay #(.Width (32), .Depth (LCmp)) u_dly_tnear_out (
    .clk_i (clk_i), .valid_i (vt[THit]), .d_i (tnear_d), .q_o (tnear_o)
  );
  rt_delay #(.Width (32), .Depth (LCmp)) u_dly_tfar_out (
    .clk_i (clk_i), .valid_i (vt[THit]), .d_i (tfar), .q_o (tfar_d)
  );
  assign tfar_o = tfar_d;
endmodule
