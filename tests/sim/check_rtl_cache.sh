#!/usr/bin/env bash
# Suite rtl-cache: Verilated accelerators for any build parameters, built on
# demand into the RTL cache (sim/platform/rt_rtl_cache.h). The default
# parameters need no build, not even the sources; `rtsim rtl-build
# --dry-run` names an entry without building it; a corrupt entry planted
# there is found and rebuilt while a second rtsim asking for the same entry
# (two box units, the slot-cycle counters) at the same time waits for the
# build and then uses it; both give the default build's image in no more
# cycles than its one box unit, the RTL checked against the C model on every
# hit, the units and the slot-cycle counters that entry was asked for and a
# box unit busy at most every cycle; the cache keeps only the library, its
# manifest and the build log; `rtsim sweep` builds what its points need
# before they run and fails a point whose RTL does not build with that
# error; the area of a configuration (yosys, on a stand-in source tree of
# shift registers) is computed once and then read from the cache, and a
# synthesis that fails is one line in a compare that goes on. One build:
# the suite took 12 minutes on two cores shared with other work.
set -u
cd "$(dirname "$0")/../.."
bin=build/rtsim
suite=rtl-cache
. tests/sim/check_lib.sh
export RTSIM_CACHE_DIR=$tmp/cache
scene=scenes/cornell.json
frame=(--scene "$scene" --res 16x16 --spp 1)

# the linked parameters: no build, no sources needed, nothing cached
RTSIM_SOURCE_DIR=$tmp/nosrc "$bin" "${frame[@]}" --quiet --out "$tmp/ref" 2> "$tmp/ref.err"
rc=$?
ok '[ "$rc" = 0 ] && [ ! -s $tmp/ref.err ] && [ -z "$(ls -A $tmp/cache 2>/dev/null)" ] &&
    [ "$(stat $tmp/ref exec.hw_slots)" = 16 ]' \
   "default parameters: want a run with 16 slots and no cache entry: $(cat $tmp/ref.err; ls $tmp/cache 2>&1)"
out=$("$bin" rtl-build --dry-run 2>&1)
rc=$?
ok '[ "$rc" = 0 ] && [ "$out" = "NumSlots=16 StackDepth=8 PacketSlots=2 BoxLanes=1 TriLanes=1 BoxUnits=1 TriUnits=1 SlotStats=0: linked into rtsim, no build needed" ]' \
   "rtl-build --dry-run of the defaults: $out"

# two box units with the slot-cycle counters: an entry named by its parameters
want=(--set accel.box_units=2 --set accel.slot_stats=true)
out=$("$bin" rtl-build --dry-run "${want[@]}" 2>&1)
rc=$?
entry=${out%%: *}
ok '[ "$rc" = 1 ] && [ "$out" = "$entry: missing" ] &&
    case "$entry" in $tmp/cache/rt_accel-slots16-stack8-pkt2-box1-tri1-boxu2-triu1-stats1-????????????????) true ;; *) false ;; esac' \
   "rtl-build --dry-run of two box units: want exit 1 and a missing entry under the cache: $out"
# a corrupt entry: a library that is not one and a manifest that does not match
mkdir -p "$entry"
echo "not a library" > "$entry/rt_accel_model.so"
echo "nothing" > "$entry/manifest"
out=$("$bin" rtl-build --dry-run "${want[@]}" 2>&1)
rc=$?
ok '[ "$rc" = 1 ] && [ "$out" = "$entry: the library does not match its manifest" ]' \
   "rtl-build --dry-run of a corrupt entry: $out"

# two runs at once: one rebuilds the entry, the other waits, both finish
"$bin" "${frame[@]}" "${want[@]}" --check --out "$tmp/a" > /dev/null 2> "$tmp/a.err" &
pa=$!
"$bin" "${frame[@]}" "${want[@]}" --out "$tmp/b" > /dev/null 2> "$tmp/b.err" &
pb=$!
wait $pa; ra=$?
wait $pb; rb=$?
both="$(cat $tmp/a.err $tmp/b.err)"
ok '[ "$ra" = 0 ] && [ "$rb" = 0 ]' "two runs building one entry: exit $ra and $rb: $both"
ok '[ "$(grep -c "is stale or corrupt (the library does not match its manifest); rebuilding" <<< "$both")" = 1 ] &&
    [ "$(grep -c "^rtsim: building the RTL with NumSlots=16 StackDepth=8 PacketSlots=2 BoxLanes=1 TriLanes=1 BoxUnits=2 TriUnits=1 SlotStats=1 (once; a few minutes) into $entry$" <<< "$both")" = 1 ] &&
    [ "$(grep -c "^rtsim: built the RTL in [0-9]* s$" <<< "$both")" = 1 ] &&
    [ "$(grep -c "^rtsim: waiting for another rtsim building $entry$" <<< "$both")" = 1 ]' \
   "two runs building one entry: want one rebuild of the corrupt entry and one wait: $both"
for r in a b; do
  ok '[ "$(stat $tmp/$r image.digest)" = "$(stat $tmp/ref image.digest)" ] &&
      [ "$(stat $tmp/$r exec.hw_slots)" = 16 ] && [ "$(stat $tmp/$r exec.box_units)" = 2 ] &&
      [ "$(stat $tmp/$r exec.tri_units)" = 1 ] &&
      [ "$(stat $tmp/$r sim.cycles)" -le "$(stat $tmp/ref sim.cycles)" ] &&
      [ "$(stat $tmp/$r slots.cycles)" = "$((16 * $(stat $tmp/$r sim.launch_cycles)))" ] &&
      awk "BEGIN { exit !($(stat $tmp/$r util.box_unit) <= 1 && $(stat $tmp/$r util.box_unit) > 0) }"' \
     "run $r on two box units: want the default image ($(stat $tmp/ref image.digest)), 16 slots, 2 box units and 1 triangle unit, no more cycles than one box unit's $(stat $tmp/ref sim.cycles), 16 x the launch cycles in slot-cycles and a box unit busy at most every cycle: image $(stat $tmp/$r image.digest), slots $(stat $tmp/$r exec.hw_slots), units $(stat $tmp/$r exec.box_units)/$(stat $tmp/$r exec.tri_units), cycles $(stat $tmp/$r sim.cycles), slot-cycles $(stat $tmp/$r slots.cycles), util.box_unit $(stat $tmp/$r util.box_unit)"
done
ok '[ "$(stat $tmp/a sim.cycles)" = "$(stat $tmp/b sim.cycles)" ] &&
    [ "$(stat $tmp/a check.hits_compared)" = "$(stat $tmp/a rays.total)" ]' \
   "two box units: want the same cycles in both runs and every hit record checked against the C model: $(stat $tmp/a check.hits_compared) of $(stat $tmp/a rays.total)"
out=$("$bin" rtl-build --dry-run "${want[@]}" 2>&1)
rc=$?
ok '[ "$rc" = 0 ] && [ "$out" = "$entry: built" ]' "rtl-build --dry-run after the build: $out"
ok '[ "$(cd $tmp/cache && ls -A | sort | tr "\n" " ")" = "$(basename $entry) $(basename $entry).lock $(basename $entry).log " ] &&
    [ "$(cd $entry && ls -A | sort | tr "\n" " ")" = "manifest rt_accel_model.so " ]' \
   "the cache should hold the entry (library and manifest), its lock and its log: $(ls -A $tmp/cache $entry)"
# a third run uses the entry as it is
"$bin" "${frame[@]}" "${want[@]}" --out "$tmp/c" > /dev/null 2> "$tmp/c.err"
rc=$?
ok '[ "$rc" = 0 ] && ! grep -q "build" $tmp/c.err && [ "$(stat $tmp/c sim.cycles)" = "$(stat $tmp/a sim.cycles)" ]' \
   "a run on the built entry: want no build and the same cycles: $(cat $tmp/c.err)"

# rtsim sweep builds what its points need first: here the entry exists, so
# no build; with sources whose RTL does not compile, the point needing a
# build fails with the build's error, is not run, and the others finish
"$bin" sweep --scene "$scene" --grid dram.latency=40,160 "${want[@]}" --res 16x16 --spp 1 --engine rtl \
  -j 2 --out "$tmp/sw" > "$tmp/sw.out" 2> "$tmp/sw.err"
rc=$?
ok '[ "$rc" = 0 ] && ! grep -q "building" $tmp/sw.err &&
    [ "$(stat $tmp/sw/cornell_dram.latency=40 exec.box_units)" = 2 ] &&
    [ "$(stat $tmp/sw/cornell_dram.latency=160 sim.cycles)" -gt "$(stat $tmp/sw/cornell_dram.latency=40 sim.cycles)" ]' \
   "sweep on the built entry: want no build, 2 box units, more cycles at DRAM latency 160: $(cat $tmp/sw.err)"
mkdir -p "$tmp/badsrc/rtl_model" "$tmp/badsrc/sim"
cp -r rtl_model/rtl "$tmp/badsrc/rtl_model/"
cp -r sim/platform "$tmp/badsrc/sim/"
echo "this is not SystemVerilog" >> "$tmp/badsrc/rtl_model/rtl/rt_accel.sv"
RTSIM_SOURCE_DIR=$tmp/badsrc "$bin" sweep --scene "$scene" --grid accel.slots=16,2 --res 16x16 --spp 1 \
  --engine rtl -j 2 --out "$tmp/swbad" > "$tmp/swbad.out" 2> "$tmp/swbad.err"
rc=$?
ok '[ "$rc" = 1 ] && [ "$(grep -c . $tmp/swbad.err)" = 2 ] &&
    grep -qx "rtsim sweep: building 1 RTL configuration first (minutes each, once)" $tmp/swbad.err &&
    grep -q "^rtsim sweep: point cornell_accel.slots=2 failed (exit 1): rtsim: building the RTL with NumSlots=2 .* failed (exit [0-9]*; its log: $tmp/cache/rt_accel-slots2-.*\.log)$" $tmp/swbad.err &&
    [ ! -e $tmp/swbad/cornell_accel.slots=2/rtsim.log ] &&
    grep -q "^cornell_accel.slots=2,scenes/cornell.json,2,1," $tmp/swbad/sweep.csv &&
    grep -q "^cornell_accel.slots=16,scenes/cornell.json,16,0," $tmp/swbad/sweep.csv' \
   "sweep whose RTL does not build: want the point failed with the build error and not run, the other done: rc $rc, $(cat $tmp/swbad.err)"

# A signal during a build: with a stand-in verilator on PATH that starts a
# long child (as make starts compilers), SIGTERM to rtsim under --quiet ends
# the whole build's process group, removes the staging folder and exits 143
# with the one line that said a build of minutes starts and one naming the
# signal.
mkdir -p "$tmp/fakebin"
cat > "$tmp/fakebin/verilator" <<EOT
#!/bin/bash
[ "\$1" = --version ] && { /usr/bin/verilator --version; exit 0; }
sleep 300 &
echo \$! > $tmp/fake_child.pid
wait
EOT
chmod +x "$tmp/fakebin/verilator"
PATH=$tmp/fakebin:$PATH "$bin" rtl-build --set accel.slots=3 --quiet > "$tmp/sig.out" 2> "$tmp/sig.err" &
ps_rtsim=$!
for t in $(seq 1 100); do [ -s "$tmp/fake_child.pid" ] && break; sleep 0.1; done
kill -TERM $ps_rtsim
wait $ps_rtsim
rc=$?
sleep 0.5
child=$(cat "$tmp/fake_child.pid" 2>/dev/null)
# a process that is still running (a zombie no parent reaps yet has ended)
running() { ps -o stat= -p "$1" 2>/dev/null | grep -qv '^Z'; }
ok '[ "$rc" = 143 ] && [ "$(grep -c . $tmp/sig.err)" = 2 ] &&
    grep -q "^rtsim: building the RTL with NumSlots=3 .* (once; a few minutes) into $tmp/cache/rt_accel-slots3-" $tmp/sig.err &&
    grep -q "^rtsim: stopped by SIGTERM while building the RTL with NumSlots=3 .* (the partial build $tmp/cache/rt_accel-slots3-.*\.build is removed)$" $tmp/sig.err &&
    [ -n "$child" ] && ! running "$child" && [ -z "$(ls -d $tmp/cache/*.build 2>/dev/null)" ]' \
   "SIGTERM during a build: want exit 143, two lines, the build's processes gone and no staging folder: rc $rc, child ${child:-none} $(running ${child:-0} && echo running), $(cat $tmp/sig.err; ls -d $tmp/cache/*.build 2>/dev/null)"

# The area of a configuration's engine, on a stand-in source tree whose
# engines are shift registers as long as their parameters' sum (yosys reads
# them in a second): computed once into the cache, then read from it.
stub=$tmp/stubsrc/rtl_model/rtl
mkdir -p "$stub"
printf '%s\n' "// stand-ins for the engines" rtl_model/rtl/rt_trav_core.sv rtl_model/rtl/rt_packet_core.sv > "$stub/rt_files.f"
shift_reg() {   # MODULE PARAMETERS LENGTH: a shift register of LENGTH flip-flops
  cat <<EOT
module $1 #($2) (input logic clk_i, input logic d_i, output logic q_o);
  localparam int unsigned N = $3;
  logic [N-1:0] q;
  always_ff @(posedge clk_i) q <= {q[N-2:0], d_i};
  assign q_o = q[N-1];
endmodule
EOT
}
shift_reg rt_trav_core "parameter int unsigned NumSlots = 4, StackDepth = 8, BoxUnits = 1, TriUnits = 1, SlotStats = 1" \
  "NumSlots + 10 * BoxUnits + 100 * TriUnits" > "$stub/rt_trav_core.sv"
shift_reg rt_packet_core "parameter int unsigned NumPackets = 2, BoxLanes = 1, TriLanes = 1, StackDepth = 8" \
  "NumPackets * BoxLanes + TriLanes" > "$stub/rt_packet_core.sv"
area() { RTSIM_SOURCE_DIR=$tmp/stubsrc RTSIM_CACHE_DIR=$tmp/areacache "$bin" rtl-build --area "$@"; }
out=$(area --set accel.slots=2 --set accel.box_units=2 2> "$tmp/area1.err")
rc=$?
aentry=$tmp/areacache/area-rt_trav_core-NumSlots2-StackDepth8-BoxUnits2-TriUnits1-SlotStats0-
ok '[ "$rc" = 0 ] && case "$out" in "rt_trav_core NumSlots=2 StackDepth=8 BoxUnits=2 TriUnits=1 SlotStats=0: 122 cells, 122 flip-flops (computed by yosys into $aentry"????????????????")") true ;; *) false ;; esac &&
    grep -q "^rtsim: synthesising rt_trav_core with NumSlots=2 StackDepth=8 BoxUnits=2 TriUnits=1 SlotStats=0 in yosys for its area (once) into $aentry" $tmp/area1.err' \
   "area of 2 slots and 2 box units: want 2 + 20 + 100 flip-flops computed by yosys: $out $(cat $tmp/area1.err)"
out2=$(area --set accel.slots=2 --set accel.box_units=2 2> "$tmp/area2.err")
rc=$?
ok '[ "$rc" = 0 ] && [ "$out2" = "${out/computed by yosys into/cached in}" ] && [ ! -s $tmp/area2.err ]' \
   "the same area again: want it read from the cache, yosys not run: $out2 $(cat $tmp/area2.err)"
out=$(area --exec packet:8 --set accel.packet_slots=3 --set accel.box_lanes=4 2> /dev/null)
ok 'case "$out" in "rt_packet_core NumPackets=3 BoxLanes=4 TriLanes=1 StackDepth=8: 13 cells, 13 flip-flops (computed by yosys into "*) true ;; *) false ;; esac' \
   "area under packet:8: want the packet engine with 3 x 4 + 1 flip-flops: $out"
# compare --area: each run's area in compare.csv (from the cache the runs share)
RTSIM_SOURCE_DIR=$tmp/stubsrc RTSIM_CACHE_DIR=$tmp/areacache "$bin" compare --scene "$scene" --res 16x16 --spp 1 \
  --engine golden --traversal short-stack --vary accel.box_units=1,2 --set accel.slots=2 --area -j 2 \
  --out "$tmp/cmpa" > "$tmp/cmpa.out" 2> "$tmp/cmpa.err"
rc=$?
acol() { awk -F, -v r="$2" -v c="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } $1 == r { print $k }' "$1"; }
ok '[ "$rc" = 0 ] && [ "$(acol $tmp/cmpa/compare.csv short-stack_mimd_bvh2_accel.box_units=1 flip-flops)" = 112 ] &&
    [ "$(acol $tmp/cmpa/compare.csv short-stack_mimd_bvh2_accel.box_units=2 cells)" = 122 ] &&
    grep -q "cached in" $tmp/cmpa/short-stack_mimd_bvh2_accel.box_units=2/area.log &&
    grep -q "\"cells\": 122, \"flip-flops\": 122" $tmp/cmpa/compare.json &&
    grep -q "<th>cells</th><th>flip-flops</th>" $tmp/cmpa/compare.html' \
   "compare --area: want 112 and 122 flip-flops for one and two box units, the second from the cache: rc $rc $(cat $tmp/cmpa.err)"
# a synthesis that fails: one line, and the compare goes on without the area
echo "this is not SystemVerilog" >> "$stub/rt_trav_core.sv"
RTSIM_SOURCE_DIR=$tmp/stubsrc RTSIM_CACHE_DIR=$tmp/areacache "$bin" compare --scene "$scene" --res 16x16 --spp 1 \
  --engine golden --traversal short-stack --set accel.slots=2 --area --out "$tmp/cmpb" > "$tmp/cmpb.out" 2> "$tmp/cmpb.err"
rc=$?
ok '[ "$rc" = 0 ] && [ "$(grep -c . $tmp/cmpb.err)" = 1 ] &&
    grep -q "^rtsim compare: short-stack_mimd_bvh2 has no area: rtsim: the area of rt_trav_core with NumSlots=2 StackDepth=8 BoxUnits=1 TriUnits=1 SlotStats=0: yosys failed (exit 1: .*ERROR: .*; its log: $tmp/areacache/area-rt_trav_core-NumSlots2-.*\.log)$" $tmp/cmpb.err &&
    [ "$(acol $tmp/cmpb/compare.csv short-stack_mimd_bvh2 cells)" = "" ] &&
    [ -n "$(acol $tmp/cmpb/compare.csv short-stack_mimd_bvh2 nodes/ray)" ]' \
   "compare --area whose synthesis fails: want one line, the compare done without the area: rc $rc $(cat $tmp/cmpb.err)"

echo "$suite: $checks checks, $failures failed -> $([ "$failures" = 0 ] && echo PASS || echo FAIL)"
[ "$failures" = 0 ] && [ "$checks" -gt 0 ]
