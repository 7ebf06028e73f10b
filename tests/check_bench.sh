#!/usr/bin/env bash
# Suite bench: `make bench`'s script in its quick mode (BENCH_QUICK=1
# tests/bench.sh: every part on a tiny input, once) runs to the end and
# prints each part's figures: the C model's 11 throughputs, the 6 Verilated
# units' cases per second, 4 valid BVH builds, the traversal table of every
# scheme, the frame on both engines (rays, and the RTL's cycles), and the execution
# schemes' table and RTL lines, the lockstep table. Every figure must be a number above zero
# (simd efficiency at most 1); the figures themselves are not measured.
set -uo pipefail
cd "$(dirname "$0")/.."
suite=bench
. tests/sim/check_lib.sh
BENCH_QUICK=1 tests/bench.sh > "$tmp/out" 2>&1
rc=$?
cat "$tmp/out"
ok '[ $rc = 0 ]' "BENCH_QUICK=1 tests/bench.sh failed (exit $rc): $(tail -n 2 "$tmp/out")"
out=$tmp/out
# count PATTERN: lines of the output matching the regular expression
count() { grep -Ec "$1" "$out"; }
positive() { awk -v v="$1" 'BEGIN { exit !(v + 0 > 0) }'; }
# all_positive PATTERN FIELD: FIELD of every line matching PATTERN is above 0
all_positive() { awk "/$1/ { n++; if (!(\$($2) + 0 > 0)) bad++ } END { exit !(n > 0 && !bad) }" "$out"; }

ok '[ "$(count " M/s$")" = 11 ]' "the C model: $(count " M/s$") throughput lines, expected 11"
ok 'all_positive " M\\/s$" NF-1' "the C model: a throughput that is not above 0"
ok '[ "$(count "^  tb_[a-z0-9_]+ +[0-9.]+ M cases/s")" = 6 ]' \
  "the Verilated units: $(count "^  tb_[a-z0-9_]+ +[0-9.]+ M cases/s") lines, expected 6"
ok 'all_positive "M cases\\/s" 2' "the Verilated units: a speed that is not above 0"
ok '[ "$(count "^bvh build ")" = 4 ]' "the BVH build: $(count "^bvh build ") lines, expected 4"
ok '[ "$(count "INVALID")" = 0 ]' "a BVH build is invalid: $(grep -m 1 INVALID "$out")"
ok 'all_positive "^bvh build " 11' "the BVH build: a node count that is not above 0"
trav_rows=$(count "^    (full-stack|short-stack:[0-9]|restart-trail|parent-backtrack) ")
ok '[ "$trav_rows" = 84 ]' "the traversal table: $trav_rows scheme rows, expected 84 (3 scenes, BVH2 and BVH4, 2 kinds of rays, 7 schemes)"
ok 'all_positive "^    (full-stack|short-stack:[0-9]|restart-trail|parent-backtrack) " 9' \
  "the traversal table: a rate of rays that is not above 0"
for e in rtl golden; do
  line=$(grep -E "^  this +--engine $e " "$out")
  rays=$(echo "$line" | sed -n 's/.*(\([0-9]*\) rays, \([0-9]*\) cycles)$/\1/p')
  cyc=$(echo "$line" | sed -n 's/.*(\([0-9]*\) rays, \([0-9]*\) cycles)$/\2/p')
  # (the golden engine does not time the accelerator: no cycles)
  ok 'positive "$rays" && { [ $e = golden ] || positive "$cyc"; }' "the frame on --engine $e: rays '$rays', cycles '$cyc' in: $line"
  ok 'positive "$(echo "$line" | awk "{ print \$5 }")"' "the frame on --engine $e: its time is not above 0: $line"
done
ex_rows=$(count "^  (mimd|packet:[0-9]+|stencil) +(camera|diffuse|shadow) ")
ok '[ "$ex_rows" = 15 ]' "the execution schemes' table: $ex_rows rows, expected 15"
ok 'awk "/^  (mimd|packet:[0-9]+|stencil) +(camera|diffuse|shadow) / { n++; if (!(\$3 > 0 && \$3 <= 1 && \$4 > 0)) bad++ }
         END { exit !(n > 0 && !bad) }" "$out"' "the execution schemes' table: a simd efficiency outside (0, 1] or no nodes"
ok '[ "$(count "^  [a-z:0-9]+ +on the RTL engine: [0-9.]+ cycles/ray")" = 5 ]' \
  "the RTL engine's lines: $(count "on the RTL engine: ") of 5"
ok 'all_positive "on the RTL engine: " 6' "the RTL engine: cycles per ray that are not above 0"

lock_rows=$(count "^  simd:[0-9]+[a-z:+-]* +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+$")
ok '[ "$lock_rows" = 6 ] && [ "$(count "^  mimd +- +- +- +- +[0-9.]+ +[0-9.]+$")" = 1 ]' \
  "the lockstep table: $lock_rows simd rows of 6 (and a mimd row)"
ok 'awk "/^  simd:[0-9]+/ { n++; for (f = 2; f <= 5; f++) if (!(\$f > 0 && \$f <= 1)) bad++; if (!(\$6 > 0)) bad++ }
         END { exit !(n > 0 && !bad) }" "$out"' "the lockstep table: an efficiency outside (0, 1] or no cycles"
if [ "$checks" -eq 0 ]; then echo "FAIL bench: no checks ran"; exit 1; fi
if [ "$failures" -ne 0 ]; then echo "bench: $failures of $checks checks failed -> FAIL"; exit 1; fi
echo "bench: $checks checks -> PASS"
