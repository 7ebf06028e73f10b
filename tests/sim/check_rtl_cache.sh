#!/usr/bin/env bash
# Suite rtl-cache: Verilated accelerators for any build parameters, built on
# demand into the RTL cache (sim/platform/rt_rtl_cache.h). The default
# parameters need no build, not even the sources; `rtsim rtl-build
# --dry-run` names an entry without building it; a corrupt entry planted
# there is found and rebuilt while a second rtsim asking for the same entry
# at the same time waits for the build and then uses it; both give the
# default build's image with 4 slots' cycles, the RTL checked against the C
# model on every hit, and the slot-cycle counters that entry was asked for;
# the cache keeps only the library, its manifest and the build log. One
# build of about two minutes.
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

echo "$suite: $checks checks, $failures failed -> $([ "$failures" = 0 ] && echo PASS || echo FAIL)"
[ "$failures" = 0 ] && [ "$checks" -gt 0 ]
