#!/usr/bin/env bash
# make bench, platform part: the whole Cornell box frame (128 x 128, 2 spp,
# scenes/cornell.json defaults) through build/rtsim, end to end (scene load,
# BVH build in firmware, rendering, outputs; the build excluded), median of
# RUNS runs per engine (default 3): host seconds, simulated cycles per host
# second and simulated rays per host second, from each run's stats.txt.
# BASELINE=path/to/rtsim runs that binary too, alternating with build/rtsim
# run by run, and prints both medians and their ratio (before/after figures
# measured side by side). ENGINES="golden" runs one engine only. Every run
# is pinned to one CPU, BENCH_CPU (default 0), so that alternating runs
# share a core: on this machine the speed of each core changes over time
# with the host's load (the same frame took up to 1.4 times as long on one
# core as on the other, and minutes later the other way round).
# BENCH_QUICK=1: a 16 x 16 frame at 1 spp, one run (RUNS=1).
set -euo pipefail
cd "$(dirname "$0")/.."
quick=${BENCH_QUICK:-}
runs=${RUNS:-${quick:+1}}
runs=${runs:-3}
frame=()   # the scene's own 128 x 128 at 2 spp
if [ -n "$quick" ]; then frame=(--res 16x16 --spp 1); fi
cpu=${BENCH_CPU:-0}
taskset -c "$cpu" true 2> /dev/null || { echo "bench_platform.sh: cannot run on CPU $cpu (BENCH_CPU)" >&2; exit 2; }
baseline=${BASELINE:-}
if [ -n "$baseline" ] && [ ! -x "$baseline" ]; then
  echo "bench_platform.sh: BASELINE=$baseline is not an executable" >&2
  exit 2
fi
case "$runs" in '' | *[!0-9]* | 0) echo "bench_platform.sh: RUNS=$runs is not a positive count" >&2; exit 2 ;; esac
for engine in ${ENGINES:-rtl golden}; do
  case "$engine" in rtl | golden) ;; *) echo "bench_platform.sh: ENGINES: unknown engine '$engine' (rtl, golden)" >&2; exit 2 ;; esac
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
stat() { awk -v k="$2" '$1 == k { print $2 }' "$1/stats.txt"; }
median() { printf '%s\n' "$@" | sort -g | sed -n "$(( ($# + 1) / 2 ))p"; }
# one run of binary $1 (label $2) on engine $3, run number $4: appends to the label's lists
run_one() {
  local bin=$1 label=$2 engine=$3 run=$4 dir="$tmp/$2$3$4" s
  s=$(date +%s%N)
  taskset -c "$cpu" "$bin" --scene scenes/cornell.json ${frame[@]+"${frame[@]}"} --out "$dir" --engine "$engine" --quiet \
    > /dev/null 2>&1
  echo "$(awk -v ns=$(( $(date +%s%N) - s )) 'BEGIN { printf "%.3f", ns / 1e9 }') \
$(stat "$dir" sim.cycles_per_host_second) $(stat "$dir" sim.rays_per_host_second)" >> "$tmp/$label$engine"
}
report() {
  local label=$1 engine=$2 name=$3 f="$tmp/$1$2"
  printf '  %-9s --engine %-6s frame %7.2f s   %10.0f cycles/s   %10.0f rays/s   (%s rays, %s cycles)\n' \
    "$name" "$engine" "$(median $(awk '{ print $1 }' "$f"))" "$(median $(awk '{ print $2 }' "$f"))" \
    "$(median $(awk '{ print $3 }' "$f"))" "$(stat "$tmp/${label}${engine}1" rays.total)" \
    "$(stat "$tmp/${label}${engine}1" sim.cycles)"
}
# Both binaries run from copies at paths of the same length: the same
# binary ran about 2.5% slower from build/rtsim than from a copy in /tmp
# (the memory layout moves with the path; docs/benchmarks.md), which would
# bias the ratio.
mkdir "$tmp/new.bin" "$tmp/base.bin"
cp build/rtsim "$tmp/new.bin/rtsim"
if [ -n "$baseline" ]; then cp "$baseline" "$tmp/base.bin/rtsim"; fi
echo "Platform: Cornell box ${frame[1]:-128x128}, ${frame[3]:-2} spp, build/rtsim end to end, median of $runs runs on CPU $cpu"
for engine in ${ENGINES:-rtl golden}; do
  for run in $(seq "$runs"); do
    run_one "$tmp/new.bin/rtsim" new "$engine" "$run"
    if [ -n "$baseline" ]; then run_one "$tmp/base.bin/rtsim" base "$engine" "$run"; fi
  done
  report new "$engine" "this"
  if [ -n "$baseline" ]; then
    report base "$engine" "baseline"
    awk -v e="$engine" -v a="$(median $(awk '{ print $3 }' "$tmp/new$engine"))" \
      -v b="$(median $(awk '{ print $3 }' "$tmp/base$engine"))" \
      'BEGIN { printf "  --engine %s rays/s, this / baseline: %.2f (medians)\n", e, a / b }'
  fi
done
