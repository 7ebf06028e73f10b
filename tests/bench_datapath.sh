#!/usr/bin/env bash
# make bench: C-model throughput, then the Verilated units' simulation speed
# (cases and cycles per host second, median of 5 runs, one case per cycle).
set -euo pipefail
cd "$(dirname "$0")/.."
build/bench_cmodel
echo "Verilated units (one case issued per cycle), median of 5 runs"
median_seconds() {
  local times=()
  for _ in 1 2 3 4 5; do
    local s=$(date +%s%N)
    "$@" > /dev/null
    times+=($(( $(date +%s%N) - s )))
  done
  printf '%s\n' "${times[@]}" | sort -n | sed -n 3p
}
for spec in "tb_fp_add 2003200 1000000" "tb_fp_mul 1001600 1000000" "tb_fp_div 1001600 1000000" \
            "tb_fp_det2 1001600 1000000" "tb_box_unit 200000 200000" "tb_tri_unit 200000 200000"; do
  set -- $spec
  ns=$(median_seconds build/$1 $3)
  # cases/s = cases / seconds; includes the C model computing the expected results
  awk -v n="$2" -v ns="$ns" -v u="$1" \
    'BEGIN { printf "  %-12s %8.2f M cases/s (%.3f s for %d cases, C-model checking included)\n", u, n / (ns / 1e9) / 1e6, ns / 1e9, n }'
done
