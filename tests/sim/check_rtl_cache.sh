#!/usr/bin/env bash
# Suite rtl-cache: Verilated accelerators for any build parameters, built on
# demand into the RTL cache (sim/platform/rt_rtl_cache.h). The default
# parameters need no build, not even the sources; `rtsim rtl-build
# --dry-run` names an entry without building it; a corrupt entry planted
# there is found and rebuilt while a second rtsim asking for the same entry
# at the same time waits for the build and then uses it; both give the
# default build's image with 4 slots' cycles, the RTL checked against the C
# model on every hit, and the slot-cycle counters that entry was asked for;
# the cache keeps only the library, its manifest and the build log;
# `rtsim sweep` builds what its points need before they run and fails a
# point whose RTL does not build with that error. One build of about two
# minutes.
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
ok '[ "$rc" = 0 ] && [ "$out" = "NumSlots=16 StackDepth=8 PacketSlots=2 BoxLanes=1 TriLanes=1 SlotStats=0: linked into rtsim, no build needed" ]' \
   "rtl-build --dry-run of the defaults: $out"

# 4 slots with the slot-cycle counters: an entry named by its parameters
want=(--set accel.slots=4 --set accel.slot_stats=true)
out=$("$bin" rtl-build --dry-run "${want[@]}" 2>&1)
rc=$?
entry=${out%%: *}
ok '[ "$rc" = 1 ] && [ "$out" = "$entry: missing" ] &&
    case "$entry" in $tmp/cache/rt_accel-slots4-stack8-pkt2-box1-tri1-stats1-????????????????) true ;; *) false ;; esac' \
   "rtl-build --dry-run of 4 slots: want exit 1 and a missing entry under the cache: $out"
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
    [ "$(grep -c "^rtsim: building the RTL with NumSlots=4 StackDepth=8 PacketSlots=2 BoxLanes=1 TriLanes=1 SlotStats=1 (once; a few minutes) into $entry$" <<< "$both")" = 1 ] &&
    [ "$(grep -c "^rtsim: built the RTL in [0-9]* s$" <<< "$both")" = 1 ] &&
    [ "$(grep -c "^rtsim: waiting for another rtsim building $entry$" <<< "$both")" = 1 ]' \
   "two runs building one entry: want one rebuild of the corrupt entry and one wait: $both"
for r in a b; do
  ok '[ "$(stat $tmp/$r image.digest)" = "$(stat $tmp/ref image.digest)" ] &&
      [ "$(stat $tmp/$r exec.hw_slots)" = 4 ] &&
      [ "$(stat $tmp/$r sim.cycles)" -gt "$(stat $tmp/ref sim.cycles)" ] &&
      [ "$(stat $tmp/$r slots.cycles)" = "$((4 * $(stat $tmp/$r sim.launch_cycles)))" ]' \
     "run $r on 4 slots: want the default image ($(stat $tmp/ref image.digest)), 4 slots, more cycles than 16 slots' $(stat $tmp/ref sim.cycles) and 4 x the launch cycles in slot-cycles: image $(stat $tmp/$r image.digest), slots $(stat $tmp/$r exec.hw_slots), cycles $(stat $tmp/$r sim.cycles), slot-cycles $(stat $tmp/$r slots.cycles)"
done
ok '[ "$(stat $tmp/a sim.cycles)" = "$(stat $tmp/b sim.cycles)" ] &&
    [ "$(stat $tmp/a check.hits_compared)" = "$(stat $tmp/a rays.total)" ]' \
   "4 slots: want the same cycles in both runs and every hit record checked against the C model: $(stat $tmp/a check.hits_compared) of $(stat $tmp/a rays.total)"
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
    [ "$(stat $tmp/sw/cornell_dram.latency=40 exec.hw_slots)" = 4 ] &&
    [ "$(stat $tmp/sw/cornell_dram.latency=160 sim.cycles)" -gt "$(stat $tmp/sw/cornell_dram.latency=40 sim.cycles)" ]' \
   "sweep on the built entry: want no build, 4 slots, more cycles at DRAM latency 160: $(cat $tmp/sw.err)"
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

echo "$suite: $checks checks, $failures failed -> $([ "$failures" = 0 ] && echo PASS || echo FAIL)"
[ "$failures" = 0 ] && [ "$checks" -gt 0 ]
