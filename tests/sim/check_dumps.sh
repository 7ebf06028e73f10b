#!/usr/bin/env bash
# rtsim's dumps (docs/reports.md, "Hit dumps" and "Geometry dumps") and
# rtsim compare's image check. On the Cornell box with the bunny, both
# engines, every execution scheme and both wavefronts: every ray of a hit
# dump traced again by the bit-exact C model (build/test_dump hits: t, u, v,
# primitive, flags and counters bit for bit, each hit's primitive the
# scene's triangle hit at the same t, u, v), with the cycles and the image
# of a run without the dump; a subset of kinds; the camera records' sums
# against the run's stats; a run stopped by the watchdog or by SIGINT
# leaves a valid dump of its launches done; the Python reader
# decodes every record as the C header does and reports a truncated file;
# --dump-geometry as OBJ and PLY reloads through rtsim's scene loader to the
# same triangles bit for bit; the flags' errors are one line; rtsim compare
# --vary render.seed=1,2 names the two runs whose images differ and exits
# 1, --vary bvh.leaf_max gives one image.
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=build/rtsim
check=build/test_dump
export SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1
scene=scenes/cornell-bunny.json
suite=dumps
. tests/sim/check_lib.sh
command -v python3 > /dev/null || { echo "FAIL dumps: python3 is missing"; exit 1; }

size() { if [ -f "$1" ]; then wc -c < "$1"; else echo 0; fi; }
# dumped NAME KINDS ARGS...: a run with --dump-hits into $tmp/NAME.rthd
# (and --dump-kinds KINDS unless it is all) and one without, the same
# cycles and image, and every record traced again.
dumped() {
  local name=$1 kinds=$2; shift 2
  local only=()
  [ "$kinds" = camera,extend,shadow ] || only=(--dump-kinds "$kinds")
  "$bin" --scene "$scene" --res 16x16 --spp 1 --out "$tmp/$name" --quiet --dump-hits "$tmp/$name.rthd" "${only[@]}" \
    "$@" > "$tmp/$name.log" 2>&1
  local rc=$?
  "$bin" --scene "$scene" --res 16x16 --spp 1 --out "$tmp/$name.plain" --quiet "$@" > /dev/null 2>&1
  ok '[ $rc = 0 ] && [ "$(stat $tmp/$name sim.cycles)" = "$(stat $tmp/$name.plain sim.cycles)" ] &&
      [ "$(stat $tmp/$name image.digest)" = "$(stat $tmp/$name.plain image.digest)" ]' \
     "$name: the dump changed the cycles or the image, or the run failed: $(cat $tmp/$name.log)"
  local mask=0 k
  for k in ${kinds//,/ }; do
    case $k in camera) mask=$((mask | 1));; extend) mask=$((mask | 2));; shadow) mask=$((mask | 4));; esac
  done
  "$check" hits "$scene" "$tmp/$name.rthd" $mask > "$tmp/$name.check" 2>&1
  local crc=$?
  ok '[ $crc = 0 ]' "$name: the dump against the C model: $(grep -m 3 -A1 FAIL $tmp/$name.check)"
  ok 'grep -q "checks, 0 failed -> PASS" $tmp/$name.check' "$name: $(tail -1 $tmp/$name.check)"
}
all=camera,extend,shadow
dumped rtl $all --engine rtl
dumped rtl_packet $all --engine rtl --exec packet:8 --traversal short-stack:2 --bvh 4
dumped rtl_stencil $all --engine rtl --exec stencil --traversal parent-backtrack --set render.wavefront=stencil
dumped golden_packet $all --engine golden --exec packet:16 --traversal restart-trail --set render.wavefront=stencil \
  --set accel.box_lanes=4
dumped golden_kinds shadow,camera --engine golden --traversal full-stack --set accel.stack_onchip=2
# the records match the image's run: as many rays of each kind as it counted
rays_of() { python3 sim/report/rt_hit_dump.py "$1" | awk -v k="$2" '$1 == k { print $2 }'; }
ok '[ "$(rays_of $tmp/rtl.rthd camera)" = 256 ] &&
    [ "$(( $(rays_of $tmp/rtl.rthd camera) + $(rays_of $tmp/rtl.rthd extend) ))" = "$(stat $tmp/rtl rays.extend)" ] &&
    [ "$(rays_of $tmp/rtl.rthd shadow)" = "$(stat $tmp/rtl rays.shadow)" ] &&
    [ -z "$(rays_of $tmp/golden_kinds.rthd extend)" ]' \
   "want one record per live ray of each kind: $(python3 sim/report/rt_hit_dump.py $tmp/rtl.rthd)"
# the camera records' counters add up to the run's: nodes and triangle
# tests of bounce 0, and the cycles histogram bin by bin
sums=$(python3 - "$tmp/rtl.rthd" <<'PY'
import sys
sys.path.insert(0, "sim/report")
import rt_hit_dump
cam = [r for r in rt_hit_dump.read(sys.argv[1])[1] if r["kind"] == 0]
hist = [0] * 16
for r in cam:
    hist[min(r["cycles"].bit_length(), 15)] += 1
print(sum(r["nodes"] for r in cam), sum(r["tri_tests"] for r in cam), " ".join(map(str, hist)))
PY
)
want="$(stat $tmp/rtl pt.bounce.0.nodes) $(stat $tmp/rtl pt.bounce.0.tri_tests)"
for b in $(seq 0 15); do want="$want $(stat $tmp/rtl hist.camera.cycles.$b)"; done
ok '[ "$sums" = "$want" ]' "the camera records against the run's stats: $sums, want $want"

# The Python reader against the C header's, record by record.
python3 sim/report/rt_hit_dump.py --csv "$tmp/rtl_packet.rthd" > "$tmp/py.csv"
"$check" csv "$tmp/rtl_packet.rthd" > "$tmp/c.csv"
ok '[ "$(wc -l < $tmp/c.csv)" -gt 900 ] && cmp -s $tmp/py.csv $tmp/c.csv' \
   "the Python and C readers disagree: $(diff $tmp/py.csv $tmp/c.csv | head -3)"
# the C header from C99 alone (no C++): a tool that counts the hits
cat > "$tmp/count.c" <<'C'
#include "rt_hit_dump.h"
int main(int argc, char **argv)
{
    FILE *f = argc == 2 ? fopen(argv[1], "rb") : NULL;
    rt_hit_dump_header h;
    rt_hit_dump_record r;
    unsigned long n = 0, hits = 0;
    int e = f ? rt_hit_dump_read_header(f, &h) : RT_HIT_DUMP_ERR_SHORT;
    while (e == 0 && (e = rt_hit_dump_read_record(f, &h, &r)) == 1) {
        n++;
        hits += r.flags & 1u;
        e = 0;
    }
    if (e < 0) {
        fprintf(stderr, "%s\n", rt_hit_dump_error(e));
        return 1;
    }
    printf("%lu %lu\n", n, hits);
    return 0;
}
C
gcc -std=c99 -pedantic -Wall -Wextra -Werror -Isim/report "$tmp/count.c" -o "$tmp/count" > "$tmp/count.log" 2>&1
rc=$?
py_count=$(python3 -c "import sys; sys.path.insert(0, 'sim/report'); import rt_hit_dump as d
r = d.read('$tmp/rtl.rthd')[1]; print(len(r), sum(x['hit'] for x in r))")
ok '[ $rc = 0 ] && [ "$($tmp/count $tmp/rtl.rthd)" = "$py_count" ]' \
   "a C99 program reading the dump: $(cat $tmp/count.log) $($tmp/count $tmp/rtl.rthd 2>&1), Python: $py_count"
# a truncated file: the whole records are read, the partial one reported
head -c $((128 + 96 * 10 + 50)) "$tmp/rtl.rthd" > "$tmp/cut.rthd"
python3 sim/report/rt_hit_dump.py --csv "$tmp/cut.rthd" > "$tmp/cut.csv" 2> "$tmp/cut.err"
rc=$?
ok '[ $rc = 1 ] && [ "$(wc -l < $tmp/cut.csv)" = 11 ] && grep -q "partial last record of 50 bytes, 10 whole" $tmp/cut.err' \
   "python reader on a truncated dump: $(cat $tmp/cut.err)"
"$check" csv "$tmp/cut.rthd" > "$tmp/cutc.out" 2>&1
rc=$?
ok '[ $rc = 1 ] && grep -q "truncated" $tmp/cutc.out' "C reader on a truncated dump: $(tail -1 $tmp/cutc.out)"
printf 'RTHX%0124d' 0 > "$tmp/bad.rthd"
python3 sim/report/rt_hit_dump.py "$tmp/bad.rthd" > /dev/null 2> "$tmp/bad.err"
rc=$?
ok '[ $rc = 1 ] && [ "$(wc -l < $tmp/bad.err)" = 1 ] && grep -q "not a hit dump" $tmp/bad.err' \
   "python reader on a file that is no dump: $(cat $tmp/bad.err)"

# A run the watchdog stops in its first launch: exit 3 and a dump of no
# record (the header); a run interrupted by SIGINT after a pass or more:
# exit 130 and the whole records of the passes done, each the C model's.
"$bin" --scene "$scene" --res 16x16 --spp 1 --engine rtl --max-cycles 100 --out "$tmp/stop" --quiet \
  --dump-hits "$tmp/stop.rthd" > "$tmp/stop.log" 2>&1
stop_rc=$?
ok '[ $stop_rc = 3 ] && [ "$(size $tmp/stop.rthd)" = 128 ] && python3 sim/report/rt_hit_dump.py $tmp/stop.rthd > /dev/null' \
   "a run stopped in its first launch: want exit 3 and the header alone: exit $stop_rc, $(size $tmp/stop.rthd) bytes"
"$bin" --scene "$scene" --res 8x8 --spp 10000 --engine golden --out "$tmp/int" --quiet \
  --dump-hits "$tmp/int.rthd" > "$tmp/int.log" 2>&1 &
pid=$!
for _ in $(seq 300); do
  [ "$(size $tmp/int.rthd)" -gt 128 ] && break
  sleep 0.1
done
kill -INT $pid
wait $pid
int_rc=$?
"$check" hits "$scene" "$tmp/int.rthd" 7 > "$tmp/int.check" 2>&1
passes=$(stat $tmp/int image.passes)
ok '[ $int_rc = 130 ] && [ $(( ($(size $tmp/int.rthd) - 128) % 96 )) = 0 ] &&
    [ "${passes:-0}" -ge 1 ] && [ "$passes" -lt 1000 ] && grep -q "checks, 0 failed -> PASS" $tmp/int.check &&
    [ "$(python3 sim/report/rt_hit_dump.py --csv $tmp/int.rthd | tail -n +2 | cut -d, -f19 | sort -un | tail -1)" = $((passes - 1)) ]' \
   "an interrupted run: want exit 130 and the records of its ${passes:-?} passes: exit $int_rc, $(tail -1 $tmp/int.check)"

# --dump-geometry: the scene's triangles reload bit for bit, OBJ and PLY.
for g in obj ply; do
  "$bin" --scene "$scene" --res 8x8 --spp 1 --engine golden --out "$tmp/geo" --quiet --dump-geometry "$tmp/geo.$g" \
    > "$tmp/geo_$g.log" 2>&1
  rc=$?
  ok '[ $rc = 0 ] && [ -s $tmp/geo.$g ]' "--dump-geometry $g: $(cat $tmp/geo_$g.log)"
  "$check" geometry "$scene" "$tmp/geo.$g" > "$tmp/geo_$g.check" 2>&1
  ok 'grep -q "3696 triangles reloaded, 0 of 33264 coordinates differ" $tmp/geo_$g.check &&
      grep -q "0 failed -> PASS" $tmp/geo_$g.check' "--dump-geometry $g reloaded: $(cat $tmp/geo_$g.check)"
done
ok 'head -c 200 $tmp/geo.ply | grep -q "binary_little_endian" && ! ls $tmp/*.mtl > /dev/null 2>&1' \
   "want a binary PLY and an OBJ without a material file"

# The flags' errors: one line, exit 2, nothing run.
expect 2 "dump-kinds camera,bounce: unknown ray kind bounce (expected camera, extend or shadow)" \
  --scene "$scene" --dump-hits "$tmp/e.rthd" --dump-kinds camera,bounce --out "$tmp/e"
expect 2 "an empty ray kind" --scene "$scene" --dump-hits "$tmp/e.rthd" --dump-kinds camera,,shadow --out "$tmp/e"
expect 2 "dump-kinds shadow: needs --dump-hits FILE" --scene "$scene" --dump-kinds shadow --out "$tmp/e"
expect 2 "expected a file name ending in .obj or .ply" --scene "$scene" --dump-geometry "$tmp/g.stl" --out "$tmp/e"
expect 2 "dump-hits $tmp/nodir/h.rthd: directory $tmp/nodir: No such file or directory" --scene "$scene" \
  --dump-hits "$tmp/nodir/h.rthd" --out "$tmp/e"
ok '[ ! -e $tmp/e.rthd ] && [ ! -e $tmp/e/stats.txt ]' "a refused command line wrote something"
expect 2 "every run would write the same file" compare --scene "$scene" --res 8x8 --dump-hits "$tmp/c.rthd" \
  --out "$tmp/cmpbad"

# rtsim compare: a parameter that changes the image is found and named.
"$bin" compare --scene scenes/cornell.json --res 8x8 --spp 1 --engine golden --traversal full-stack \
  --vary render.seed=1,2 --out "$tmp/seed" > "$tmp/seed.out" 2> "$tmp/seed.err"
seed_rc=$?
ok '[ $seed_rc = 1 ] && [ "$(wc -l < $tmp/seed.err)" = 1 ] &&
    grep -q "images differ: full-stack_mimd_bvh2_render.seed=1 (digest [0-9]*) and full-stack_mimd_bvh2_render.seed=2 (digest [0-9]*)" $tmp/seed.err &&
    grep -q "\"images_identical\": false" $tmp/seed/compare.json &&
    [ "$(stat $tmp/seed/full-stack_mimd_bvh2_render.seed=1 image.digest)" != "$(stat $tmp/seed/full-stack_mimd_bvh2_render.seed=2 image.digest)" ]' \
   "compare --vary render.seed=1,2: want exit 1 naming the pair: exit $seed_rc, $(cat $tmp/seed.err)"
"$bin" compare --scene scenes/cornell.json --res 8x8 --spp 1 --engine golden --traversal full-stack,restart-trail \
  --vary bvh.leaf_max=1,8 --out "$tmp/leaf" > "$tmp/leaf.out" 2> "$tmp/leaf.err"
leaf_rc=$?
ok '[ $leaf_rc = 0 ] && [ "$(wc -l < $tmp/leaf/compare.csv)" = 5 ] && grep -q ",bvh.leaf_max=8," $tmp/leaf/compare.csv &&
    [ "$(stat $tmp/leaf/restart-trail_mimd_bvh2_bvh.leaf_max=1 trav.tri_tests_per_ray)" != "$(stat $tmp/leaf/restart-trail_mimd_bvh2_bvh.leaf_max=8 trav.tri_tests_per_ray)" ]' \
   "compare --vary bvh.leaf_max=1,8: want 4 runs, one image, other triangle tests: exit $leaf_rc, $(cat $tmp/leaf.err)"
expect 2 "vary render.seed: expected KEY=V1,V2" compare --scene "$scene" --vary render.seed --out "$tmp/cmpbad"
expect 2 "unknown parameter (did you mean render.seed?) (in rtsim compare's --vary)" compare --scene "$scene" \
  --vary render.sede=1,2 --out "$tmp/cmpbad"

status=PASS
[ "$failures" -eq 0 ] || status=FAIL
[ "$checks" -gt 0 ] || status=FAIL
echo "rtsim-dumps: $checks checks, $failures failed -> $status"
[ "$status" = PASS ]
