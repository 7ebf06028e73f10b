#!/usr/bin/env bash
# make bench, after the build: the C model's and the Verilated units'
# throughput, the BVH build, the traversal cost per scheme, the whole frame
# on both engines and the execution schemes (docs/benchmarks.md).
# BENCH_QUICK=1: each part on a tiny input, once, to show that it runs
# (the suite bench); its figures are not measurements.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=${BENCH_QUICK:-}
case "$quick" in '' | 0 | 1) ;; *) echo "bench.sh: BENCH_QUICK=$quick is not 0 or 1" >&2; exit 2 ;; esac
[ "$quick" = 0 ] && quick=
export BENCH_QUICK=$quick
tests/bench_datapath.sh
tris=${quick:+1000}
echo "BVH build, ${tris:-1000000} triangles (median of 5 builds)"
build/bench_bvh ${tris:+"$tris"}
build/bench_trav ${quick:+8}
tests/bench_platform.sh
tests/bench_exec.sh
