#!/usr/bin/env bash
# The RTL's assertions fire: the testbenches are built with Verilator's
# --assert, and a traversal-core launch whose memory answers one read twice
# must stop on the core's assertion, with a message naming the block.
set -uo pipefail
cd "$(dirname "$0")/../.."
checks=0 failed=0
check() {   # check <description> <condition...>
  checks=$((checks + 1))
  if ! "${@:2}"; then echo "FAIL rtl-assertions: $1"; failed=$((failed + 1)); fi
}
out=$(build/tb_trav_core 16 fault 2>&1)
rc=$?
check "a duplicated memory response ran on (exit $rc)" test "$rc" -ne 0
check "no assertion message naming rt_trav_core; the run printed: $(echo "$out" | tail -3)" \
  grep -q "Assertion failed in .*rt_trav_core: memory response to slot [0-9]*, which has no request outstanding" <<< "$out"
echo "$out" | grep -m1 "Assertion failed" || true
# the same testbench without the fault passes its checks
out=$(build/tb_trav_core 8 2>&1)
rc=$?
check "the core's own launches fail with assertions on (exit $rc): $(echo "$out" | tail -2)" test "$rc" -eq 0
echo "rtl-assertions: $checks checks, $failed failed -> $([ "$failed" -eq 0 ] && echo PASS || echo FAIL)"
[ "$failed" -eq 0 ] && [ "$checks" -gt 0 ]
