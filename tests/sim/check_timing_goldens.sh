#!/usr/bin/env bash
# Cycle counts pinned (issue 18, regression goldens): fixed workloads whose
# simulated cycles must not move unless the micro-architecture changes on
# purpose. When one of them changes, the commit that changes it says why
# (which unit, arbiter or latency changed) and updates the value here and in
# the docs that quote it; a change nobody explains is a bug this suite caught.
# Also on each run: the cycles are at least the throughput bound (one box
# test and one triangle test per cycle, DRAM at its peak bandwidth); the
# memory port's requests by kind add up to the totals; and the trends below.
# The single-ray latencies derived by hand and Little's law are in
# tests/rtl/tb_trav_latency.cpp (suite rtl-trav-latency, docs/timing.md).
#
#   platform launch   test_platform launch: 1,024 camera rays on the
#                     Cornell-like test room through the HAL, 16 slots,
#                     quantum 1000 (tests/sim/test_platform.cpp); 16,302
#                     cycles when this suite was written (after 5f48fd6).
#   cornell mimd      rtsim on scenes/cornell.json, 128 x 128, 2 spp, RTL
#                     engine, defaults: 2,413,004 cycles (docs/benchmarks.md;
#                     unchanged from 74a795d through the execution schemes).
#   cornell stencil   the same frame with --exec stencil, PASS_SWITCH 2:
#                     6,031,118 cycles (docs/execution-schemes.md, d2aed66).
set -uo pipefail
cd "$(dirname "$0")/../.."
checks=0
failures=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
stat() { awk -v k="$2" '$1 == k { print $2 }' "$1/stats.txt"; }
pin() {   # pin NAME GOT WANT
  checks=$((checks + 1))
  if [ "$2" != "$3" ]; then
    echo "FAIL timing-goldens: $1: $2 cycles, pinned $3"
    failures=$((failures + 1))
  else
    echo "  $1: $2 cycles, as pinned"
  fi
}
got=$(build/test_platform launch 1000 2>&1 | sed -n 's/^launch rtl .* cycles \([0-9]*\) digest.*/\1/p')
pin "platform launch" "$got" 16302
# The memory port by kind (issue 18 section 3): each field summed over the
# kinds is its total, the histogram counts every request, and each kind
# matches what the traversal and the launch engine counted on their side.
kinds() {   # kinds DIR NAME
  local d=$1 what=$2 k f sum want failed=$failures
  for f in requests bytes line_accesses misses latency_cycles; do
    sum=0
    for k in node tri spill fill ray hit other; do
      sum=$((sum + $(stat "$d" "mem.$k.$f")))
    done
    case $f in
      requests) want=$(stat "$d" mem.requests) ;;
      bytes) want=$(($(stat "$d" mem.read_bytes) + $(stat "$d" mem.write_bytes))) ;;
      line_accesses) want=$(($(stat "$d" mem.cache_hits) + $(stat "$d" mem.cache_misses))) ;;
      misses) want=$(stat "$d" mem.cache_misses) ;;
      latency_cycles) want=$(stat "$d" mem.latency.total_cycles) ;;
    esac
    checks=$((checks + 1))
    if [ "$sum" != "$want" ]; then
      echo "FAIL timing-goldens: $what: mem.*.$f sum to $sum, the total is $want"
      failures=$((failures + 1))
    fi
  done
  sum=$(awk '$1 ~ /^mem\.latency\.hist\./ { s += $2 } END { print s + 0 }' "$d/stats.txt")
  for pair in "latency histogram:$sum:$(stat "$d" mem.requests)" \
              "node requests:$(stat "$d" mem.node.requests):$(stat "$d" trav.nodes)" \
              "triangle requests:$(stat "$d" mem.tri.requests):$(stat "$d" trav.tri_tests)" \
              "spill bytes:$(stat "$d" mem.spill.bytes):$(stat "$d" trav.spill_bytes)" \
              "fill bytes:$(stat "$d" mem.fill.bytes):$(stat "$d" trav.fill_bytes)" \
              "ray record reads:$(stat "$d" mem.ray.requests):$(stat "$d" rays.total)" \
              "hit record writes:$(stat "$d" mem.hit.requests):$(stat "$d" rays.total)" \
              "other requests:$(stat "$d" mem.other.requests):0"; do
    IFS=: read -r name got want <<< "$pair"
    checks=$((checks + 1))
    if [ -z "$got" ] || [ "$got" != "$want" ]; then
      echo "FAIL timing-goldens: $what: $name $got, expected $want"
      failures=$((failures + 1))
    fi
  done
  [ "$failures" -eq "$failed" ] && echo "  $what: memory requests by kind add up to the totals"
}
for x in mimd stencil; do
  build/rtsim --scene scenes/cornell.json --engine rtl --exec "$x" --out "$tmp/$x" --quiet \
    > "$tmp/$x.log" 2>&1 || { echo "FAIL timing-goldens: cornell $x: $(cat "$tmp/$x.log")"; failures=$((failures + 1)); }
  want=2413004
  [ "$x" = stencil ] && want=6031118
  pin "cornell $x" "$(stat "$tmp/$x" sim.cycles)" "$want"
  kinds "$tmp/$x" "cornell $x"
  checks=$((checks + 1))
  c=$(stat "$tmp/$x" sim.launch_cycles)
  for b in box_cycles tri_cycles dram_cycles; do
    v=$(stat "$tmp/$x" bound.$b)
    if [ -z "$c" ] || [ -z "$v" ] || [ "$c" -lt "$v" ]; then
      echo "FAIL timing-goldens: cornell $x: $c launch cycles below the bound bound.$b = $v"
      failures=$((failures + 1))
    fi
  done
  # 16 slots and a cache that holds the BVH (296 node line misses in 0.88 M
  # node reads): within 1.5 of the box bound (measured 1.366); the box
  # unit idles while every slot is in another step (docs/timing.md)
  if [ "$x" = mimd ]; then
    checks=$((checks + 1))
    box=$(stat "$tmp/$x" bound.box_cycles)
    if [ -z "$c" ] || [ -z "$box" ] || [ $((c * 2)) -gt $((box * 3)) ]; then
      echo "FAIL timing-goldens: cornell mimd: $c launch cycles, more than 1.5 x the box bound $box"
      failures=$((failures + 1))
    else
      echo "  cornell mimd: $c launch cycles, $(awk -v c="$c" -v b="$box" 'BEGIN { printf "%.3f", c / b }') x the box bound"
    fi
  fi
done
# Trends (48 x 48, 1 spp, RTL): cycles do not grow when DRAM bandwidth or
# cache ways are added, beyond 0.5% for arbitration effects (a request that
# returns earlier can reorder the round robin: 16 -> 64 bytes per cycle
# measured +0.25%, 2 -> 4 ways +0.002%); they grow with every step of DRAM
# latency.
trend() {   # trend KEY DIRECTION VALUES...: DIRECTION "down" (within 0.5%) or "up" (strictly)
  local key=$1 dir=$2 prev="" pv="" v c
  shift 2
  for v in "$@"; do
    build/rtsim --scene scenes/cornell.json --engine rtl --res 48x48 --spp 1 --set "$key=$v" \
      --out "$tmp/t-$key-$v" --quiet > /dev/null 2>&1
    c=$(stat "$tmp/t-$key-$v" sim.launch_cycles)
    checks=$((checks + 1))
    if [ -z "$c" ]; then
      echo "FAIL timing-goldens: $key=$v: no cycle count"; failures=$((failures + 1))
    elif [ -n "$prev" ] && { { [ "$dir" = down ] && [ $((c * 1000)) -gt $((prev * 1005)) ]; } ||
                             { [ "$dir" = up ] && [ "$c" -le "$prev" ]; }; }; then
      echo "FAIL timing-goldens: $key $pv -> $v: $prev -> $c cycles (want $dir)"; failures=$((failures + 1))
    fi
    prev=$c
    pv=$v
  done
  echo "  $key $*: the cycles go $dir"
}
trend dram.bytes_per_cycle down 4 8 16 64
trend cache.ways down 1 2 4 8
trend dram.latency up 25 50 100 200 400
# Little's law on the same runs: requests in flight = throughput x latency,
# and the port holds at most FetchDepth ray fetches, WriteDepth hit writes
# and one request per slot (rtl_model/rtl/rt_accel.sv), so the launch
# cycles are at least each kind's summed latency over its limit. At DRAM
# latency 400 the hit writes (write-through, each ~402 cycles) bind: the
# cycles come within 25% of their bound (measured 1.147: 247,821 against
# 215,973); docs/timing.md.
depth() { sed -n "s/.*int unsigned $1 *= *\([0-9]*\).*/\1/p" rtl_model/rtl/rt_accel.sv | head -1; }
fetch=$(depth FetchDepth)
writes=$(depth WriteDepth)
slots=$(depth NumSlots)
for v in 25 50 100 200 400; do
  d="$tmp/t-dram.latency-$v"
  c=$(stat "$d" sim.launch_cycles)
  slot_lat=$(($(stat "$d" mem.node.latency_cycles) + $(stat "$d" mem.tri.latency_cycles) +
              $(stat "$d" mem.spill.latency_cycles) + $(stat "$d" mem.fill.latency_cycles)))
  for pair in "ray fetches:$(stat "$d" mem.ray.latency_cycles):$fetch" \
              "hit writes:$(stat "$d" mem.hit.latency_cycles):$writes" "slot requests:$slot_lat:$slots"; do
    IFS=: read -r name lat limit <<< "$pair"
    checks=$((checks + 1))
    if [ -z "$c" ] || [ -z "$limit" ] || [ $((c * limit)) -lt "$lat" ]; then
      echo "FAIL timing-goldens: dram.latency=$v: $c launch cycles below Little's bound for $name ($lat cycles / $limit in flight)"
      failures=$((failures + 1))
    fi
  done
  if [ "$v" = 400 ]; then
    checks=$((checks + 1))
    lat=$(stat "$d" mem.hit.latency_cycles)
    if [ $((c * writes * 100)) -gt $((lat * 125)) ]; then
      echo "FAIL timing-goldens: dram.latency=400: $c launch cycles, more than 1.25 x the hit writes' Little bound $((lat / writes))"
      failures=$((failures + 1))
    else
      echo "  dram.latency=400: $c launch cycles, $(awk -v c="$c" -v b="$lat" -v w="$writes" 'BEGIN { printf "%.3f", c * w / b }') x the hit writes' Little bound"
    fi
  fi
done

status=PASS
[ "$failures" -eq 0 ] || status=FAIL
echo "timing-goldens: $checks checks, $failures failed -> $status"
[ "$failures" -eq 0 ]
