#!/usr/bin/env bash
# make bench: C-model throughput, then the Verilated units' simulation speed
# (cases and cycles per host second, median of 5 runs, one case per cycle).
# BENCH_QUICK=1: a hundredth of the cases, one run.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=${BENCH_QUICK:-}
runs=5
if [ -n "$quick" ]; then runs=1; fi
build/bench_cmodel ${quick:+20000}
echo "Verilated units (one case issued per cycle), median of $runs runs"
median_seconds() {
  local times=()
  for _ in $(seq "$runs"); do
    local s=$(date +%s%N)
    "$@" > /dev/null
    times+=($(( $(date +%s%N) - s )))
  done
  printf '%s\n' "${times[@]}" | sort -n | sed -n "$(( (runs + 1) / 2 ))p"
}
# testbench, random cases (quick: fewer), passes over them, corner cases per pass
for spec in "tb_fp_add 1000000 2 1600" "tb_fp_mul 1000000 1 1600" "tb_fp_div 1000000 1 1600" \
            "tb_fp_det2 1000000 1 1600" "tb_box_unit 200000 1 0" "tb_tri_unit 200000 1 0"; do
  set -- $spec
  n=$2
  if [ -n "$quick" ]; then n=$((n / 100)); fi
  cases=$(( $3 * ($4 + n) ))
  ns=$(median_seconds build/$1 "$n")
  # cases/s = cases / seconds; includes the C model computing the expected results
  awk -v n="$cases" -v ns="$ns" -v u="$1" \
    'BEGIN { printf "  %-12s %8.2f M cases/s (%.3f s for %d cases, C-model checking included)\n", u, n / (ns / 1e9) / 1e6, ns / 1e9, n }'
done
