#!/usr/bin/env bash
# Suite calibrate-cpu: `make calibrate-cpu`'s script in its quick mode
# (calibrate_cpu.sh --quick, two tiny frames) writes a table to a scratch
# file: one row of four numbers per kernel, a BVH build of 1,000 triangles
# predicted above zero instructions, the firmware tree it was measured on, and the
# committed sim/platform/rt_cpu_costs.h untouched. (Suite cpu-calibration
# runs the whole calibration and checks its table against the committed one.)
set -uo pipefail
cd "$(dirname "$0")/../../.."
suite=calibrate-cpu
. tests/sim/check_lib.sh
. tests/firmware/cpu/cpu_lib.sh
committed=$(sha256sum < sim/platform/rt_cpu_costs.h)
mapfile -t names < <(cpu_kernel_names)
tests/firmware/cpu/calibrate_cpu.sh --quick "$tmp/costs.h" > "$tmp/out" 2>&1
rc=$?
ok '[ $rc = 0 ]' "calibrate_cpu.sh --quick failed: $(tail -n 3 "$tmp/out")"
cat "$tmp/out"
calls=$(sed -n "s|^calibrate-cpu: 2 frames, \([0-9]*\) kernel calls -> $tmp/costs.h\$|\1|p" "$tmp/out")
ok '[ "${calls:-0}" -gt 0 ]' "no line 'calibrate-cpu: 2 frames, N kernel calls -> $tmp/costs.h' with N > 0"
rows=$(sed -n 's/^ *{\([-0-9.]*\), \([-0-9.]*\), \([-0-9.]*\), \([-0-9.]*\)}, *\/\/ \([0-9]*\) \([a-z_]*\)$/\5 \6 \1 \2 \3 \4/p' \
  "$tmp/costs.h" 2> /dev/null)
ok '[ "$(echo "$rows" | grep -c .)" = "${#names[@]}" ]' \
  "$(echo "$rows" | grep -c .) rows of four numbers, ${#names[@]} kernels"
k=0
for n in "${names[@]}"; do
  ok 'echo "$rows" | grep -q "^$k $n "' "no row for kernel $k ($n)"
  k=$((k + 1))
done
bvh=$(echo "$rows" | awk '$1 == 0 { printf "%.0f", $3 + 1000 * $4 + 1000 * log(1000) / log(2) * $6 }')
ok 'awk -v c="${bvh:-0}" "BEGIN { exit !(c > 0) }"' "the table's BVH build of 1,000 triangles: '${bvh}' instructions, expected above 0"
ok 'grep -q "^#define RT_CPU_COSTS_FIRMWARE_TREE \"$(git rev-parse HEAD:firmware)\"$" "$tmp/costs.h"' \
  "the table does not name the firmware tree $(git rev-parse HEAD:firmware)"
ok 'grep -q "^// (--quick: " "$tmp/costs.h"' "the quick table does not say it is one"
ok '[ "$(sha256sum < sim/platform/rt_cpu_costs.h)" = "$committed" ]' "sim/platform/rt_cpu_costs.h changed"
tests/firmware/cpu/calibrate_cpu.sh --quick /nonexistent/dir/costs.h > /dev/null 2> "$tmp/err"
rc=$?
ok '[ $rc = 2 ] && [ "$(wc -l < "$tmp/err")" = 1 ] && grep -q "^calibrate_cpu.sh: cannot write /nonexistent/dir/costs.h" "$tmp/err"' \
  "an unwritable table: exit $rc, $(cat "$tmp/err")"

if [ "$checks" -eq 0 ]; then echo "FAIL calibrate-cpu: no checks ran"; exit 1; fi
if [ "$failures" -ne 0 ]; then echo "calibrate-cpu: $failures of $checks checks failed -> FAIL"; exit 1; fi
echo "calibrate-cpu: $checks checks -> PASS"
