// rt_regs_pkg: the accelerator's control and status registers (CSRs), byte
// offsets in its CSR block. The same map is firmware/hal/rt_regs.h for the
// HAL and the platform; tests/check_regmap.sh fails when the two differ.
// docs/registers.md describes every register.
package rt_regs_pkg;
  localparam logic [11:0] RegId            = 12'h000;  // RO "RTAC"
  localparam logic [11:0] RegVersion       = 12'h004;  // RO
  localparam logic [11:0] RegCtrl          = 12'h008;  // WO start, clear stats, irq ack
  localparam logic [11:0] RegStatus        = 12'h00c;  // RO busy, done, error
  localparam logic [11:0] RegIrqEnable     = 12'h010;  // RW
  localparam logic [11:0] RegMode          = 12'h014;  // RW scheme, k, arity, any hit
  localparam logic [11:0] RegNodeBase      = 12'h018;
  localparam logic [11:0] RegNodeCount     = 12'h01c;
  localparam logic [11:0] RegTriBase       = 12'h020;
  localparam logic [11:0] RegTriCount      = 12'h024;
  localparam logic [11:0] RegRayBase       = 12'h028;
  localparam logic [11:0] RegRayCount      = 12'h02c;
  localparam logic [11:0] RegHitBase       = 12'h030;
  localparam logic [11:0] RegSpillBase     = 12'h034;
  localparam logic [11:0] RegSpillStride   = 12'h038;
  localparam logic [11:0] RegStackOnchip   = 12'h03c;
  localparam logic [11:0] RegStackCapacity = 12'h040;
  localparam logic [11:0] RegMaxVisits     = 12'h044;
  localparam logic [11:0] RegErrStatus     = 12'h048;  // RO first error: status code
  localparam logic [11:0] RegErrRay        = 12'h04c;  // RO its ray
  localparam logic [11:0] RegErrAddr       = 12'h050;  // RO first memory error: address
  localparam logic [11:0] RegErrUnit       = 12'h054;  // RO its unit
  localparam logic [11:0] RegCycles        = 12'h060;  // RO counters of the last launch
  localparam logic [11:0] RegRays          = 12'h064;
  localparam logic [11:0] RegErrors        = 12'h068;
  localparam logic [11:0] RegBoxBusy       = 12'h06c;
  localparam logic [11:0] RegTriBusy       = 12'h070;
  localparam logic [11:0] RegMemReqs       = 12'h074;
  localparam logic [11:0] RegMemReadBytes  = 12'h078;
  localparam logic [11:0] RegMemWriteBytes = 12'h07c;
  localparam logic [11:0] RegCtrBase       = 12'h080;  // RO per-ray counter sums, rt_pkg::TravCounters
                                                       // of them (at most 16)
  localparam logic [11:0] RegExecNodeFetches = 12'h0c0;  // RO execution-scheme counters
  localparam logic [11:0] RegExecLeafVisits  = 12'h0c4;
  localparam logic [11:0] RegExecTriFetches  = 12'h0c8;
  localparam logic [11:0] RegExecBoxIssues   = 12'h0cc;
  localparam logic [11:0] RegExecBoxUseful   = 12'h0d0;
  localparam logic [11:0] RegExecTriIssues   = 12'h0d4;
  localparam logic [11:0] RegExecTriUseful   = 12'h0d8;
  localparam logic [11:0] RegExecPackets     = 12'h0dc;
  localparam logic [11:0] RegLanes           = 12'h0e0;  // RO box lanes, triangle lanes, slots
  localparam logic [11:0] RegPassSwitch      = 12'h0e4;  // RW cycles between stencil passes
  localparam logic [11:0] RegUnits           = 12'h0e8;  // RO the slot array's box and triangle units
  localparam logic [11:0] RegStencilBase     = 12'h100;  // RO step scheduler: passes, enabled, occupied
                                                         // per kind, empty lanes (rays left, none left)
  localparam logic [11:0] RegStencilCount    = 12'h00e;  // (a count, not an offset)
  localparam logic [11:0] RegSlotsBase       = 12'h140;  // RO slot-cycles: busy, memory, grant,
                                                         // unit, result, held, idle
  localparam logic [11:0] RegSlotsCount      = 12'h007;  // (a count, not an offset)

  localparam logic [31:0] IdValue          = 32'h5254_4143;
  localparam logic [31:0] VersionValue     = 32'h0000_0001;

  // RegCtrl bits
  localparam int unsigned CtrlStart        = 0;
  localparam int unsigned CtrlClearStats   = 1;
  localparam int unsigned CtrlIrqAck       = 2;
  // RegStatus bits
  localparam int unsigned StatusBusy       = 0;
  localparam int unsigned StatusDone       = 1;
  localparam int unsigned StatusError      = 2;
  // RegMode fields: scheme [1:0], short_k [7:4], arity4 [8], any_hit [9],
  // exec [11:10], packet or group width code [13:12], simd rule [14],
  // simd refill [15]
  localparam logic [31:0] ModeMask         = 32'h0000_fff3;
  localparam logic [31:0] ModeExecMimd     = 32'd0;
  localparam logic [31:0] ModeExecPacket   = 32'd1;
  localparam logic [31:0] ModeExecStencil  = 32'd2;
  localparam logic [31:0] ModeExecSimd     = 32'd3;
  // RegLanes fields
  localparam int unsigned LanesBoxShift    = 0;
  localparam int unsigned LanesTriShift    = 8;
  localparam int unsigned LanesSlotsShift  = 16;
  localparam int unsigned LanesSlotStats   = 24;     // the slot-cycle counters are built
  // RegUnits fields
  localparam int unsigned UnitsBoxShift    = 0;
  localparam int unsigned UnitsTriShift    = 8;
  // RegErrUnit values
  localparam logic [31:0] UnitTraversal    = 32'd1;  // a slot's node, triangle or stack access
  localparam logic [31:0] UnitRayFetch     = 32'd2;
  localparam logic [31:0] UnitHitWrite     = 32'd3;

  // Ray record (device memory, 32 bytes): org xyz, dir xyz, tmin, tmax.
  // Hit record (32 bytes): t, u, v, prim, flags (bit 0 hit, bits 11:8
  // status), nodes, leaves, triangle tests.
  localparam int unsigned RayBytes         = 32;
  localparam int unsigned HitBytes         = 32;
endpackage
