#!/usr/bin/env bash
# The register map exists twice: rtl_model/rtl/rt_regs_pkg.sv (RTL) and
# firmware/hal/rt_regs.h (HAL, platform). Every constant of one must be in the
# other with the same value (SV CamelCase X <-> C RT_X in UPPER_SNAKE). The C
# header's block "BEGIN rt_pkg codes" .. "END rt_pkg codes" holds the codes of
# rt_pkg.sv instead; tests/check_codes.sh checks it.
set -euo pipefail
cd "$(dirname "$0")/.."
sv=rtl_model/rtl/rt_regs_pkg.sv
c=firmware/hal/rt_regs.h
# SV: localparam <type> Name = <value>;  ->  RT_NAME value (decimal)
sv_list=$(sed -n 's/^ *localparam [^=]* \([A-Z][A-Za-z0-9]*\) *= *\([^;]*\);.*/\1 \2/p' "$sv" |
  while read -r name val; do
    snake=$(echo "$name" | sed 's/\([a-z0-9]\)\([A-Z]\)/\1_\2/g' | tr a-z A-Z)
    snake=${snake#REG_}; [ "$name" != "${name#Reg}" ] && snake="REG_${snake}"
    v=${val//_/}
    case "$v" in
      *\'h*) v=$((16#${v#*\'h})) ;;
      *\'d*) v=$((10#${v#*\'d})) ;;
      *) v=$((v)) ;;
    esac
    echo "RT_$snake $v"
  done | sort)
c_list=$(sed '/BEGIN rt_pkg codes/,/END rt_pkg codes/d' "$c" |
  sed -n 's/^#define \(RT_[A-Z0-9_]*\) \{1,\}\(0x[0-9a-fA-F]*\|[0-9]\{1,\}\)u\{0,1\}\( .*\)\{0,1\}$/\1 \2/p' |
  while read -r name val; do echo "$name $((val))"; done | sort)
if ! diff <(echo "$sv_list") <(echo "$c_list") > build/regmap.diff 2>&1; then
  echo "FAIL regmap: $sv and $c disagree (< SV, > C):"
  cat build/regmap.diff
  exit 1
fi
n=$(echo "$sv_list" | wc -l)
[ "$n" -gt 40 ] || { echo "FAIL regmap: only $n constants found"; exit 1; }
echo "regmap: $n constants, RTL and HAL agree -> PASS"
