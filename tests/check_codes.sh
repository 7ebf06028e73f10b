#!/usr/bin/env bash
# The codes software shares with the accelerator are defined once, in
# rtl_model/rtl/rt_pkg.sv; the C model, firmware/hal and sim spell them again
# in C. This suite reads both sides and fails, naming the code, when a name or
# a value differs or a code is missing on one side:
#   trav_scheme_e   <-> rt_trav_scheme (RT_TRAV_*, rtl_model/cmodel/rt_trav.h)
#   trav_status_e   <-> rt_trav_status (RT_TRAV_OK, RT_TRAV_ERR_*)
#   step_kind_e     <-> rt_step_kind (RT_STEP_*, rtl_model/cmodel/rt_exec.h)
#   exec_mode_e     <-> RT_MODE_EXEC_* (firmware/hal/rt_regs.h)
#   mode_t          <-> RT_MODE_<FIELD>_SHIFT / _BITS, RT_MODE_MASK
#   HitFlag*        <-> RT_HIT_FLAG_* and the hit dumps' Python reader's HIT_FLAG_*
#   slot_cycle_e    <-> RT_CYC_* and the sim's slots.* table (sim/cli/rt_codes.cpp)
#   trav_ctr_t      <-> rt_trav_counters' fields and the sim's trav.* table
#   TravCounters, StepKinds, SlotCycleClasses <-> the C counts
# Usage: tests/check_codes.sh [ROOT]  (ROOT: a source tree, default this one)
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
sv=$root/rtl_model/rtl/rt_pkg.sv
trav_h=$root/rtl_model/cmodel/rt_trav.h
exec_h=$root/rtl_model/cmodel/rt_exec.h
regs_h=$root/firmware/hal/rt_regs.h
codes_cpp=$root/sim/cli/rt_codes.cpp
dump_py=$root/sim/report/rt_hit_dump.py
for f in "$sv" "$trav_h" "$exec_h" "$regs_h" "$codes_cpp" "$dump_py"; do
  [ -r "$f" ] || { echo "FAIL codes: cannot read $f"; exit 1; }
done

checks=0
fails=0
fail() { echo "FAIL codes: $*"; fails=$((fails + 1)); }
# same WHAT EXPECTED GOT [EXPECTED_SIDE GOT_SIDE]: one check
same() {
  checks=$((checks + 1))
  [ "$2" = "$3" ] || fail "$1: ${4:-rt_pkg.sv} has $2, ${5:-C} has $3"
}

# A number in SV (2'd3, 12'h00a, 8) or C (0x3ff3u, 7u, 10) notation, in decimal.
num() {
  local v=${1//_/}
  v=${v%u}
  case "$v" in
    *\'h*) echo $((16#${v#*\'h})) ;;
    *\'d*) echo $((10#${v#*\'d})) ;;
    *\'b*) echo $((2#${v#*\'b})) ;;
    *) echo $((v)) ;;
  esac
}
# CamelCase -> UPPER_SNAKE
snake() { echo "$1" | sed 's/\([a-z0-9]\)\([A-Z]\)/\1_\2/g' | tr a-z A-Z; }

# "Member value" lines of the typedef enum NAME in FILE, members matching
# the regex MEMBER, comments starting with COMMENT (the one parser of both
# languages' enums)
enum_members() {   # enum_members NAME FILE MEMBER COMMENT
  awk -v want="$1" -v member="^[[:space:]]*$3[[:space:]]*=" -v comment="$4" '
    /typedef enum/ { inside = 1; n = 0; next }
    inside && /^[[:space:]]*}/ {
      name = $0; sub(/^[[:space:]]*}[[:space:]]*/, "", name); sub(/;.*/, "", name)
      if (name == want) for (i = 0; i < n; i++) print m[i]
      inside = 0; next
    }
    inside && $0 ~ member {
      line = $0; c = index(line, comment); if (c) line = substr(line, 1, c - 1)
      gsub(/[,[:space:]]/, "", line)
      split(line, kv, "="); m[n++] = kv[1] " " kv[2]
    }' "$2" | while read -r k v; do echo "$k $(num "$v")"; done
}
# "Member value" lines of SV typedef enum NAME
sv_enum() { enum_members "$1" "$sv" '[A-Z][A-Za-z0-9]*' '//'; }
# bits of SV typedef enum NAME (from "typedef enum logic [h:l]")
sv_enum_bits() {
  awk -v want="$1" '
    /typedef enum/ { hdr = $0; inside = 1; next }
    inside && /^[[:space:]]*}/ {
      name = $0; sub(/^[[:space:]]*}[[:space:]]*/, "", name); sub(/;.*/, "", name)
      if (name == want && match(hdr, /\[[0-9]+:[0-9]+\]/)) {
        split(substr(hdr, RSTART + 1, RLENGTH - 2), hl, ":"); print hl[1] - hl[2] + 1
      }
      inside = 0
    }' "$sv"
}
# "field bits" lines of SV typedef struct packed NAME, MSB first
sv_struct() {
  local line type field bits
  awk -v want="$1" '
    /typedef struct packed/ { inside = 1; n = 0; next }
    inside && /^[[:space:]]*}/ {
      name = $0; sub(/^[[:space:]]*}[[:space:]]*/, "", name); sub(/;.*/, "", name)
      if (name == want) for (i = 0; i < n; i++) print m[i]
      inside = 0; next
    }
    inside && /;/ { line = $0; sub(/\/\/.*/, "", line); sub(/;.*/, "", line); m[n++] = line }' "$sv" |
  while read -r line; do
    field=${line##* }
    type=${line% *}
    type=$(echo "$type" | sed 's/[[:space:]]*$//')
    case "$type" in
      logic) bits=1 ;;
      logic*\[*:*\]*) bits=$(echo "$type" | sed 's/.*\[\([0-9]*\):\([0-9]*\)\].*/\1 \2/' |
                              { read -r h l; echo $((h - l + 1)); }) ;;
      *) bits=$(sv_enum_bits "$type") ;;
    esac
    echo "$field ${bits:-?}"
  done
}
# value of SV localparam NAME
sv_param() {
  sed -n "s/^ *localparam [^=]*[[:space:]]$1 *= *\([^;]*\);.*/\1/p" "$sv" | head -1 |
    while read -r v; do num "$v"; done
}
# "NAME value" lines of C typedef enum { ... } NAME; in FILE
c_enum() { enum_members "$1" "$2" 'RT_[A-Z0-9_]*' '/*'; }
# "NAME value" lines of the numeric #defines of FILE matching the regex RE
c_defines() {
  sed -n 's/^#define \(RT_[A-Z0-9_]*\) \{1,\}\(0x[0-9a-fA-F]*u\{0,1\}\|[0-9]\{1,\}u\{0,1\}\)\( .*\)\{0,1\}$/\1 \2/p' "$2" |
    grep -E "^($1) " | while read -r k v; do echo "$k $(num "$v")"; done
}
# value of C #define NAME in FILE
c_define() { c_defines "$1" "$2" | awk '{ print $2 }'; }

# compare_enum LABEL SV_ENUM SV_PREFIX C_PREFIX C_LIST [SVNAME=CNAME ...]:
# each member SV_PREFIX<Rest> is C_PREFIX<REST> (or the exception's C name)
# with the same value, and C_LIST holds no other code.
compare_enum() {
  local label=$1 sv_name=$2 sv_pre=$3 c_pre=$4 c_list=$5
  shift 5
  local -A cval=() seen=() except=()
  local k v e cname
  for e in "$@"; do except[${e%%=*}]=${e#*=}; done
  while read -r k v; do [ -n "$k" ] && cval[$k]=$v; done <<< "$c_list"
  local sv_list
  sv_list=$(sv_enum "$sv_name")
  [ -n "$sv_list" ] || { fail "$label: no typedef enum $sv_name in rt_pkg.sv"; return; }
  [ ${#cval[@]} -gt 0 ] || { fail "$label: no C codes found"; return; }
  while read -r k v; do
    if [ -n "${except[$k]:-}" ]; then
      cname=${except[$k]}
    elif [ "${k#"$sv_pre"}" != "$k" ]; then
      cname=$c_pre$(snake "${k#"$sv_pre"}")
    else
      checks=$((checks + 1)); fail "$label: $sv_name::$k does not start with $sv_pre"; continue
    fi
    checks=$((checks + 1))
    if [ -z "${cval[$cname]:-}" ]; then
      fail "$label: $sv_name::$k = $v has no C twin $cname"
    elif [ "${cval[$cname]}" != "$v" ]; then
      fail "$label: $sv_name::$k = $v but $cname = ${cval[$cname]}"
    fi
    seen[$cname]=1
  done <<< "$sv_list"
  for k in "${!cval[@]}"; do
    checks=$((checks + 1))
    [ -n "${seen[$k]:-}" ] || fail "$label: $k = ${cval[$k]} is not in rt_pkg.sv's $sv_name"
  done
}

# ---- the enums
compare_enum "traversal scheme" trav_scheme_e Trav RT_TRAV_ "$(c_enum rt_trav_scheme "$trav_h")"
compare_enum "ray status" trav_status_e Status RT_TRAV_ERR_ "$(c_enum rt_trav_status "$trav_h")" \
  StatusOk=RT_TRAV_OK
compare_enum "step kind" step_kind_e Step RT_STEP_ "$(c_enum rt_step_kind "$exec_h" | grep -v '^RT_STEP_KINDS ')"
compare_enum "execution mode" exec_mode_e Exec RT_MODE_EXEC_ \
  "$(c_defines 'RT_MODE_EXEC_[A-Z0-9_]*' "$regs_h" | grep -Ev '_(SHIFT|BITS) ')"
compare_enum "slot-cycle class" slot_cycle_e Cyc RT_CYC_ "$(c_defines 'RT_CYC_[A-Z0-9_]*' "$regs_h")"

# ---- the counts
same "StepKinds (RT_STEP_KINDS)" "$(sv_param StepKinds)" "$(c_enum rt_step_kind "$exec_h" | awk '$1 == "RT_STEP_KINDS" { print $2 }')"
same "step_kind_e's members" "$(sv_param StepKinds)" "$(sv_enum step_kind_e | wc -l)" StepKinds step_kind_e
same "3 x StepKinds (RT_REG_STENCIL_COUNT)" "$(( $(sv_param StepKinds) * 3 ))" "$(c_define RT_REG_STENCIL_COUNT "$regs_h")"
same "SlotCycleClasses (RT_REG_SLOTS_COUNT)" "$(sv_param SlotCycleClasses)" "$(c_define RT_REG_SLOTS_COUNT "$regs_h")"
same "slot_cycle_e's members" "$(sv_param SlotCycleClasses)" "$(sv_enum slot_cycle_e | wc -l)" \
  SlotCycleClasses slot_cycle_e
same "TravCounters (RT_TRAV_COUNTER_FIELDS)" "$(sv_param TravCounters)" "$(c_define RT_TRAV_COUNTER_FIELDS "$trav_h")"
same "TravCounters (RT_REG_CTR_COUNT)" "$(sv_param TravCounters)" "$(c_define RT_REG_CTR_COUNT "$regs_h")"
same "trav_ctr_t's fields" "$(sv_param TravCounters)" "$(sv_struct trav_ctr_t | wc -l)" TravCounters trav_ctr_t

# ---- the MODE register: each field's position and width
mode=$(sv_struct mode_t)
[ -n "$mode" ] || fail "MODE: no typedef struct packed mode_t in rt_pkg.sv"
lsb=$(echo "$mode" | awk '{ s += $2 } END { print s + 0 }')
same "mode_t's width" 32 "$lsb" "the MODE register" mode_t
mask=0
declare -A mode_fields=()
while read -r field bits; do
  [ -n "$field" ] || continue
  case "$bits" in
    ''|*[!0-9]*) checks=$((checks + 1)); fail "MODE: mode_t.$field's type has no width in rt_pkg.sv"; continue ;;
  esac
  lsb=$((lsb - bits))
  F=$(echo "$field" | tr a-z A-Z)
  mode_fields[$F]=1
  case "$field" in
    reserved*)
      checks=$((checks + 1))
      [ -z "$(c_define "RT_MODE_${F}_SHIFT" "$regs_h")" ] ||
        fail "MODE: mode_t.$field is reserved but rt_regs.h has RT_MODE_${F}_SHIFT"
      continue ;;
  esac
  same "MODE field $field [$((lsb + bits - 1)):$lsb] (RT_MODE_${F}_SHIFT)" "$lsb" \
    "$(c_define "RT_MODE_${F}_SHIFT" "$regs_h")"
  same "MODE field $field [$((lsb + bits - 1)):$lsb] (RT_MODE_${F}_BITS)" "$bits" \
    "$(c_define "RT_MODE_${F}_BITS" "$regs_h")"
  mask=$((mask | (((1 << bits) - 1) << lsb)))
done <<< "$mode"
same "MODE fields' mask (RT_MODE_MASK)" "$mask" "$(c_define RT_MODE_MASK "$regs_h")"
while read -r k v; do
  [ -n "$k" ] || continue
  f=${k#RT_MODE_}; f=${f%_SHIFT}; f=${f%_BITS}
  checks=$((checks + 1))
  [ -n "${mode_fields[$f]:-}" ] || fail "MODE: $k = $v is no field of rt_pkg.sv's mode_t"
done <<< "$(c_defines 'RT_MODE_[A-Z0-9_]*_(SHIFT|BITS)' "$regs_h")"
same "mode_t.scheme's type" trav_scheme_e "$(grep -E '^[[:space:]]*[a-z_]+[[:space:]]+scheme;' "$sv" | awk '{ print $1 }')"
same "mode_t.exec's type" exec_mode_e "$(grep -E '^[[:space:]]*[a-z_]+[[:space:]]+exec;' "$sv" | awk '{ print $1 }')"

# ---- the hit record's flags
same "HitFlagHit (RT_HIT_FLAG_HIT)" "$(sv_param HitFlagHit)" "$(c_define RT_HIT_FLAG_HIT "$regs_h")"
same "HitFlagStatus (RT_HIT_FLAG_STATUS)" "$(sv_param HitFlagStatus)" "$(c_define RT_HIT_FLAG_STATUS "$regs_h")"
same "trav_status_e's width (RT_HIT_FLAG_STATUS_BITS)" "$(sv_enum_bits trav_status_e)" \
  "$(c_define RT_HIT_FLAG_STATUS_BITS "$regs_h")"
py_const() { sed -n "s/^$1 = \([0-9]*\)\( .*\)\{0,1\}$/\1/p" "$dump_py"; }
same "HitFlagHit (rt_hit_dump.py's HIT_FLAG_HIT)" "$(sv_param HitFlagHit)" "$(py_const HIT_FLAG_HIT)" rt_pkg.sv Python
same "HitFlagStatus (rt_hit_dump.py's HIT_FLAG_STATUS)" "$(sv_param HitFlagStatus)" "$(py_const HIT_FLAG_STATUS)" \
  rt_pkg.sv Python
same "trav_status_e's width (rt_hit_dump.py's HIT_FLAG_STATUS_BITS)" "$(sv_enum_bits trav_status_e)" \
  "$(py_const HIT_FLAG_STATUS_BITS)" rt_pkg.sv Python
checks=$((checks + 1))
[ -z "$(c_defines 'RT_HIT_FLAG_[A-Z0-9_]*' "$regs_h" | grep -Ev '^RT_HIT_FLAG_(HIT|STATUS|STATUS_BITS) ')" ] ||
  fail "hit flags: rt_regs.h has RT_HIT_FLAG_* constants rt_pkg.sv has no HitFlag* for"

# ---- the per-ray counters: trav_ctr_t (MSB first) is rt_trav_counters (first field first)
ctr_sv=$(sv_struct trav_ctr_t | tac)
ctr_c=$(awk '/typedef struct/ { inside = 1; n = 0; next }
  inside && /^[[:space:]]*}/ { name = $0; sub(/^[[:space:]]*}[[:space:]]*/, "", name); sub(/;.*/, "", name)
    if (name == "rt_trav_counters") for (i = 0; i < n; i++) print f[i]; inside = 0; next }
  inside && /^[[:space:]]*uint32_t[[:space:]]+[a-z_0-9]+;/ { x = $2; sub(/;.*/, "", x); f[n++] = x }' "$trav_h" |
  head -n "$(c_define RT_TRAV_COUNTER_FIELDS "$trav_h")")
ctr_sim=$(awk '/kTravCounterStats\[/ { inside = 1; next } inside && /^};/ { inside = 0 }
  inside' "$codes_cpp" | grep -o '{"[a-z_0-9]*"' | tr -d '{"')
[ -n "$ctr_sv" ] || fail "counters: no typedef struct packed trav_ctr_t in rt_pkg.sv"
[ -n "$ctr_sim" ] || fail "counters: no kTravCounterStats table in $codes_cpp"
i=0
while read -r field bits; do
  [ -n "$field" ] || continue
  i=$((i + 1))
  same "trav_ctr_t.$field's width" 32 "$bits" "a counter register" trav_ctr_t
  same "counter $i (trav_ctr_t bits $((32 * i - 1)):$((32 * i - 32)), rt_trav_counters)" "$field" \
    "$(echo "$ctr_c" | sed -n "${i}p")"
  same "counter $i (trav_ctr_t, sim's trav.* stats in sim/cli/rt_codes.cpp)" "$field" \
    "$(echo "$ctr_sim" | sed -n "${i}p")"
done <<< "$ctr_sv"
same "rt_trav_counters' counters" "$i" "$(echo "$ctr_c" | grep -c .)" trav_ctr_t rt_trav_counters
same "sim's trav.* stats" "$i" "$(echo "$ctr_sim" | grep -c .)" trav_ctr_t sim/cli/rt_codes.cpp

# ---- the slot-cycle classes: the sim's slots.* table is in code order
cyc_sim=$(awk '/kSlotCycleClasses\[/ { inside = 1; next } inside && /^};/ { inside = 0 }
  inside' "$codes_cpp" | grep -o '{RT_CYC_[A-Z0-9_]*' | tr -d '{')
[ -n "$cyc_sim" ] || fail "slot cycles: no kSlotCycleClasses table in $codes_cpp"
i=0
while read -r k v; do
  [ -n "$k" ] || continue
  i=$((i + 1))
  same "slots.* stat $i (slot_cycle_e code $v, sim/cli/rt_codes.cpp)" "RT_CYC_$(snake "${k#Cyc}")" \
    "$(echo "$cyc_sim" | sed -n "${i}p")"
done <<< "$(sv_enum slot_cycle_e | sort -n -k2)"
same "sim's slots.* stats" "$i" "$(echo "$cyc_sim" | grep -c .)" slot_cycle_e sim/cli/rt_codes.cpp

if [ "$checks" -lt 60 ]; then
  echo "FAIL codes: only $checks checks ran (rt_pkg.sv or the C headers not parsed?)"
  exit 1
fi
if [ "$fails" -gt 0 ]; then
  echo "codes: $fails of $checks checks failed"
  exit 1
fi
echo "codes: $checks checks, rt_pkg.sv and the C side agree -> PASS"
