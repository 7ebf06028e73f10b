#!/usr/bin/env bash
# Suite cpu-calibration (docs/timing.md, "The control CPU"): the control
# CPU's cost table against fresh measurements under qemu-riscv32.
#   0. The plugin counts exactly: icount_selftest.S's known counts, the
#      instructions between PAUSE and RESUME left out. rtsim
#      --write-scene-block writes the block the harness reads (the scene
#      header's magic at 0x100, its size the heap's address) and a path it
#      cannot write is one line on stderr and exit 1.
#   1. The calibration, redone, gives the committed table
#      (sim/platform/rt_cpu_costs.h) exactly: the counts are deterministic.
#   2. On frames that are not calibration frames (other scenes, sizes and
#      samples), the table's prediction of each kernel's instructions is
#      within MAX_KERNEL_ERR_PCT of the count under qemu, the frame's total
#      within MAX_FRAME_ERR_PCT; the errors are printed.
#   3. rtsim's cpu.<kernel>.calls, .items and .inner are the harness's (the
#      host-compiled and the rv32imf firmware did the same work), its
#      .instructions are the table applied call by call, its .cycles the
#      instructions times cpu.cpi (rounded), and the kernels sum to
#      cpu.instructions and cpu.cycles; cpu.seconds is cpu.cycles at
#      cpu.clock_mhz.
#   4. RTL engine: the accelerator's cycles and the image do not depend on
#      cpu.cpi, and the frame's time (sim.ticks) grows by the CPU's time
#      (the firmware waits for each launch: no overlap).
set -uo pipefail
cd "$(dirname "$0")/../../.."
. tests/firmware/cpu/cpu_lib.sh
MAX_KERNEL_ERR_PCT=15
MAX_FRAME_ERR_PCT=12
checks=0
failures=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL cpu-calibration: $*"; failures=$((failures + 1)); }
check() {   # check WHAT GOT WANT
  checks=$((checks + 1))
  [ "$2" == "$3" ] || fail "$1: $2, expected $3"
}
stat() { awk -v k="$2" '$1 == k { print $2 }' "$1/stats.txt"; }
tests/firmware/cpu/build_harness.sh || { echo "FAIL cpu-calibration: the harness does not build"; exit 1; }
mapfile -t names < <(cpu_kernel_names)

# 0. the counter and the scene block
qemu-riscv32 -plugin "$CPU_BUILD/qemu_icount.so,out=$tmp/selftest" "$CPU_BUILD/icount_selftest.elf" ||
  fail "icount_selftest.elf failed"
check "the plugin's self-test (kernel items inner instructions)" "$(tr '\n' ' ' < "$tmp/selftest")" \
  "1 1000 0 2008 2 10 0 35 "
build/rtsim --scene scenes/cornell.json --engine golden --res 8x8 --spp 1 -q --out "$tmp/blk" \
  --set platform.device_memory_bytes=$CPU_MEM_BYTES \
  --write-scene-block "$tmp/blk.bin" || fail "rtsim --write-scene-block failed"
check "the scene block's magic at 0x100" "$(od -An -c -j 256 -N4 "$tmp/blk.bin" | tr -d ' ')" "RTSC"
# (the harness refuses a block whose size is not the scene header's heap address)
check "the harness on the scene block" "$(qemu-riscv32 "$CPU_BUILD/cpu_harness.elf" "$tmp/blk.bin")" \
  "status 0 passes 1 rays $(stat "$tmp/blk" rays.total)"
build/rtsim --scene scenes/cornell.json --engine golden --res 8x8 --spp 1 -q --out "$tmp/blk2" \
  --write-scene-block /nonexistent/dir/blk.bin > "$tmp/blk2.out" 2> "$tmp/blk2.err"
check "--write-scene-block /nonexistent/dir/blk.bin: exit code" "$?" 1
check "--write-scene-block /nonexistent/dir/blk.bin: stderr lines" "$(wc -l < "$tmp/blk2.err")" 1
checks=$((checks + 1))
grep -q '^rtsim: --write-scene-block: cannot write /nonexistent/dir/blk.bin' "$tmp/blk2.err" ||
  fail "--write-scene-block /nonexistent/dir/blk.bin: $(cat "$tmp/blk2.err")"

# 1. the committed table
if tests/firmware/cpu/calibrate_cpu.sh "$tmp/costs.h" > /dev/null; then
  rows() { sed -n '/^static const double rt_cpu_costs/,/^};/p' "$1"; }
  checks=$((checks + 1))
  if [ "$(rows "$tmp/costs.h")" == "$(rows sim/platform/rt_cpu_costs.h)" ]; then
    echo "  the calibration gives the committed table exactly (${#names[@]} kernels)"
  else
    fail "the calibration gives another table than sim/platform/rt_cpu_costs.h (the firmware changed? run make calibrate-cpu):"
    diff <(rows sim/platform/rt_cpu_costs.h) <(rows "$tmp/costs.h") | sed 's/^/    /'
  fi
else
  fail "the calibration failed"
fi
# The committed table's rows as cpu_predict reads them.
sed -n 's/^ *{\([-0-9.]*\), \([-0-9.]*\), \([-0-9.]*\), \([-0-9.]*\)}, *\/\/ \([0-9]*\) .*/\5 \1 \2 \3 \4/p' \
  sim/platform/rt_cpu_costs.h > "$tmp/table"
checks=$((checks + 1))
[ "$(wc -l < "$tmp/table")" == "${#names[@]}" ] || fail "rt_cpu_costs.h: $(wc -l < "$tmp/table") rows, ${#names[@]} kernels"

# 2 and 3. frames the table was not fitted on
while IFS='|' read -r name scene args; do
  # shellcheck disable=SC2086
  if ! cpu_measure "$tmp" "$name" "$scene" $args; then
    fail "$name: rtsim or the harness failed"
    continue
  fi
  d=$tmp/$name
  check "$name: the harness's rays" "$(awk '{print $6}' "$d.harness")" "$(stat "$d" rays.total)"
  cpu_predict "$tmp/table" "$d.icount" > "$d.pred"
  instr=0 cycles=0 meas=0 pred=0
  cpi=$(grep -m 1 '"cpu.cpi"' "$d/config.json" | sed 's/.*: *\([0-9.]*\).*/\1/')
  line="  $name:"
  while read -r k calls items inner m p; do
    n=${names[$k]}
    check "$name: cpu.$n.calls" "$(stat "$d" cpu.$n.calls)" "$calls"
    check "$name: cpu.$n.items" "$(stat "$d" cpu.$n.items)" "$items"
    [ -n "$(stat "$d" cpu.$n.inner)" ] && check "$name: cpu.$n.inner" "$(stat "$d" cpu.$n.inner)" "$inner"
    check "$name: cpu.$n.instructions" "$(stat "$d" cpu.$n.instructions)" "$p"
    want_cycles=$(awk -v i="$p" -v c="$cpi" 'BEGIN { printf "%d", int(i * c + 0.5) }')   # llround
    check "$name: cpu.$n.cycles" "$(stat "$d" cpu.$n.cycles)" "$want_cycles"
    instr=$((instr + p)); cycles=$((cycles + want_cycles)); meas=$((meas + m)); pred=$((pred + p))
    err=$(awk -v p="$p" -v m="$m" 'BEGIN { printf "%+.1f", 100 * (p - m) / m }')
    line+=" $n $err%"
    checks=$((checks + 1))
    if awk -v e="$err" -v b=$MAX_KERNEL_ERR_PCT 'BEGIN { exit !(e > b || e < -b) }'; then
      fail "$name: $n: predicted $p instructions, measured $m ($err%, bound $MAX_KERNEL_ERR_PCT%)"
    fi
  done < "$d.pred"
  check "$name: cpu.instructions" "$(stat "$d" cpu.instructions)" "$instr"
  check "$name: cpu.cycles" "$(stat "$d" cpu.cycles)" "$cycles"
  check "$name: cpu.seconds" "$(stat "$d" cpu.seconds)" "$(awk -v c="$cycles" 'BEGIN { printf "%.6g", c / 1e9 }')"
  err=$(awk -v p="$pred" -v m="$meas" 'BEGIN { printf "%+.2f", 100 * (p - m) / m }')
  echo "$line"
  echo "  $name: frame $pred instructions predicted, $meas measured ($err%)"
  checks=$((checks + 1))
  if awk -v e="$err" -v b=$MAX_FRAME_ERR_PCT 'BEGIN { exit !(e > b || e < -b) }'; then
    fail "$name: the frame's instructions predicted $pred, measured $meas ($err%, bound $MAX_FRAME_ERR_PCT%)"
  fi
done <<'RUNS'
sphere16|scenes/sphere-light.json|--res 16x16 --spp 2
bunny16|scenes/cornell-bunny.json|--res 16x16 --spp 1
cornell20s|scenes/cornell.json|--res 20x20 --spp 2 --set render.wavefront=stencil
glossy12|scenes/glossy.json|--res 12x12 --spp 1 --set render.learned_occlusion=true
RUNS

# 4. the RTL engine: the CPU's time is added to the frame's, nothing else moves
for cpi in 0 1.5 3; do
  build/rtsim --scene scenes/cornell.json --res 16x16 --spp 1 --set cpu.cpi=$cpi --out "$tmp/rtl$cpi" -q ||
    fail "rtsim --set cpu.cpi=$cpi failed"
done
for cpi in 1.5 3; do
  for k in sim.cycles sim.launch_cycles image.digest mem.requests; do
    check "rtl cpu.cpi=$cpi: $k" "$(stat "$tmp/rtl$cpi" $k)" "$(stat "$tmp/rtl0" $k)"
  done
  grown=$(( $(stat "$tmp/rtl$cpi" sim.ticks) - $(stat "$tmp/rtl0" sim.ticks) ))
  cpu_ps=$(( $(stat "$tmp/rtl$cpi" cpu.cycles) * 1000 ))
  err=$(awk -v g="$grown" -v c="$cpu_ps" 'BEGIN { printf "%+.3f", 100 * (g - c) / c }')
  echo "  rtl cpu.cpi=$cpi: the frame grew by $grown ps, the CPU's cycles are $cpu_ps ps ($err%)"
  checks=$((checks + 1))
  awk -v e="$err" 'BEGIN { exit !(e > 0.5 || e < -0.5) }' && fail "rtl cpu.cpi=$cpi: the frame grew by $grown ps, not the CPU's $cpu_ps ps"
done
check "rtl cpu.cpi=0: cpu.cycles" "$(stat "$tmp/rtl0" cpu.cycles)" 0

if [ "$checks" -eq 0 ]; then
  echo "FAIL cpu-calibration: no checks ran"
  exit 1
fi
if [ "$failures" -ne 0 ]; then
  echo "cpu-calibration: $failures of $checks checks failed -> FAIL"
  exit 1
fi
echo "cpu-calibration: $checks checks -> PASS"
