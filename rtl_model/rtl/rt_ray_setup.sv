// rt_ray_setup: per-ray set-up for the box and triangle units, one ray per
// cycle, latency rt_pkg::RaySetupLatency (= FpDivLatency, 15). The operations
// are those of rt_ray_setup() in rtl_model/cmodel/rt_isect.c:
//   inv_dir[i] = 1 / dir[i]                                   i = 0, 1, 2
//   kz = the axis of largest |dir| (after DAZ; ties to the lower axis),
//   kx = kz + 1, ky = kx + 1 (mod 3), kx and ky swapped when dir[kz] < 0
//   sx = dir[kx] / dir[kz], sy = dir[ky] / dir[kz], sz = 1 / dir[kz]
// sz is the same division as inv_dir[kz], so five dividers serve the six
// results. The axis choice is combinational in front of the dividers.
module rt_ray_setup #(
  parameter int unsigned TagW = 8       // carried alongside, e.g. a slot index
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic            valid_i,
  input  logic [TagW-1:0] tag_i,
  input  logic [95:0]     org_i,        // {z, y, x}
  input  logic [95:0]     dir_i,
  input  logic [31:0]     tmin_i,
  input  logic [31:0]     tmax_i,
  output logic            valid_o,
  output logic [TagW-1:0] tag_o,
  output logic [95:0]     org_o,
  output logic [95:0]     inv_dir_o,
  output logic [31:0]     tmin_o,
  output logic [31:0]     tmax_o,
  output logic [5:0]      k_o,          // {kz, ky, kx}
  output logic [95:0]     shear_o       // {sz, sy, sx}
);
  localparam int unsigned LDiv = rt_pkg::FpDivLatency;

  // The valid tracker: vt[i] marks the ray that entered i cycles ago
  // (vt[0] = valid_i); the dividers and the delay line take their stages'
  // valid bits from it (ExtValid). Its reset is synchronous: rt_pipe_gate
  // runs the unit's clock through reset.
  logic [LDiv:0] vt;
  rt_valid_pipe #(.Latency (LDiv), .SyncReset (1'b1)) u_valid (
    .clk_i (clk_i), .rst_ni (rst_ni), .valid_i (valid_i), .v_o (vt)
  );
  assign valid_o = vt[LDiv];

  // |a| < |b| after DAZ, NaN unordered: rt_fp_lt on magnitudes (the signs
  // are not read)
  /* verilator lint_off UNUSEDSIGNAL */
  function automatic logic mag_lt(input logic [31:0] a, input logic [31:0] b);
    mag_lt = rt_pkg::fp_lt({1'b0, a[30:0]}, {1'b0, b[30:0]});
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */

  logic [31:0] dx, dy, dz;
  assign dx = dir_i[31:0];
  assign dy = dir_i[63:32];
  assign dz = dir_i[95:64];

  logic [1:0]  kx, ky, kz, kz01;
  logic [31:0] d01, dkz;
  always_comb begin
    kz01 = mag_lt(dx, dy) ? 2'd1 : 2'd0;
    d01  = (kz01 == 2'd1) ? dy : dx;
    kz   = mag_lt(d01, dz) ? 2'd2 : kz01;
    dkz  = dir_i[32*kz +: 32];
    kx   = (kz == 2'd2) ? 2'd0 : kz + 2'd1;
    ky   = (kx == 2'd2) ? 2'd0 : kx + 2'd1;
    if (dkz[31]) begin
      {kx, ky} = {ky, kx};
    end
  end

  // dividers: 1/dx, 1/dy, 1/dz, dir[kx]/dir[kz], dir[ky]/dir[kz]
  logic [31:0] num [5];
  logic [31:0] den [5];
  logic [31:0] quo [5];
  // tracing_off/on around a process: its block-local temporaries stay out
  // of waveforms, so Verilator keeps them in C++ locals (docs/platform.md)
  /* verilator tracing_off */
  always_comb begin
    for (int i = 0; i < 3; i++) begin
      num[i] = rt_pkg::F32One;
      den[i] = dir_i[32*i +: 32];
    end
    num[3] = dir_i[32*kx +: 32];
    den[3] = dkz;
    num[4] = dir_i[32*ky +: 32];
    den[4] = dkz;
  end
  /* verilator tracing_on */
  for (genvar i = 0; i < 5; i++) begin : g_div
    rt_fp_div #(.ExtValid (1'b1)) u_div (
      .clk_i    (clk_i),
      .rst_ni   (rst_ni),
      .valid_i  (vt),
      .a_i      (num[i]),
      .b_i      (den[i]),
      .valid_o  (),
      .result_o (quo[i])
    );
  end

  // the rest of the ray travels beside the dividers
  logic [5:0]  k_d;
  rt_delay #(.Width (TagW + 96 + 64 + 6), .Depth (LDiv), .ExtValid (1'b1)) u_dly (
    .clk_i   (clk_i),
    .valid_i (vt[LDiv-1:0]),
    .d_i     ({tag_i, org_i, tmin_i, tmax_i, kz, ky, kx}),
    .q_o     ({tag_o, org_o, tmin_o, tmax_o, k_d})
  );

  assign k_o       = k_d;
  assign inv_dir_o = {quo[2], quo[1], quo[0]};
  assign shear_o   = {quo[{1'b0, k_d[5:4]}], quo[4], quo[3]};
endmodule
