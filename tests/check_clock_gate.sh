#!/usr/bin/env bash
# Clock gating of the traversal slots (rt_trav_core's ClockGate) must change
# no cycle: the core built with gating and the core built without it run the
# same launches of tb_trav_core and must take every result in the same cycle
# (same cycle count, same digest of ray id and cycle per result), each also
# matching the C model ray for ray.
set -uo pipefail
cd "$(dirname "$0")/.."
n=${1:-100}
fail=0
gated=$(build/tb_trav_core "$n") || { echo "FAIL clock-gate: the gated core fails its own test"; fail=1; }
ungated=$(build/tb_trav_core_ungated "$n") || { echo "FAIL clock-gate: the ungated core fails its own test"; fail=1; }
for what in "cycles simulated" "timing digest"; do
  a=$(echo "$gated" | grep "$what")
  b=$(echo "$ungated" | grep "$what")
  if [ -z "$a" ] || [ -z "$b" ]; then
    echo "FAIL clock-gate: no '$what' line from the testbench"; fail=1
  elif [ "$a" != "$b" ]; then
    echo "FAIL clock-gate: gated '$a', ungated '$b'"; fail=1
  else
    echo "  gated == ungated:$a"
  fi
done
checks=$(echo "$gated" | sed -n 's/.*: \([0-9]*\) checks, 0 failed.*/\1/p')
[ -n "$checks" ] || { echo "FAIL clock-gate: the gated run reported no passing checks"; fail=1; }
[ "$fail" = 0 ] && echo "clock-gate: gated and ungated cores agree cycle for cycle ($checks checks each against the C model) -> PASS"
exit $fail
