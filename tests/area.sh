#!/usr/bin/env bash
# Synthesize each unit named with yosys (generic cells) and print its cell
# and flip-flop counts, the seconds yosys took and its CPU seconds (from its
# log: on a loaded host the first grows, the second hardly); `make area`
# runs this.
#   tests/area.sh [UNIT[:PARAM=VALUE,...]]...
# Default: the datapath units, the ray set-up and one traversal slot. A
# unit's parameters are set with chparam before synthesis, e.g.
# rt_trav_core:NumSlots=1. AREA_BLACKBOX="rt_box_unit ..." reads those
# modules as black boxes (ports only): each instance counts as one cell, its
# flip-flops not at all. AREA_FILES names another file list than
# rtl_model/rtl/rt_files.f. Logs and full stat output go to build/area/.
# yosys 0.23 goes on past SystemVerilog it misreads (an identifier it does
# not resolve becomes an undriven wire), so such warnings fail the unit too.
set -euo pipefail
cd "$(dirname "$0")/.."
units=${*:-"rt_fp_add rt_fp_mul rt_fp_det2 rt_fp_div rt_fp_cmp rt_box_unit rt_tri_unit rt_ray_setup rt_trav_slot"}
blackbox=" ${AREA_BLACKBOX:-} "
files="" libs=""
list=${AREA_FILES:-rtl_model/rtl/rt_files.f}
[ -r "$list" ] || { echo "area: AREA_FILES: cannot read $list" >&2; exit 2; }
for f in $(grep -v '^//' "$list"); do
  if [[ "$blackbox" == *" $(basename "$f" .sv) "* ]]; then libs+=" $f"; else files+=" $f"; fi
done
for b in $blackbox; do
  [[ "$libs" == *"/$b.sv"* ]] || { echo "area: AREA_BLACKBOX: no $b.sv in $list" >&2; exit 2; }
done
misread='is implicitly declared|is used but has no driver|out of bounds on signal'
mkdir -p build/area
printf '%-28s %10s %10s %9s %9s\n' unit cells flipflops seconds 'cpu s'
for spec in $units; do
  u=${spec%%:*}
  script="read_verilog -sv$files;"
  [ -n "$libs" ] && script+=" read_verilog -sv -lib$libs;"
  name=$u
  if [ "$spec" != "$u" ]; then
    IFS=',' read -r -a params <<< "${spec#*:}"
    for kv in "${params[@]}"; do
      case "$kv" in
        [A-Za-z]*=[0-9]*) script+=" chparam -set ${kv%%=*} ${kv#*=} $u;"; name+="_${kv%%=*}-${kv#*=}" ;;
        *) echo "area: $spec: parameter '$kv' is not NAME=NUMBER" >&2; exit 2 ;;
      esac
    done
  fi
  log=build/area/$name.log stat=build/area/$name.stat
  rm -f "$log" "$stat" "$stat.sum"
  start=$(date +%s%N)
  if ! yosys -q -l "$log" -p "$script synth -top $u; tee -o $stat stat" > /dev/null 2>&1; then
    echo "area: yosys failed on $spec: $(grep -m 1 'ERROR' "$log" || echo 'no ERROR line'); see $log" >&2
    exit 1
  fi
  seconds=$(awk -v ns=$(( $(date +%s%N) - start )) 'BEGIN { printf "%.1f", ns / 1e9 }')
  if grep -Eq "$misread" "$log"; then
    echo "area: yosys misread $spec: $(grep -E -m 1 "$misread" "$log"); see $log" >&2
    exit 1
  fi
  # The totals: the design hierarchy's section when the unit has submodules,
  # else the unit's own (the last section either way).
  awk '/^=== / { cells = 0; ffs = 0 }
       /Number of cells:/ { cells = $4 }
       $1 ~ /^\$_.*DFF.*_$/ { ffs += $2 }
       END { printf "%s %s\n", cells, ffs }' "$stat" > "$stat.sum"
  read -r cells ffs < "$stat.sum"
  cpu=$(sed -n 's/.*CPU: user \([0-9.]*\)s system \([0-9.]*\)s.*/\1 \2/p' "$log" | awk '{ printf "%.1f", $1 + $2 }')
  printf '%-28s %10s %10s %9s %9s\n' "$spec" "$cells" "$ffs" "$seconds" "${cpu:-?}"
done
