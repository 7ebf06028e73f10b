#!/usr/bin/env bash
# End to end: build/rtsim on the Cornell box, small images. The same image
# (stats image.digest: a hash of the float pixels) from both engines, every
# traversal scheme, BVH2 and BVH4, quantum sizes of 1, 100 and 10,000 cycles
# and under --check (every hit record compared with the C model) and
# --trace (an FST waveform that grows with its window), the execution
# schemes on the golden engine; the same cycle count
# across quantum sizes; --set and presets in
# config.json; the camera rays' heatmaps summing to the bounce-0 counters,
# with cycles per ray on the RTL engine;
# the documented errors and exit codes, with stats still
# written when a run is stopped.
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=build/rtsim
export SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1
scene=scenes/cornell.json
suite=rtsim
. tests/sim/check_lib.sh
run() {   # run NAME ARGS...: rtsim into $tmp/NAME, quiet, exit code in $tmp/NAME.rc
  local name=$1; shift
  "$bin" --scene "$scene" --res 24x24 --spp 1 --out "$tmp/$name" --quiet "$@" \
    > "$tmp/$name.log" 2>&1
  echo $? > "$tmp/$name.rc"
}

run ref --engine rtl --traversal short-stack:8
ok '[ "$(cat $tmp/ref.rc)" = 0 ] && [ -s $tmp/ref/image.exr ] && [ -s $tmp/ref/image.png ]' \
   "the reference run failed: $(cat $tmp/ref.log)"
ref=$(stat "$tmp/ref" image.digest)
ref_cycles=$(stat "$tmp/ref" sim.cycles)
ok '[ -n "$ref" ] && [ "$(stat $tmp/ref rays.total)" -gt 500 ]' "no image digest or too few rays"
# every statistic has a description and a unit: "name value  # what (unit)"
nodesc() { awk 'NF > 0 && $1 !~ /^#/ && $0 !~ /# [^#]+ \([^()]+\) *$/ { n++ } END { print n + 0 }' "$1/stats.txt"; }
ok '[ "$(nodesc $tmp/ref)" = 0 ] && [ "$(grep -c "#" $tmp/ref/stats.txt)" -gt 300 ]' \
   "stats.txt: $(nodesc $tmp/ref) statistics without a description and a unit"
# without --quiet and with stderr not a terminal: no progress line, nothing on stderr
"$bin" --scene "$scene" --res 16x16 --spp 3 --engine golden --out "$tmp/noprog" > "$tmp/noprog.out" 2> "$tmp/noprog.err"
noprog_rc=$?
ok '[ $noprog_rc = 0 ] && [ ! -s $tmp/noprog.err ] && ! grep -q "ETA" $tmp/noprog.out' \
   "a run whose stderr is not a terminal printed a progress line: $(head -c 200 $tmp/noprog.err)"
for v in "golden|--engine golden --traversal short-stack:8" \
         "full|--traversal full-stack --set accel.stack_onchip=2" \
         "short1|--traversal short-stack:1" "restart|--traversal restart-trail" \
         "parent|--traversal parent-backtrack" "bvh4|--bvh 4" \
         "gfull|--engine golden --traversal parent-backtrack --bvh 4" \
         "q1|--set platform.quantum_cycles=1" "q100|--set platform.quantum_cycles=100" \
         "q10k|--set platform.quantum_cycles=10000" \
         "stencil|--set render.wavefront=stencil" \
         "gstencil|--engine golden --set render.wavefront=stencil --traversal restart-trail" \
         "gpacket8|--engine golden --exec packet:8 --set accel.box_lanes=8 --set accel.tri_lanes=8" \
         "gpacket4|--engine golden --exec packet:4 --traversal full-stack --set accel.stack_onchip=2 --bvh 4" \
         "gpacket16|--engine golden --exec packet:16 --traversal restart-trail" \
         "gxstencil|--engine golden --exec stencil --traversal parent-backtrack" \
         "xstencil|--exec stencil --traversal parent-backtrack --check" \
         "xpacket8|--exec packet:8 --traversal short-stack:2 --check" \
         "xpacket4|--exec packet:4 --traversal full-stack --set accel.stack_onchip=2 --bvh 4 --check" \
         "gxpacket4|--engine golden --exec packet:4 --traversal full-stack --set accel.stack_onchip=2 --bvh 4" \
         "xpacket16|--exec packet:16 --traversal restart-trail" \
         "gsimd8|--engine golden --exec simd:8 --traversal full-stack" \
         "gsimd8p|--engine golden --exec simd:8+persistent --traversal full-stack" \
         "gsimd8ii|--engine golden --exec simd:8:if-if+persistent --traversal restart-trail --bvh 4" \
         "gsimd32|--engine golden --exec simd:32:while-while --traversal parent-backtrack --set accel.slots=32" \
         "xsimd8|--exec simd:8 --traversal full-stack --check" \
         "xsimd4ii|--exec simd:4:if-if --traversal restart-trail --bvh 4" \
         "gxsimd4ii|--engine golden --exec simd:4:if-if --traversal restart-trail --bvh 4" \
         "xsimd16p|--exec simd:16+persistent --traversal parent-backtrack"; do
  name=${v%%|*}; args=${v#*|}
  run "$name" $args
  ok '[ "$(cat $tmp/$name.rc)" = 0 ] && [ "$(stat $tmp/$name image.digest)" = "$ref" ]' \
     "$name ($args): image differs from the reference (or the run failed: $(cat $tmp/$name.log))"
done
run chk --check
ok '[ "$(cat $tmp/chk.rc)" = 0 ] && [ "$(stat $tmp/chk image.digest)" = "$ref" ] &&
    [ "$(stat $tmp/chk check.hits_compared)" = "$(stat $tmp/chk rays.total)" ]' \
   "--check: want every hit record compared and the same image: $(cat $tmp/chk.log)"
mkdir -p "$tmp/waves"
run tr1 --trace "$tmp/waves/a.fst" --trace-window 100:600
run tr2 --trace "$tmp/waves/b.fst" --trace-window 100:3000
ok '[ "$(cat $tmp/tr1.rc)" = 0 ] && [ "$(stat $tmp/tr1 image.digest)" = "$ref" ] && [ -s $tmp/waves/a.fst ] &&
    [ $(wc -c < $tmp/waves/b.fst) -gt $(wc -c < $tmp/waves/a.fst) ]' \
   "--trace: want an FST file growing with the window and the same image: $(cat $tmp/tr1.log)"
# The camera rays' heatmaps (heatmaps.exr: per pixel the nodes visited and
# triangle tests summed over the passes) add up to the extend launches'
# counters of bounce 0, on both engines, under packets and the stencil, and
# over 3 passes; the PNGs are 11 times the image (at least 256 wide) with a
# 40-pixel legend.
run spp3 --engine golden --spp 3
heat_channels() { oiiotool --info -v "$tmp/$1/heatmaps.exr" | sed -n 's/^ *channel list: //p'; }
heat_sum() {   # heat_sum RUN CHANNEL: the named channel's sum over the pixels
  oiiotool --dumpdata "$tmp/$1/heatmaps.exr" |
    awk -v names="$(heat_channels $1)" -v want="$2" '
      BEGIN { n = split(names, ch, ", "); for (k = 1; k <= n; k++) if (ch[k] == want) c = k }
      /^ *Pixel/ { sub(/^[^:]*: */, ""); s += $c } END { printf "%.0f", c ? s : -1 }'
}
for name in ref golden gpacket8 stencil spp3; do
  ok '[ "$(stat $tmp/$name pt.bounce.0.nodes)" -gt 0 ] &&
      [ "$(heat_sum $name nodes)" = "$(stat $tmp/$name pt.bounce.0.nodes)" ] &&
      [ "$(heat_sum $name tri_tests)" = "$(stat $tmp/$name pt.bounce.0.tri_tests)" ]' \
     "$name: heatmap sums $(heat_sum $name nodes), $(heat_sum $name tri_tests) differ from pt.bounce.0.nodes $(stat $tmp/$name pt.bounce.0.nodes), tri_tests $(stat $tmp/$name pt.bounce.0.tri_tests)"
done
# The RTL engine adds each camera ray's cycles from its record's fetch to its
# hit record's write: at least the cache hit latency (2) per node visited,
# in every pixel, and one histogram entry per camera ray; the untimed golden
# engine has no such channel.
cyc_min() {   # the smallest cycles / nodes over the pixels
  oiiotool --dumpdata "$tmp/$1/heatmaps.exr" | awk '/^ *Pixel/ { sub(/^[^:]*: */, "");
    r = $1 / $2; if (m == "" || r < m) m = r } END { print m }'
}
hist_total() { awk -v p="hist.$2.cycles." 'index($1, p) == 1 { s += $2 } END { print s + 0 }' "$tmp/$1/stats.txt"; }
ok '[ "$(heat_channels ref)" = "cycles, nodes, tri_tests" ] && [ "$(heat_channels golden)" = "nodes, tri_tests" ] &&
    awk "BEGIN { exit !($(cyc_min ref) >= 2) }" && [ "$(hist_total ref camera)" = 576 ] &&
    [ "$(hist_total ref shadow)" = "$(stat $tmp/ref rays.shadow)" ] && [ -s $tmp/ref/heat_cycles.png ]' \
   "cycles per ray: channels $(heat_channels ref) / $(heat_channels golden), cycles per node at least $(cyc_min ref), $(hist_total ref camera) camera rays in the histogram"
ok '[ "$(stat $tmp/spp3 pt.bounce.0.live)" = 1728 ] &&
    [ "$(heat_sum spp3 nodes)" -gt $((2 * $(heat_sum golden nodes))) ] &&
    oiiotool --info $tmp/ref/heat_nodes.png | grep -q "264 x  304, 3 channel" &&
    oiiotool --info $tmp/ref/heat_tri_tests.png | grep -q "264 x  304, 3 channel"' \
   "heatmaps: want 3 x 576 camera rays summed and 264x304 PNGs: $(oiiotool --info $tmp/ref/heat_nodes.png)"
for q in q1 q100 q10k; do
  ok '[ "$(stat $tmp/$q sim.cycles)" = "$ref_cycles" ]' "$q: cycle count differs from the reference"
done
ok '[ "$(stat $tmp/golden sim.cycles)" = 0 ] && [ "$(stat $tmp/ref sim.cycles)" -gt 0 ]' \
   "cycle counts: golden should be untimed, rtl timed"

ok '[ "$(stat $tmp/stencil rays.masked)" -gt 0 ] && [ "$(stat $tmp/ref rays.masked)" = 0 ] &&
    [ "$(stat $tmp/ref pt.bounce.1.live_fraction)" = 1 ] &&
    awk "BEGIN { exit !($(stat $tmp/stencil pt.bounce.1.live_fraction) < 1) }"' \
   "stencil: want masked lanes and a live fraction below 1 at bounce 1, compaction none"
# execution schemes (docs/execution-schemes.md): packets share node fetches
# and leave lanes idle, the stencil leaves slots disabled; mimd uses every lane
lt() { awk "BEGIN { exit !($1 < $2) }"; }
ok '[ "$(stat $tmp/ref util.simd_efficiency)" = 1 ] && [ "$(stat $tmp/golden exec.packets)" = 0 ] &&
    [ "$(stat $tmp/golden exec.node_fetches)" = "$(stat $tmp/golden trav.nodes)" ]' \
   "mimd: want simd efficiency 1, no packets and a node fetch per node visit"
ok 'lt 0 "$(stat $tmp/gpacket8 util.simd_efficiency)" && lt "$(stat $tmp/gpacket8 util.simd_efficiency)" 1 &&
    lt 0 "$(stat $tmp/gpacket8 exec.packets)" &&
    lt "$(stat $tmp/gpacket8 exec.node_fetches_per_ray)" "$(stat $tmp/golden exec.node_fetches_per_ray)"' \
   "packet:8 with 8 lanes: want a simd efficiency in (0, 1) and fewer node fetches per ray than mimd"
ok '[ "$(stat $tmp/gpacket4 util.simd_efficiency)" = 1 ] && lt 0 "$(stat $tmp/gpacket4 trav.spill_bytes)"' \
   "packet:4 with one lane and 2 stack entries on chip: want efficiency 1 and stack spills"
# the share of a packet's rays at its node fetches: what simd efficiency with
# one lane cannot show; 1 under mimd; higher for camera rays than bounces
occ() { awk -v v="$(stat $1 trav.nodes)" -v f="$(stat $1 exec.node_fetches)" -v w=$2 'BEGIN { printf "%.6g", v / (w * f) }'; }
ok '[ "$(stat $tmp/golden exec.node_occupancy)" = 1 ] && [ "$(stat $tmp/gpacket4 exec.node_occupancy)" = "$(occ $tmp/gpacket4 4)" ] &&
    lt "$(stat $tmp/gpacket4 exec.node_occupancy)" 1 && lt 0 "$(stat $tmp/gpacket4 exec.node_occupancy)" &&
    [ "$(stat $tmp/xpacket16 exec.node_occupancy)" = "$(occ $tmp/xpacket16 16)" ] &&
    lt "$(stat $tmp/xpacket16 pt.bounce.1.node_occupancy)" "$(stat $tmp/xpacket16 pt.bounce.0.node_occupancy)"' \
   "node occupancy: want 1 under mimd, trav.nodes over W x node fetches under packets, camera rays above bounce 1: mimd $(stat $tmp/golden exec.node_occupancy), packet:4 $(stat $tmp/gpacket4 exec.node_occupancy) ($(occ $tmp/gpacket4 4)), packet:16 $(stat $tmp/xpacket16 exec.node_occupancy) ($(occ $tmp/xpacket16 16)), bounces $(stat $tmp/xpacket16 pt.bounce.0.node_occupancy) $(stat $tmp/xpacket16 pt.bounce.1.node_occupancy)"
ok 'lt 0 "$(stat $tmp/gxstencil stencil.passes)" && lt "$(stat $tmp/gxstencil stencil.enabled_fraction)" 1 &&
    [ -z "$(stat $tmp/golden stencil.passes)" ]' \
   "stencil: want passes with an enabled fraction below 1 (and no stencil stats under mimd)"
for k in setup node leaf pop; do
  ok '[ -n "$(stat $tmp/xstencil stencil.$k.steps)" ] &&
      [ "$(stat $tmp/xstencil stencil.$k.steps)" = "$(stat $tmp/gxstencil stencil.$k.steps)" ]' \
     "stencil $k steps: RTL $(stat $tmp/xstencil stencil.$k.steps), C model $(stat $tmp/gxstencil stencil.$k.steps)"
done
# SIMD lockstep (golden): the lanes of the groups' issues by outcome sum to W
# x issues; every step of mimd's rays runs once (the stencil's steps); the
# groups are less efficient on the first diffuse bounce than on camera rays
lanes_sum() {
  awk '$1 ~ /^lockstep\.(useful_(setup|node|leaf|pop)|idle_divergence|idle_wait|idle_no_work)$/ { s += $2 }
       END { print s + 0 }' "$tmp/$1/stats.txt"
}
for v in gsimd8 gsimd8p gsimd8ii gsimd32; do
  ok '[ "$(lanes_sum $v)" = "$(stat $tmp/$v lockstep.lane_issues)" ] &&
      [ "$(stat $tmp/$v lockstep.useful_node)" = "$(stat $tmp/$v trav.nodes)" ] &&
      [ "$(stat $tmp/$v lockstep.useful_leaf)" = "$(stat $tmp/$v trav.leaves)" ] &&
      lt 0 "$(stat $tmp/$v lockstep.efficiency)" && lt "$(stat $tmp/$v lockstep.efficiency)" 1 &&
      lt "$(stat $tmp/$v pt.bounce.1.lockstep_efficiency)" "$(stat $tmp/$v pt.bounce.0.lockstep_efficiency)" &&
      [ "$(stat $tmp/$v exec.node_fetches)" = "$(stat $tmp/$v trav.nodes)" ] &&
      [ -z "$(stat $tmp/$v stencil.passes)" ]' \
     "$v lockstep: lanes $(lanes_sum $v) of $(stat $tmp/$v lockstep.lane_issues), nodes $(stat $tmp/$v lockstep.useful_node) of $(stat $tmp/$v trav.nodes), efficiency $(stat $tmp/$v lockstep.efficiency), camera $(stat $tmp/$v pt.bounce.0.lockstep_efficiency), bounce 1 $(stat $tmp/$v pt.bounce.1.lockstep_efficiency)"
done
# on the RTL engine: under group refill each group's issues are its batch's,
# so every lockstep counter equals the golden engine's but the split of the
# empty lanes (rays left or not, which depends on timing)
empty_lanes() { echo $(( $(stat $tmp/$1 lockstep.idle_wait) + $(stat $tmp/$1 lockstep.idle_no_work) )); }
for p in "xsimd8 gsimd8" "xsimd4ii gxsimd4ii"; do
  read -r x g <<< "$p"
  for k in issues lane_issues useful_setup useful_node useful_leaf useful_pop idle_divergence node.issues leaf.issues; do
    ok '[ -n "$(stat $tmp/$x lockstep.$k)" ] && [ "$(stat $tmp/$x lockstep.$k)" = "$(stat $tmp/$g lockstep.$k)" ]' \
       "$x lockstep.$k: RTL $(stat $tmp/$x lockstep.$k), golden $(stat $tmp/$g lockstep.$k)"
  done
  ok '[ "$(empty_lanes $x)" = "$(empty_lanes $g)" ]' "$x empty lanes: RTL $(empty_lanes $x), golden $(empty_lanes $g)"
done
ok '[ "$(lanes_sum xsimd16p)" = "$(stat $tmp/xsimd16p lockstep.lane_issues)" ] &&
    [ "$(stat $tmp/xsimd16p lockstep.useful_node)" = "$(stat $tmp/xsimd16p trav.nodes)" ] &&
    [ "$(stat $tmp/xsimd8 check.hits_compared)" = "$(stat $tmp/xsimd8 rays.total)" ]' \
   "RTL simd:16+persistent: lanes $(lanes_sum xsimd16p) of $(stat $tmp/xsimd16p lockstep.lane_issues); simd:8 --check compared $(stat $tmp/xsimd8 check.hits_compared) of $(stat $tmp/xsimd8 rays.total)"
ok '[ "$(stat $tmp/gsimd8 lockstep.group_lanes)" = 8 ] && [ "$(stat $tmp/gsimd8 lockstep.groups)" = 2 ] &&
    [ "$(stat $tmp/gsimd32 lockstep.groups)" = 1 ] && lt 0 "$(stat $tmp/gsimd8 lockstep.idle_wait)" &&
    [ "$(stat $tmp/gsimd8p lockstep.idle_wait)" = 0 ] &&
    "$bin" --scene "$scene" --res 8x8 --spp 1 --engine golden --exec simd:4 --out $tmp/simdsum |
      grep -q "^  lockstep efficiency  *0\.[0-9]* of 4 lanes (camera "' \
   "lockstep: groups of 8 (2) and 32 (1), lanes waiting for their group only without +persistent, a summary row"
# packets on the RTL engine: the C model's node fetches, unit issues and
# stack traffic (golden engine, same launch), and fewer fetches than mimd
for k in exec.packets exec.node_fetches exec.box_issues exec.tri_issues exec.tri_fetches \
         trav.push_bytes trav.spill_bytes trav.fill_bytes trav.restarts; do
  ok '[ -n "$(stat $tmp/xpacket4 $k)" ] && [ "$(stat $tmp/xpacket4 $k)" = "$(stat $tmp/gxpacket4 $k)" ]' \
     "packet:4 $k: RTL $(stat $tmp/xpacket4 $k), C model $(stat $tmp/gxpacket4 $k)"
done
ok 'lt 0 "$(stat $tmp/xpacket4 trav.spill_bytes)" && lt 0 "$(stat $tmp/xpacket16 trav.restarts)" &&
    lt "$(stat $tmp/xpacket8 exec.node_fetches_per_ray)" "$(stat $tmp/ref exec.node_fetches_per_ray)"' \
   "RTL packets: want spills, restarts and fewer node fetches per ray than mimd"
# slot-cycles (an accelerator built with ACCEL_SLOT_STATS=1): every slot in
# every launch cycle in one class, held only under the stencil; none from
# the default build or the golden engine
if [ -n "$(stat $tmp/ref slots.cycles)" ]; then
  ok '[ "$(stat $tmp/ref slots.cycles)" = "$((16 * $(stat $tmp/ref sim.launch_cycles)))" ] &&
      [ "$(stat $tmp/xstencil slots.cycles)" = "$((16 * $(stat $tmp/xstencil sim.launch_cycles)))" ] &&
      [ "$(stat $tmp/ref slots.held)" = 0 ] && [ "$(stat $tmp/xstencil slots.held)" -gt 0 ]' \
     "slot-cycles: want 16 x the launch cycles, held only under the stencil"
fi
ok '[ -z "$(stat $tmp/golden slots.cycles)" ] && [ -n "$(stat $tmp/ref sim.launch_cycles)" ]' \
   "slot-cycles from the untimed golden engine, or no sim.launch_cycles"
ok '[ "$(stat $tmp/xstencil check.hits_compared)" = "$(stat $tmp/xstencil rays.total)" ] &&
    [ "$(stat $tmp/xstencil sim.cycles)" -gt "$ref_cycles" ]' \
   "RTL stencil: want every hit record checked and more cycles than mimd"
run seed2 --engine rtl --traversal short-stack:8 --seed 2
ok '[ "$(cat $tmp/seed2.rc)" = 0 ] && [ "$(stat $tmp/seed2 image.digest)" != "$ref" ]' \
   "--seed 2 should give another image than seed 1"
ok '[ "$(stat $tmp/ref image.passes)" = 1 ] && [ "$(stat $tmp/ref pt.deepest)" -gt 1 ]' \
   "the reference should have 1 pass and paths of more than one segment"

# checkpoints and Ctrl-C: the image appears while the render runs; SIGINT
# ends it after the current pass with the image and stats written, exit 130
"$bin" --scene "$scene" --res 16x16 --spp 65536 --engine golden --checkpoint-every 1 \
  --out "$tmp/int" --quiet > "$tmp/int.log" 2>&1 &
pid=$!
for _ in $(seq 900); do [ -s "$tmp/int/image.exr" ] && [ -s "$tmp/int/image.png" ] && break; sleep 0.1; done
ok '[ -s $tmp/int/image.exr ] && [ -s $tmp/int/image.png ]' "--checkpoint-every 1: no image while the render runs"
kill -INT "$pid"
wait "$pid"
echo $? > "$tmp/int.rc"
ok '[ "$(cat $tmp/int.rc)" = 130 ] && grep -q "interrupted" $tmp/int.log' \
   "SIGINT: want exit 130 and a message, got $(cat $tmp/int.rc): $(cat $tmp/int.log)"
ok 'p=$(stat $tmp/int image.passes); [ -n "$p" ] && [ "$p" -ge 1 ] && [ "$p" -lt 65536 ] && [ -s $tmp/int/stats.json ]' \
   "SIGINT: want stats with the passes done"

# SIGTERM is handled like SIGINT: the passes done are written, exit 143, no temporary file left
"$bin" --scene "$scene" --res 16x16 --spp 65536 --engine golden --checkpoint-every 1 \
  --out "$tmp/term" --quiet > "$tmp/term.log" 2>&1 &
pid=$!
for _ in $(seq 900); do [ -s "$tmp/term/image.exr" ] && break; sleep 0.1; done
kill -TERM "$pid"
wait "$pid"
echo $? > "$tmp/term.rc"
ok '[ "$(cat $tmp/term.rc)" = 143 ] && grep -q "interrupted by SIGTERM" $tmp/term.log' \
   "SIGTERM: want exit 143 and a message, got $(cat $tmp/term.rc): $(cat $tmp/term.log)"
ok 'p=$(stat $tmp/term image.passes); [ -n "$p" ] && [ "$p" -ge 1 ] && [ "$p" -lt 65536 ] &&
    [ -s $tmp/term/stats.json ] && [ -s $tmp/term/image.png ] && ! ls $tmp/term | grep -q tmp' \
   "SIGTERM: want the image and stats of the passes done and no temporary file: $(ls $tmp/term)"

# a write that fails (a file size limit of 2 KiB, SIGXFSZ ignored: write()
# fails with EFBIG as on a full disk): one line, exit 1, the previous images
# byte for byte, no temporary file; at the end and at a checkpoint
"$bin" --scene "$scene" --res 32x32 --spp 1 --engine golden --out "$tmp/full" --quiet > /dev/null 2>&1
cp "$tmp/full/image.exr" "$tmp/full.exr"; cp "$tmp/full/image.png" "$tmp/full.png"
for v in "end|--spp 1" "ckpt|--spp 4 --checkpoint-every 1"; do
  name=${v%%|*}; args=${v#*|}
  (ulimit -f 2; trap '' XFSZ; exec "$bin" --scene "$scene" --res 32x32 --engine golden --seed 2 $args \
     --out "$tmp/full" --quiet) > /dev/null 2> "$tmp/full.$name.err"
  echo $? > "$tmp/full.$name.rc"
  ok '[ "$(cat $tmp/full.$name.rc)" = 1 ] && [ "$(wc -l < $tmp/full.$name.err)" = 1 ] &&
      grep -q "^rtsim: .*cannot write $tmp/full/image.exr: File too large" $tmp/full.$name.err' \
     "write failure ($name): want exit 1 and one line, got $(cat $tmp/full.$name.rc): $(cat $tmp/full.$name.err)"
  ok 'cmp -s $tmp/full/image.exr $tmp/full.exr && cmp -s $tmp/full/image.png $tmp/full.png &&
      ! ls $tmp/full | grep -q tmp' "write failure ($name): the previous images changed or a temporary file is left"
done
ok 'grep -q "checkpoint after pass 1: .*(the render stopped; the images are the previous ones)" $tmp/full.ckpt.err' \
   "checkpoint write failure: want the pass and that the render stopped: $(cat $tmp/full.ckpt.err)"

# configuration: a preset and a --set, as config.json records them
run cfg --config sim/configs/presets.json:small-cache --set dram.latency=37
ok 'grep -q "\"dram.latency\": *37" $tmp/cfg/config.json' "--set dram.latency=37 not in config.json"
ok 'grep -q "\"cache.capacity_bytes\": *8192" $tmp/cfg/config.json' "preset small-cache not in config.json"
ok 'grep -q "preset:small-cache" $tmp/cfg/config.json' "the preset is not named as a source"

# the terminal summary (without --quiet) says what stats.txt says
"$bin" --scene "$scene" --res 16x16 --spp 1 --out "$tmp/sum" > "$tmp/sum.out" 2> "$tmp/sum.err"
sum_rc=$?
ok '[ "$sum_rc" = 0 ] && grep -q "^rtsim: done" $tmp/sum.out &&
    [ "$(awk "/simulated cycles/ { print \$3 }" $tmp/sum.out)" = "$(stat $tmp/sum sim.cycles)" ] &&
    [ "$(awk "/^  rays  / { print \$2 }" $tmp/sum.out)" = "$(stat $tmp/sum rays.total)" ] &&
    grep -q "wrote  *$tmp/sum/" $tmp/sum.out && [ ! -s $tmp/sum.err ] &&
    [ "$(wc -l < $tmp/sum.out)" -ge 12 ] && [ "$(wc -l < $tmp/sum.out)" -le 24 ]' \
   "the terminal summary: want 12 to 24 lines matching stats.txt and nothing on stderr (no terminal): $(cat $tmp/sum.out $tmp/sum.err)"
# --version and config.json name the source tree's commit rtsim was built from
ver=$("$bin" --version)
ok '[ "$(grep -o "\"rtsim\": \"[^\"]*\"" $tmp/sum/config.json)" = "\"rtsim\": \"$ver\"" ] &&
    if git rev-parse --git-dir > /dev/null 2>&1; then
      case "$ver" in "rtsim "*" (source "*"$(git rev-parse --short HEAD)"*")") true ;; *) false ;; esac
    else
      case "$ver" in "rtsim "*" (source unknown)") true ;; *) false ;; esac
    fi' \
   "--version and config.json: want the same version naming the commit $(git rev-parse --short HEAD 2>/dev/null): $ver; $(grep -o "\"rtsim\": \"[^\"]*\"" $tmp/sum/config.json)"
# under --check it says the check passed, and it names the dumps written
"$bin" --scene "$scene" --res 16x16 --spp 1 --check --out "$tmp/sumc" --dump-hits "$tmp/sumc/h.rthd" \
  --dump-geometry "$tmp/sumc/g.ply" > "$tmp/sumc.out" 2> "$tmp/sumc.err"
rc=$?
ok '[ "$rc" = 0 ] && grep -qx "  check  *passed: $(stat $tmp/sumc check.hits_compared) hit records equal the C model.s" $tmp/sumc.out &&
    [ "$(stat $tmp/sumc check.hits_compared)" = "$(stat $tmp/sumc rays.total)" ] &&
    grep -qx "  wrote  *$tmp/sumc/h.rthd (hit dump)" $tmp/sumc.out && grep -qx "  wrote  *$tmp/sumc/g.ply (geometry)" $tmp/sumc.out' \
   "the summary under --check with dumps: want the check passed and both dumps named: $(cat $tmp/sumc.out $tmp/sumc.err)"

# on a terminal (script(1) gives one): a progress line per pass; none with --quiet
if command -v script > /dev/null; then
  script -qc "$bin --scene $scene --res 16x16 --spp 3 --engine golden --out $tmp/pty" /dev/null \
    > "$tmp/pty.out" 2>&1
  script -qc "$bin --scene $scene --res 16x16 --spp 3 --engine golden --out $tmp/ptyq --quiet" /dev/null \
    > "$tmp/ptyq.out" 2>&1
  ok '[ "$(tr "\r" "\n" < $tmp/pty.out | grep -c "pass [1-3] of 3, .* M rays/s, ETA")" = 3 ] &&
      ! grep -q "pass" $tmp/ptyq.out' \
     "progress on a terminal: want 3 pass lines, none with --quiet: $(tr "\r" "\n" < $tmp/pty.out)"
fi

# no SystemC banner, whatever the environment: a bad flag is exactly one line
out=$(env -u SYSTEMC_DISABLE_COPYRIGHT_MESSAGE "$bin" --bogus 2>&1)
ok '[ "$(echo "$out" | wc -l)" = 1 ] && ! echo "$out" | grep -qi copyright' \
   "without SYSTEMC_DISABLE_COPYRIGHT_MESSAGE: want one line for a bad flag, got: $out"
out=$(env -u SYSTEMC_DISABLE_COPYRIGHT_MESSAGE "$bin" --scene "$scene" --res 8x8 --spp 1 --engine golden \
  --exec packet:4 --out "$tmp/banner" 2>&1)
ok '! echo "$out" | grep -qi copyright && echo "$out" | grep -q "exec packet:4"' \
   "a run prints the SystemC banner or does not name its execution scheme: $out"

# bad input: one line naming the problem, the documented exit code
expect 2 "unknown option --quite" --scene "$scene" --quite
expect 2 "not an integer" --scene "$scene" --set cache.ways=abc
expect 2 "render.rr=off needs render.max_depth" --scene "$scene" --set render.rr=off
expect 3 "device memory too small for the path tracer's buffers of a 2048x2048 frame" --scene "$scene" --engine golden \
  --res 2048x2048 --out "$tmp/toobig"
checks=$((checks + 1))
[ -s "$tmp/toobig/stats.txt" ] && [ ! -e "$tmp/toobig/image.exr" ] ||
  fail "a frame too large for device memory: want stats and no image"
expect 2 "unknown parameter" --scene "$scene" --set cache.wayz=4
# a name that has no code (sim/cli/rt_codes.cpp) is refused, with the names that have one
expect 2 "^rtsim: --set accel.traversal=bogus: not one of full-stack|short-stack|restart-trail|parent-backtrack$" \
  --scene "$scene" --set accel.traversal=bogus
expect 2 "^rtsim: --set accel.exec=simd: not one of mimd|packet:4|packet:8|packet:16|stencil|simd:W\[:if-if\]\[+persistent\] (W = 4, 8, 16, 32)$" \
  --scene "$scene" --set accel.exec=simd
expect 2 "^rtsim: --exec simd:12: expected simd:W\[:while-while|:if-if\]\[+persistent\] with W = 4, 8, 16 or 32$" \
  --scene "$scene" --engine golden --exec simd:12
expect 2 "^rtsim: --exec simd:8+speculative: +speculative is not implemented yet" \
  --scene "$scene" --engine golden --exec simd:8+speculative
expect 2 "^rtsim: --exec simd:32: accel.slots=16 does not form groups of 32 lanes" \
  --scene "$scene" --engine golden --exec simd:32
expect 2 "^rtsim: --set render.wavefront=dense: not one of compact|stencil$" \
  --scene "$scene" --set render.wavefront=dense
expect 2 "^rtsim: --traversal bogus: expected full-stack, short-stack:K, restart-trail or parent-backtrack$" \
  --scene "$scene" --traversal bogus
expect 2 "expected WxH" --scene "$scene" --res 12by12
expect 2 "cannot open" --scene "$tmp/no-such-scene.json"
expect 2 "cannot create directory" --scene "$scene" --out "$tmp/ref/image.png/x"
expect 2 "unknown preset" --scene "$scene" --config sim/configs/presets.json:nope
expect 2 "needs --engine rtl" --scene "$scene" --check --engine golden
expect 2 "the golden engine is untimed" --scene "$scene" --engine golden --max-cycles 1000
# the golden engine says which timing parameters it ignores (one line, the run goes on)
expect 0 "^rtsim: warning: the golden engine is untimed and ignores accel.slots=32, dram.latency=400 (--engine rtl uses them)$" \
  --scene "$scene" --res 8x8 --spp 1 --engine golden --set dram.latency=400 --set accel.slots=32 --out "$tmp/gwarn"
ok '[ ! -s $tmp/noprog.err ]' "a golden run with the default timing parameters warned: $(cat $tmp/noprog.err)"
mkdir -p "$tmp/adir.fst"
expect 2 "adir.fst: not a regular file" --scene "$scene" --trace "$tmp/adir.fst" --out "$tmp/tdir"
checks=$((checks + 1))
[ ! -e "$tmp/tdir/stats.txt" ] || fail "--trace to a directory: the run should not start"
# a whole trace from cycle 0: the reset's cycles first, no time going back
run trfull --res 8x8 --trace "$tmp/waves/full.fst"
ok '[ "$(cat $tmp/trfull.rc)" = 0 ] && [ -s $tmp/waves/full.fst ] && ! grep -q "Warning" $tmp/trfull.log' \
   "--trace without a window: want a trace and no warnings: $(cat $tmp/trfull.log)"
expect 2 "cannot use --traversal parent-backtrack" --scene "$scene" --engine golden --exec packet:8 \
  --traversal parent-backtrack
expect 2 "the RTL's lanes are its packet engine's; --exec stencil issues one ray per unit" --scene "$scene" \
  --exec stencil --set accel.box_lanes=4
# units: at most one per slot, and the slot array's (a packet's units are its lanes)
expect 2 "accel.box_units=8: more units than accel.slots=4" --scene "$scene" --set accel.slots=4 \
  --set accel.box_units=8
expect 2 "accel.tri_units=2: --exec packet:8 has one box and one triangle unit, its lanes" --scene "$scene" \
  --exec packet:8 --set accel.tri_units=2
# an accelerator that needs a build, without the sources to build it from
RTSIM_SOURCE_DIR=$tmp/nosrc RTSIM_CACHE_DIR=$tmp/rtlcache expect 1 \
  "the RTL with NumSlots=16 StackDepth=8 PacketSlots=2 BoxLanes=8 TriLanes=1 BoxUnits=1 TriUnits=1 SlotStats=0 needs a build, but" \
  --scene "$scene" --exec packet:8 --set accel.box_lanes=8 --out "$tmp/nosrc_out"
expect 2 "does not divide the packet width" --scene "$scene" --engine golden --exec packet:4 \
  --set accel.tri_lanes=8
expect 2 "needs --engine rtl" --scene "$scene" --trace "$tmp/g.fst" --engine golden
printf '{ "camera": { "eye": [0, 0, 0] ' > "$tmp/bad.json"
expect 1 "bad.json" --scene "$tmp/bad.json" --out "$tmp/bad"
# sizes at the documented bounds, computed in 64 bits: an image past the
# renderer's 2^28 pixels, a frame buffer past device memory (exit 2, naming
# it and the limit, not as a scene that does not fit) found to the 64-byte
# step, and the largest device memory the platform's 32-bit sizes hold
expect 2 "the 21846x16384 image has 357924864 pixels, more than the renderer's limit of 268435456" \
  --scene "$scene" --res 21846x16384 --engine golden --out "$tmp/size"
expect 2 "the 65536x65536 image has 4294967296 pixels" --scene "$scene" --res 65536x65536 --out "$tmp/size"
expect 2 "the frame buffer of the 8192x8192 image (805306368 bytes) does not fit in device memory .*= 268435456" \
  --scene "$scene" --res 8192x8192 --engine golden --out "$tmp/size"
expect 2 "out of range (65536..4294967295)" --scene "$scene" --set platform.device_memory_bytes=4294967296
free=$("$bin" --scene "$scene" --res 128x128 --engine golden --set platform.device_memory_bytes=65536 \
       --out "$tmp/size" 2>&1 | sed -n 's/.*(\([0-9]*\) of platform.device_memory_bytes = 65536 bytes free).*/\1/p')
wmax=$(( (free - 64) / 192 ))   # 16 rows of 12-byte pixels, and the heap after it from a 64-byte boundary
expect 2 "the frame buffer of the $((wmax + 1))x16 image" --scene "$scene" --res $((wmax + 1))x16 --engine golden \
  --set platform.device_memory_bytes=65536 --out "$tmp/size"
expect 3 "device memory too small for the BVH of 32 triangles: its image and build scratch need up to [0-9]* bytes, [0-9]* bytes are free after the scene and the frame buffer: raise platform.device_memory_bytes$" --scene "$scene" --res ${wmax}x16 --engine golden \
  --set platform.device_memory_bytes=65536 --out "$tmp/size"
run mem4g --engine golden --set platform.device_memory_bytes=4294967295
ok '[ "$(cat $tmp/mem4g.rc)" = 0 ] && [ "$(stat $tmp/mem4g image.digest)" = "$(stat $tmp/golden image.digest)" ] &&
    grep -q "\"platform.device_memory_bytes\": 4294967295" $tmp/mem4g/config.json' \
   "device memory of 2^32 - 1 bytes: want the golden image and the size in config.json: $(cat $tmp/mem4g.log)"

# input files that are not what they claim: refused at once with one line
# (a FIFO or a device as the scene, a PLY whose header lies, a FIFO as a mesh)
mkfifo "$tmp/scene.fifo" "$tmp/mesh.fifo"
expect 2 "--scene /dev/zero: not a regular file (a character device)" --scene /dev/zero --out "$tmp/bad"
expect 2 "scene.fifo: not a regular file (a FIFO)" --scene "$tmp/scene.fifo" --out "$tmp/bad"
mesh_scene() {   # mesh_scene FILE: a scene of one mesh shape
  printf '{"camera": {"eye": [0, 0, -5], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
  "materials": {"w": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "mesh", "material": "w", "file": "%s"}]}' "$1"
}
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 500000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0123456789' > "$tmp/liar.ply"
mesh_scene liar.ply > "$tmp/liar.json"
expect 1 "liar.json: /shapes/0/file: cannot read mesh \"liar.ply\": PLY header: element vertex claims 500000000 entries" \
  --scene "$tmp/liar.json" --out "$tmp/bad"
printf 'OFF\n3000000000 1 0\n0 0 0\n' > "$tmp/liar.off"
mesh_scene liar.off > "$tmp/off.json"
expect 1 "cannot read mesh \"liar.off\": the mesh reader ran out of its memory limit of 8589934592 bytes" \
  --scene "$tmp/off.json" --out "$tmp/bad"
mesh_scene mesh.fifo > "$tmp/fifo.json"
expect 1 "cannot read mesh \"mesh.fifo\": not a regular file (a FIFO)" --scene "$tmp/fifo.json" --out "$tmp/bad"
# accelerator errors in words, with the limit the ray ran into (exit 3)
for e in rtl golden; do
  expect 3 "the accelerator reported errors: ray [0-9]* of a launch: visit limit exceeded (accel.max_visits = 3)$" \
    --scene "$scene" --res 8x8 --spp 1 --engine $e --set accel.max_visits=3 --out "$tmp/bad"
done
expect 3 "the accelerator reported errors: ray [0-9]* of a launch: stack overflow (accel.stack_capacity = 1)$" \
  --scene "$scene" --res 8x8 --spp 1 --traversal full-stack --set accel.stack_onchip=1 \
  --set accel.stack_capacity=1 --out "$tmp/bad"
# a setting switched off by another: config.json records what the run used
run nonee --engine golden --set render.nee=false
ok '[ "$(cat $tmp/nonee.rc)" = 0 ] &&
    grep -q "\"render.mis\": {\"value\": false, \"because\": \"render.nee=false\"}" $tmp/nonee/config.json &&
    grep -q "\"effective\": {}" $tmp/ref/config.json' \
   "render.nee=false: want render.mis effective false in config.json (and nothing in the reference's)"
# rtsim compare: every combination a run of its own, the images compared, a table
"$bin" compare --scene "$scene" --res 16x16 --spp 1 --engine golden --traversal full-stack,short-stack:2,restart-trail \
  --exec mimd,packet:4 --bvh 2,4 -j 2 --out "$tmp/cmp" > "$tmp/cmp.out" 2> "$tmp/cmp.err"
cmp_rc=$?
ok '[ "$cmp_rc" = 0 ] && grep -q "12 runs, the same image" $tmp/cmp.out &&
    [ "$(wc -l < $tmp/cmp/compare.csv)" = 13 ] && [ -s $tmp/cmp/restart-trail_packet-4_bvh4/stats.txt ] &&
    [ "$(stat $tmp/cmp/full-stack_mimd_bvh2 image.digest)" = "$(stat $tmp/cmp/restart-trail_packet-4_bvh4 image.digest)" ] &&
    grep -q "\"images_identical\": true" $tmp/cmp/compare.json' \
   "rtsim compare: want 12 runs with one image, compare.csv and compare.json: $(cat $tmp/cmp.out $tmp/cmp.err)"
"$bin" compare --scene "$scene" --res 16x16 --spp 1 --traversal full-stack,restart-trail --max-cycles 200 \
  --out "$tmp/cmpf" > "$tmp/cmpf.out" 2> "$tmp/cmpf.err"
cmpf_rc=$?
ok '[ "$cmpf_rc" = 1 ] && [ "$(grep -c "failed (exit 3): rtsim: accelerator watchdog" $tmp/cmpf.err)" = 2 ]' \
   "rtsim compare with failing runs: want exit 1 and one line per failed run: $(cat $tmp/cmpf.err)"
# the Barringer & Akenine-Moeller 2013 comparison as one command (a
# comparison of presets.json): 7 RTL runs, the ratios to the full stack
# computed from the runs' own stats, compare.html with a bar chart per figure
"$bin" compare --preset barringer2013 --scene "$scene" --res 16x16 --spp 1 -j 2 --out "$tmp/bar" \
  > "$tmp/bar.out" 2> "$tmp/bar.err"
bar_rc=$?
rcol() {   # rcol CSV RUN COLUMN
  awk -F, -v p="$2" -v c="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) n = i; next }
    $1 == p { print $n }' "$1"
}
ok '[ "$bar_rc" = 0 ] && grep -q "7 runs, the same image" $tmp/bar.out &&
    [ -s $tmp/bar/short-stack-4_mimd_bvh2/stats.txt ] && [ -s $tmp/bar/parent-backtrack_mimd_bvh2/stats.txt ] &&
    [ "$(rcol $tmp/bar/compare.csv restart-trail_mimd_bvh2 "cycles ratio")" = \
      "$(awk -v a=$(stat $tmp/bar/restart-trail_mimd_bvh2 sim.cycles) -v b=$(stat $tmp/bar/full-stack_mimd_bvh2 sim.cycles) "BEGIN { printf \"%.3f\", a / b }")" ] &&
    [ "$(rcol $tmp/bar/compare.csv full-stack_mimd_bvh2 "nodes/ray ratio")" = 1.000 ] &&
    grep -q "ratio to full-stack_mimd_bvh2" $tmp/bar.out' \
   "rtsim compare --preset barringer2013: want 7 runs, one image and cycle ratios from their stats: $(cat $tmp/bar.out $tmp/bar.err | head -5)"
ok '[ "$(grep -c "<svg" $tmp/bar/compare.html)" = 11 ] && grep -q "<td>restart-trail_mimd_bvh2</td>" $tmp/bar/compare.html' \
   "compare.html: want 11 bar charts (one per column) and the table"
page_ok "$tmp/bar/compare.html" compare.html
expect 2 "no comparison \"nope\" in sim/configs/presets.json (it has barringer2013, aila-laine2009)" compare --preset nope \
  --scene "$scene" --out "$tmp/cmp4"
expect 2 "cannot use --traversal parent-backtrack" compare --scene "$scene" --engine golden \
  --traversal parent-backtrack --exec packet:8 --out "$tmp/cmp2"
expect 2 "out DIR is required" compare --scene "$scene"
expect 2 "expected a count" compare --scene "$scene" -j 0 --out "$tmp/cmp3"

# a scene with 100,000 materials loads (their names are checked in linear time)
awk 'NR == 1, /"materials": \{/ { print; if (/"materials": \{/) for (i = 0; i < 100000; i++)
       printf "    \"extra%d\": { \"type\": \"lambert\", \"albedo\": [0.5, 0.5, 0.5] },\n", i; next } { print }' \
  "$scene" > "$tmp/many-materials.json"
"$bin" --scene "$tmp/many-materials.json" --engine golden --res 8x8 --spp 1 --out "$tmp/mm" --quiet \
  > "$tmp/mm.log" 2>&1
mm_rc=$?
ok '[ "$mm_rc" = 0 ] && [ "$(grep -c extra $tmp/many-materials.json)" = 100000 ] && [ -s $tmp/mm/image.png ]' \
   "a scene with 100,000 materials: $(cat $tmp/mm.log)"
# the camera in double: a far target, a tiny or a huge up vector render the
# default view; a light whose power overflows binary32 is refused
for v in 'far|s/"target": \[278, 273, 0\]/"target": [278, 273, 1e30]/' \
         'tinyup|s/"up": \[0, 1, 0\]/"up": [0, 1e-30, 0]/' 'hugeup|s/"up": \[0, 1, 0\]/"up": [0, 1e30, 0]/'; do
  name=${v%%|*}
  sed "${v#*|}" "$scene" > "$tmp/$name.json"
  "$bin" --scene "$tmp/$name.json" --engine golden --res 16x16 --spp 1 --out "$tmp/cam-$name" --quiet > /dev/null 2>&1
done
"$bin" --scene "$scene" --engine golden --res 16x16 --spp 1 --out "$tmp/cam-ref" --quiet > /dev/null 2>&1
ok '! grep -q "e30\|e-30" $scene && grep -q "1e30\]" $tmp/far.json && grep -q "1e-30, 0\]" $tmp/tinyup.json &&
    d=$(stat $tmp/cam-ref image.digest) && [ -n "$d" ] && [ "$(stat $tmp/cam-far image.digest)" = "$d" ] &&
    [ "$(stat $tmp/cam-tinyup image.digest)" = "$d" ] && [ "$(stat $tmp/cam-hugeup image.digest)" = "$d" ] &&
    [ "$(stat $tmp/cam-ref image.nonfinite_pixels)" = 0 ]' \
   "a far target or a tiny or huge up vector: want the default view's image"
sed 's/"emission": \[[^]]*\]/"emission": [3e38, 3e38, 3e38]/' "$scene" > "$tmp/hot.json"
expect 1 "light 0: power 1.29e+43 W above the limit of 1e+30 W" --scene "$tmp/hot.json" --engine golden \
  --out "$tmp/hot"
# the scene's numeric domain (docs/scenes.md, limits of size): an emitting
# quad at the bounds renders (hits at bounce 0, an image other than the black
# one of the same quad behind the eye); one binary32 step beyond is refused
quad_scene() {   # quad_scene Z SIDE FOV: a quad of side SIDE centred on the view axis at z = Z
  local h
  h=$(awk -v s="$2" 'BEGIN { printf "%.0f", -s / 2 }')
  printf '{"camera": {"eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "fov": %s},
  "materials": {"lamp": {"type": "lambert", "albedo": [0.5, 0.5, 0.5], "emission": [1, 1, 1]}},
  "shapes": [{"type": "quad", "material": "lamp", "corner": [%s, %s, %s], "u": [0, %s, 0], "v": [%s, 0, 0]}]}' \
    "$3" "$h" "$h" "$1" "$2" "$2"
}
for v in 'near|10737418240 2147483648 30' 'behind|-10737418240 2147483648 30' \
         'far|9007199254740992 2147483648 5.4638e-05'; do
  name=${v%%|*}
  quad_scene ${v#*|} > "$tmp/dom-$name.json"
  "$bin" --scene "$tmp/dom-$name.json" --engine golden --res 16x16 --spp 1 --out "$tmp/dom-$name" --quiet \
    > "$tmp/dom-$name.log" 2>&1
  echo $? > "$tmp/dom-$name.rc"
done
black=$(stat "$tmp/dom-behind" image.digest)
ok '[ "$(cat $tmp/dom-behind.rc)" = 0 ] && [ -z "$(stat $tmp/dom-behind pt.bounce.1.live)" ] && [ -n "$black" ]' \
   "a quad behind the eye: want a black image without hits: $(cat $tmp/dom-behind.log)"
for name in near far; do
  ok '[ "$(cat $tmp/dom-$name.rc)" = 0 ] && [ "$(stat $tmp/dom-$name pt.bounce.1.live)" -gt 0 ] &&
      [ "$(stat $tmp/dom-$name image.digest)" != "$black" ] && [ "$(stat $tmp/dom-$name image.nonfinite_pixels)" = 0 ]' \
     "a quad at the domain's bound ($name): want hits and a lit image: $(cat $tmp/dom-$name.log)"
done
quad_scene 10737418240 2147483904 30 > "$tmp/dom-edge.json"
expect 1 "dom-edge.json: /shapes/0: triangle 0: the edge from vertex 0 to vertex 1 spans 2147483904 along y, above the limit of 2^31 = 2147483648 (the path tracer's binary32 normal length must stay finite)$" \
  --scene "$tmp/dom-edge.json" --engine golden --out "$tmp/bad"
quad_scene 9007200328482816 2147483648 5.4638e-05 > "$tmp/dom-coord.json"
expect 1 "dom-coord.json: /shapes/0: triangle 0, vertex 0: z = 9007200328482816 is beyond the limit of |x| <= 2^53 = 9007199254740992 (the triangle unit's binary32 t of a hit must stay finite)$" \
  --scene "$tmp/dom-coord.json" --engine golden --out "$tmp/bad"
sed 's/"eye": \[0, 0, 0\]/"eye": [0, 0, -9007200328482816]/' "$tmp/dom-near.json" > "$tmp/dom-eye.json"
expect 1 "dom-eye.json: /camera/eye/2: -9007200328482816 is beyond the limit of |x| <= 2^53" \
  --scene "$tmp/dom-eye.json" --engine golden --out "$tmp/bad"
# the watchdog stops the run, and the statistics gathered so far are written
run dog --max-cycles 200
ok '[ "$(cat $tmp/dog.rc)" = 3 ] && grep -q watchdog $tmp/dog.log && [ -s $tmp/dog/stats.txt ]' \
   "--max-cycles 200: want exit 3, a watchdog message and stats.txt: $(cat $tmp/dog.log)"

status=PASS
[ "$failures" -eq 0 ] || status=FAIL
echo "rtsim-end-to-end: $checks checks, $failures failed -> $status"
[ "$failures" -eq 0 ]
