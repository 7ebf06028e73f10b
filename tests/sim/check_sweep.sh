#!/usr/bin/env bash
# Suite rtsim-sweep: `rtsim sweep` (sim/cli/rt_sweep.h) on the local cores.
# A 2 x 2 grid over two scenes on the RTL engine: one run per point in its
# own directory, sweep.csv and sweep.json with a row per point, each row's
# figures those of the point's stats.txt, cycles that grow with DRAM latency
# and one image per scene whatever the traversal; sweep.html with its plots
# loads in headless Chromium; a rerun keeps every point
# (and writes the same files), a point whose record is removed runs again,
# a failing point is reported with its error while the others finish, and
# bad grids are refused with one line.
set -u
cd "$(dirname "$0")/../.."
bin=build/rtsim
suite=rtsim-sweep
. tests/sim/check_lib.sh
col() {   # col CSV POINT COLUMN: the value in the point's row
  awk -F, -v p="$2" -v c="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) n = i; next }
    $1 == p { print $n }' "$1"
}

cp scenes/cornell.json "$tmp/room.json"
sweep() { "$bin" sweep --scene scenes/cornell.json --scene "$tmp/room.json" \
  --grid accel.traversal=full-stack,restart-trail --grid dram.latency=40,160 \
  --res 16x16 --spp 1 --engine rtl -j 2 --out "$tmp/sw" "$@"; }
sweep > "$tmp/a.out" 2> "$tmp/a.err"
rc=$?
csv=$tmp/sw/sweep.csv
ok '[ "$rc" = 0 ] && [ "$(wc -l < $csv)" = 9 ] && grep -q "8 points (8 run, 0 kept" $tmp/a.out' \
   "sweep: want exit 0 and 8 rows: rc $rc, $(cat $tmp/a.out $tmp/a.err)"
p1=cornell_accel.traversal=full-stack_dram.latency=40
p2=cornell_accel.traversal=full-stack_dram.latency=160
p3=cornell_accel.traversal=restart-trail_dram.latency=40
p4=room_accel.traversal=full-stack_dram.latency=40
for p in $p1 $p2 $p3 $p4; do
  ok '[ -s $tmp/sw/$p/stats.txt ] && [ "$(col $csv $p cycles)" = "$(stat $tmp/sw/$p sim.cycles)" ] &&
      [ "$(col $csv $p image_digest)" = "$(stat $tmp/sw/$p image.digest)" ] && [ "$(col $csv $p exit)" = 0 ]' \
     "sweep: point $p: want its stats.txt and its row to agree"
done
ok 'awk "BEGIN { exit !($(col $csv $p1 cycles) < $(col $csv $p2 cycles)) }"' \
   "sweep: want more cycles at DRAM latency 160 than 40 ($(col $csv $p1 cycles), $(col $csv $p2 cycles))"
ok '[ "$(col $csv $p1 image_digest)" = "$(col $csv $p3 image_digest)" ] &&
    [ "$(col $csv $p1 image_digest)" = "$(col $csv $p4 image_digest)" ] &&
    [ "$(col $csv $p1 cycles)" != "$(col $csv $p3 cycles)" ]' \
   "sweep: want one image for every traversal and scene copy, and cycles that differ by traversal"
ok 'grep -q "\"dram.latency\": \[\"40\", \"160\"\]" $tmp/sw/sweep.json &&
    [ "$(grep -c "\"point\": " $tmp/sw/sweep.json)" = 8 ] &&
    grep -q "\"point\": \"$p2\", \"scene\": \"scenes/cornell.json\", \"params\": {\"accel.traversal\": \"full-stack\", \"dram.latency\": \"160\"}, \"exit\": 0, \"cycles\": $(col $csv $p2 cycles)," $tmp/sw/sweep.json' \
   "sweep.json: want the grid, 8 points and each point's parameters and figures"
# sweep.html: the table and, per grid, 7 statistics against it, one line
# per scene and value of the other grid; self-contained, shown by Chromium
html=$tmp/sw/sweep.html
ok '[ "$(grep -c "<svg" $html)" = 14 ] && grep -q "cycles_per_ray against dram.latency" $html &&
    grep -q "room accel.traversal=restart-trail" $html && grep -q "<td>$(col $csv $p2 cycles)</td>" $html' \
   "sweep.html: want 14 plots, their series and the table: $(grep -c '<svg' $html) plots"
page_ok "$html" sweep.html

# resumable: a rerun keeps every point and writes the same table
cp "$csv" "$tmp/first.csv"
sweep > "$tmp/b.out" 2> "$tmp/b.err"
rc=$?
ok '[ "$rc" = 0 ] && grep -q "8 points (0 run, 8 kept" $tmp/b.out && cmp -s $csv $tmp/first.csv' \
   "sweep rerun: want every point kept and the same sweep.csv: $(cat $tmp/b.out $tmp/b.err)"
rm "$tmp/sw/$p3/sweep-point.txt"
sweep > "$tmp/c.out" 2> "$tmp/c.err"
nohost() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "host_seconds") h = i }
  { $h = ""; print }' "$1"; }
ok 'grep -q "8 points (1 run, 7 kept" $tmp/c.out && [ "$(nohost $csv)" = "$(nohost $tmp/first.csv)" ]' \
   "sweep: a point without its record runs again (the same figures but host time), the rest are kept: $(cat $tmp/c.out)"

# a failing point (here the watchdog stops its launch) is reported with its
# error; the others finish
"$bin" sweep --scene scenes/cornell.json --grid sim.max_cycles=0,50 --res 16x16 --spp 1 --engine rtl \
  --out "$tmp/sf" > "$tmp/f.out" 2> "$tmp/f.err"
rc=$?
ok '[ "$rc" = 1 ] && [ "$(grep -c . $tmp/f.err)" = 1 ] &&
    grep -q "rtsim sweep: point cornell_sim.max_cycles=50 failed (exit 3): rtsim: accelerator watchdog" $tmp/f.err &&
    [ "$(col $tmp/sf/sweep.csv cornell_sim.max_cycles=0 exit)" = 0 ] &&
    [ "$(col $tmp/sf/sweep.csv cornell_sim.max_cycles=50 exit)" = 3 ] &&
    grep -q "\"exit\": 3, \"error\": \"rtsim: accelerator watchdog" $tmp/sf/sweep.json' \
   "sweep with a failing point: want exit 1, one line naming it, the other point done: $(cat $tmp/f.err)"

# bad command lines: one line, exit 2, nothing run
refused "unknown parameter (did you mean accel.slots?) (in rtsim sweep's point cornell_accel.slotz=4)" \
  --scene scenes/cornell.json --grid accel.slotz=4 --out "$tmp/bad"
refused "expected KEY=V1,V2" --scene scenes/cornell.json --grid accel.slots --out "$tmp/bad"
refused "an empty value" --scene scenes/cornell.json --grid accel.slots=4,,8 --out "$tmp/bad"
refused "given twice" --scene scenes/cornell.json --grid accel.slots=4 --grid accel.slots=8 --out "$tmp/bad"
refused "at least one --grid" --scene scenes/cornell.json --out "$tmp/bad"
refused "out DIR is required" --scene scenes/cornell.json --grid accel.slots=4
refused "cannot use --traversal parent-backtrack" --scene scenes/cornell.json --engine golden \
  --grid accel.exec=mimd,packet:8 --traversal parent-backtrack --out "$tmp/bad"
v1000=$(seq -s, 1 1000)
refused "rtsim sweep: 1 scene x 1000 accel.clock_mhz x 1000 dram.latency x 1000 cache.ways make more than the limit of 100000 points (split the sweep)" \
  --scene scenes/cornell.json --grid accel.clock_mhz=$v1000 --grid dram.latency=$v1000 --grid cache.ways=$v1000 \
  --out "$tmp/bad"
ok '[ ! -e $tmp/bad ]' "a refused sweep created its output directory"

# a spec, a record or a log is data read by the bounded regular-file reader:
# a device or a FIFO is refused at once, not read or waited on
refused "rtsim sweep: --spec /dev/zero: not a regular file (a character device)" --spec /dev/zero --task 0
mkfifo "$tmp/fifo"
refused "rtsim sweep: --spec $tmp/fifo: not a regular file (a FIFO)" --spec "$tmp/fifo" --task 0
# a spec names cwd, rtsim and out once, out its own folder, rtsim the program
# reading it: appended or edited lines cannot redirect a task
spec=$tmp/sw/sweep-spec.txt
cp "$spec" "$tmp/spec.orig"
echo "out /etc" >> "$spec"
refused "rtsim sweep: --spec $spec:$(wc -l < "$spec"): a second out entry (a spec names each of cwd, rtsim and out once)" \
  --spec "$spec" --task 0
sed "s#^out .*#out /etc#" "$tmp/spec.orig" > "$spec"
refused "rtsim sweep: --spec $spec: out /etc is not the folder the spec is in ($tmp/sw)" --spec "$spec" --task 0
sed "s#^rtsim .*#rtsim /bin/true#" "$tmp/spec.orig" > "$spec"
refused "rtsim sweep: --spec $spec: rtsim /bin/true is not this rtsim ($(realpath $bin))" --spec "$spec" --task 0
cp "$tmp/spec.orig" "$spec"
# a point's record that is a device: --collect says so, a resume runs the
# point again (neither hangs); a record that cannot be written makes the exit 1
ln -sf /dev/zero "$tmp/sw/$p3/sweep-point.txt"
timeout 60 "$bin" sweep --collect "$tmp/sw" > "$tmp/d.out" 2> "$tmp/d.err"
rc=$?
ok '[ "$rc" = 1 ] && [ "$(grep -c . $tmp/d.err)" = 1 ] &&
    grep -qF "rtsim sweep: point $p3 (task 2) missing: its record $tmp/sw/$p3/sweep-point.txt cannot be read: not a regular file (a character device)" $tmp/d.err' \
   "--collect with a device as a record: want exit 1 and the record named: rc $rc, $(cat $tmp/d.out $tmp/d.err)"
timeout 120 bash -c "$(declare -f sweep); bin=$bin tmp=$tmp sweep" > "$tmp/e.out" 2> "$tmp/e.err"
rc=$?
ok '[ "$rc" = 0 ] && grep -q "8 points (1 run, 7 kept" $tmp/e.out && [ -f $tmp/sw/$p3/sweep-point.txt ] &&
    [ ! -L $tmp/sw/$p3/sweep-point.txt ]' \
   "resume with a device as a record: want the point run again and its record a file: rc $rc, $(cat $tmp/e.out $tmp/e.err)"
rm "$tmp/sw/$p3/sweep-point.txt" && mkdir "$tmp/sw/$p3/sweep-point.txt"
timeout 120 bash -c "$(declare -f sweep); bin=$bin tmp=$tmp sweep" > "$tmp/g.out" 2> "$tmp/g.err"
rc=$?
ok '[ "$rc" = 1 ] && grep -q "^rtsim sweep: cannot write $tmp/sw/$p3/sweep-point.txt: rename: Is a directory$" $tmp/g.err &&
    grep -q "^rtsim sweep: the record of 1 point could not be written (above); a resume runs it again$" $tmp/g.err' \
   "a record that cannot be written: want exit 1 and the reason: rc $rc, $(cat $tmp/g.out $tmp/g.err)"
rmdir "$tmp/sw/$p3/sweep-point.txt"

# A sweep stopped (SIGTERM to its process group, as a terminal's Ctrl-C
# reaches it) before its later points start leaves no empty point folder:
# a point's folder is made as it starts
setsid "$bin" sweep --scene scenes/cornell.json --grid render.seed=1,2,3,4,5,6 --res 64x64 --spp 2 \
  --engine golden -j 1 --out "$tmp/stopped" --quiet > /dev/null 2>&1 &
spid=$!
sleep 1.5
kill -TERM -- -"$spid" 2> /dev/null
wait "$spid" 2> /dev/null
empty=$(find "$tmp/stopped" -mindepth 1 -maxdepth 1 -type d -empty | wc -l)
made=$(find "$tmp/stopped" -mindepth 1 -maxdepth 1 -type d | wc -l)
ok '[ "$empty" = 0 ] && [ "$made" -lt 6 ]' \
   "a stopped sweep: $empty empty point folders of $made (want none, and fewer than the 6 points)"

echo "rtsim-sweep: $checks checks, $failures failed -> $([ "$failures" = 0 ] && [ "$checks" -gt 0 ] && echo PASS || echo FAIL)"
[ "$failures" = 0 ] && [ "$checks" -gt 0 ]
