#!/usr/bin/env bash
# The control CPU's cost table (make calibrate-cpu; docs/timing.md, "The
# control CPU"): runs the firmware built for rv32imf on the calibration
# frames under qemu-riscv32, counts each kernel call's instructions with the
# plugin, fits the costs per kernel and writes sim/platform/rt_cpu_costs.h
# (or FILE). The counts are deterministic: the same firmware gives the same
# table. About 10 s.
#   calibrate_cpu.sh [--quick] [FILE]
# --quick: two tiny frames only, to show that the calibration runs (suite
# calibrate-cpu); a table that says so in its header, not one to use.
set -euo pipefail
cd "$(dirname "$0")/../../.."
. tests/firmware/cpu/cpu_lib.sh
quick=
if [ "${1:-}" = --quick ]; then quick=1; shift; fi
case "${1:-}" in -*) echo "calibrate_cpu.sh: unknown option $1 (--quick)" >&2; exit 2 ;; esac
out=${1:-sim/platform/rt_cpu_costs.h}
[ -d "$(dirname "$out")" ] || { echo "calibrate_cpu.sh: cannot write $out: no directory $(dirname "$out")" >&2; exit 2; }
tests/firmware/cpu/build_harness.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
files=()
runs=""
while IFS='|' read -r name scene args; do
  # shellcheck disable=SC2086
  cpu_measure "$tmp" "$name" "$scene" $args
  files+=("$tmp/$name.icount")
  runs+="//   $name: $scene $args"$'\n'
done < <(if [ -n "$quick" ]; then cpu_calibration_runs | grep -E '^(cornell8|glossy4)\|'; else cpu_calibration_runs; fi)
cpu_fit "${files[@]}" > "$tmp/fit"
mapfile -t names < <(cpu_kernel_names)
tree=$(git rev-parse HEAD:firmware)
dirty=$(git status --porcelain -- firmware rtl_model/cmodel | head -n 1)
{
  echo "// rt_cpu_costs.h - the control CPU's instructions per kernel call, written by"
  echo "// tests/firmware/cpu/calibrate_cpu.sh (make calibrate-cpu); do not edit."
  echo "//"
  echo "// Measured under qemu-riscv32 (the plugin qemu_icount.c) on the firmware built"
  echo "// for rv32imf, tree $tree of firmware/${dirty:+ with uncommitted changes}, and fitted per"
  echo "// kernel over every call of these frames (rtsim --engine golden):"
  [ -n "$quick" ] && echo "// (--quick: two tiny frames, to show that the calibration runs; not a table to use)"
  printf '%s' "$runs"
  echo "// instructions = fixed + per_item * items + per_inner * inner"
  echo "//              + per_nlogn * items * log2(items)"
  echo "#ifndef RT_CPU_COSTS_H"
  echo "#define RT_CPU_COSTS_H"
  echo ""
  echo "#include \"rt_hal.h\""
  echo ""
  echo "#define RT_CPU_COSTS_FIRMWARE_TREE \"$tree\""
  echo ""
  echo "// {fixed, per_item, per_inner, per_nlogn} by rt_cpu_kernel"
  echo "static const double rt_cpu_costs[RT_CPU_KERNELS][4] = {"
  awk -v names="${names[*]}" 'BEGIN { split(names, nm, " ") }
       { printf "    {%s, %s, %s, %s},   // %d %s\n", $2, $3, $4, $5, $1, nm[$1 + 1] }' "$tmp/fit"
  echo "};"
  echo ""
  echo "#endif"
} > "$tmp/costs.h"
mv "$tmp/costs.h" "$out"
echo "calibrate-cpu: ${#files[@]} frames, $(cat "${files[@]}" | wc -l) kernel calls -> $out"
