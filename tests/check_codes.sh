#!/usr/bin/env bash
# The codes software shares with the accelerator are defined once, in
# rtl_model/rtl/rt_pkg.sv. The C model, firmware/hal and sim take some from
# rt_pkg_codes.h, which rtl_model/rt_pkg_codes.awk writes from rt_pkg.sv at
# build time, and spell the others again in C. This suite reads rt_pkg.sv
# itself (its own parser, not the generator's) and holds against it what the C
# side compiles with (tests/codes_probe.c, built against the real headers) or
# spells; it fails, naming the code, when a name or a value differs or a code
# is missing on one side:
#   trav_scheme_e   <-> rt_trav_scheme (RT_TRAV_*) and its command-line names
#   trav_status_e   <-> rt_trav_status (RT_TRAV_OK, RT_TRAV_ERR_*)
#   step_kind_e     <-> rt_step_kind (RT_STEP_*, rtl_model/cmodel/rt_exec.h)
#   exec_mode_e     <-> RT_MODE_EXEC_* (firmware/hal/rt_regs.h)
#   mode_t          <-> RT_MODE_GET / RT_MODE_PUT's fields, RT_MODE_MASK
#   HitFlag*        <-> RT_HIT_FLAGS and the hit dumps' Python reader's HIT_FLAG_*
#   slot_cycle_e    <-> RT_CYC_* and the sim's slots.* table (sim/cli/rt_codes.cpp)
#   trav_ctr_t      <-> rt_trav_counters' fields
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

# What the C side compiles with: the probe, built against ROOT's headers and
# a header the generator writes from ROOT's rt_pkg.sv.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
awk -f "$root/rtl_model/rt_pkg_codes.awk" "$sv" > "$work/rt_pkg_codes.h" ||
  { echo "FAIL codes: rtl_model/rt_pkg_codes.awk cannot read $sv"; exit 1; }
${CC:-gcc} -std=c11 -Wall -Wextra -Werror -I"$work" -I"$root/rtl_model/cmodel" -I"$root/firmware/hal" \
  "$root/tests/codes_probe.c" "$root/rtl_model/cmodel/rt_trav.c" "$root/rtl_model/cmodel/rt_isect.c" \
  "$root/rtl_model/cmodel/rt_fp.c" -lm -o "$work/probe" 2> "$work/cc.log" ||
  { echo "FAIL codes: the C side does not build against rt_pkg.sv's codes:"; head -20 "$work/cc.log"; exit 1; }
probe=$("$work/probe")
# probe_list KIND: the probe's "NAME value ..." lines of KIND
probe_list() { echo "$probe" | awk -v k="$1" '$1 == k { $1 = ""; sub(/^ /, ""); print }'; }
probe_count() { probe_list count | awk -v n="$1" '$1 == n { print $2 }'; }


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

# The generator stops at a line of the section it cannot read, naming it.
awk '{ print } /BEGIN codes shared with software/ {
       print "  typedef struct packed {"; print "    widget_t w;"; print "  } bad_t;" }' "$sv" > "$work/bad.sv"
checks=$((checks + 1))
if awk -f "$root/rtl_model/rt_pkg_codes.awk" "$work/bad.sv" > /dev/null 2> "$work/bad.log"; then
  fail "rt_pkg_codes.awk accepted a field of unknown type widget_t"
else
  line=$(grep -n 'widget_t w;' "$work/bad.sv" | cut -d: -f1)
  grep -q "bad.sv:$line: a type this generator cannot size: widget_t" "$work/bad.log" ||
    fail "rt_pkg_codes.awk's message for an unknown type does not name bad.sv:$line: $(head -1 "$work/bad.log")"
fi

# ---- the enums
compare_enum "traversal scheme" trav_scheme_e Trav RT_TRAV_ "$(probe_list scheme | awk '{ print $1, $2 }')"
# a scheme's command-line name is its member's name in kebab-case
while read -r k v; do
  [ -n "$k" ] || continue
  same "traversal scheme $k's name (rt_trav_scheme_name, accel.traversal)" \
    "$(snake "${k#Trav}" | tr A-Z_ a-z-)" "$(probe_list scheme | awk -v v="$v" '$2 == v { print $3 }')"
done <<< "$(sv_enum trav_scheme_e)"
same "trav_scheme_e's members (RT_TRAV_SCHEMES)" "$(sv_enum trav_scheme_e | wc -l)" "$(probe_count RT_TRAV_SCHEMES)"
compare_enum "ray status" trav_status_e Status RT_TRAV_ERR_ "$(c_enum rt_trav_status "$trav_h")" \
  StatusOk=RT_TRAV_OK
compare_enum "step kind" step_kind_e Step RT_STEP_ "$(c_enum rt_step_kind "$exec_h" | grep -v '^RT_STEP_KINDS ')"
compare_enum "execution mode" exec_mode_e Exec RT_MODE_EXEC_ \
  "$(c_defines 'RT_MODE_EXEC_[A-Z0-9_]*' "$regs_h" | grep -Ev '_(SHIFT|BITS) ')"
compare_enum "slot-cycle class" slot_cycle_e Cyc RT_CYC_ "$(c_defines 'RT_CYC_[A-Z0-9_]*' "$regs_h")"

# ---- the counts
same "StepKinds (RT_STEP_KINDS)" "$(sv_param StepKinds)" "$(probe_count RT_STEP_KINDS)"
same "step_kind_e's members" "$(sv_param StepKinds)" "$(sv_enum step_kind_e | wc -l)" StepKinds step_kind_e
same "3 x StepKinds + 2 empty-lane counters (RT_REG_STENCIL_COUNT)" "$(( $(sv_param StepKinds) * 3 + 2 ))" "$(probe_count RT_REG_STENCIL_COUNT)"
same "SlotCycleClasses (RT_REG_SLOTS_COUNT)" "$(sv_param SlotCycleClasses)" "$(probe_count RT_REG_SLOTS_COUNT)"
same "slot_cycle_e's members" "$(sv_param SlotCycleClasses)" "$(sv_enum slot_cycle_e | wc -l)" \
  SlotCycleClasses slot_cycle_e
same "TravCounters (RT_TRAV_COUNTER_FIELDS)" "$(sv_param TravCounters)" "$(probe_count RT_TRAV_COUNTER_FIELDS)"
same "TravCounters (RT_REG_CTR_COUNT)" "$(sv_param TravCounters)" "$(probe_count RT_REG_CTR_COUNT)"
same "TravCounters (rt_trav_counters.fault_addr's index, after the counters)" "$(sv_param TravCounters)" \
  "$(probe_count fault_addr_index)"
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
      [ -z "$(probe_list mode | awk -v f="RT_MODE_$F" '$1 == f')" ] ||
        fail "MODE: mode_t.$field is reserved but the HAL reads RT_MODE_GET(mode, $F)"
      continue ;;
  esac
  same "MODE field $field [$((lsb + bits - 1)):$lsb] (RT_MODE_PUT($F, 1)'s bit)" "$lsb" \
    "$(probe_list mode | awk -v f="RT_MODE_$F" '$1 == f { print $2 }')"
  same "MODE field $field [$((lsb + bits - 1)):$lsb] (RT_MODE_GET(~0, $F)'s bits)" "$bits" \
    "$(probe_list mode | awk -v f="RT_MODE_$F" '$1 == f { print $3 }')"
  mask=$((mask | (((1 << bits) - 1) << lsb)))
done <<< "$mode"
same "MODE fields' mask (RT_MODE_MASK)" "$mask" "$(c_define RT_MODE_MASK "$regs_h")"
while read -r k lsb_c bits_c rest; do
  [ -n "$k" ] || continue
  checks=$((checks + 1))
  [ -z "$rest" ] || fail "MODE: $k: $rest"
  [ -n "${mode_fields[${k#RT_MODE_}]:-}" ] || fail "MODE: the probe's $k is no field of rt_pkg.sv's mode_t"
done <<< "$(probe_list mode)"
same "mode_t.scheme's type" trav_scheme_e "$(grep -E '^[[:space:]]*[a-z_]+[[:space:]]+scheme;' "$sv" | awk '{ print $1 }')"
same "mode_t.exec's type" exec_mode_e "$(grep -E '^[[:space:]]*[a-z_]+[[:space:]]+exec;' "$sv" | awk '{ print $1 }')"

# ---- the hit record's flags
flag() { probe_list flag | awk -v f="$1" '$1 == f { print $2 }'; }
same "HitFlagHit (RT_HIT_FLAGS(1, 0)'s bit)" "$(sv_param HitFlagHit)" "$(flag RT_HIT_FLAG_HIT)"
same "HitFlagStatus (RT_HIT_FLAGS(0, 1)'s bit)" "$(sv_param HitFlagStatus)" "$(flag RT_HIT_FLAG_STATUS)"
same "trav_status_e's width (RT_HIT_FLAGS_STATUS(~0)'s bits)" "$(sv_enum_bits trav_status_e)" \
  "$(flag RT_HIT_FLAG_STATUS_BITS)"
py_const() { sed -n "s/^$1 = \([0-9]*\)\( .*\)\{0,1\}$/\1/p" "$dump_py"; }
same "HitFlagHit (rt_hit_dump.py's HIT_FLAG_HIT)" "$(sv_param HitFlagHit)" "$(py_const HIT_FLAG_HIT)" rt_pkg.sv Python
same "HitFlagStatus (rt_hit_dump.py's HIT_FLAG_STATUS)" "$(sv_param HitFlagStatus)" "$(py_const HIT_FLAG_STATUS)" \
  rt_pkg.sv Python
same "trav_status_e's width (rt_hit_dump.py's HIT_FLAG_STATUS_BITS)" "$(sv_enum_bits trav_status_e)" \
  "$(py_const HIT_FLAG_STATUS_BITS)" rt_pkg.sv Python
checks=$((checks + 1))
[ -z "$(sed -n 's/^#define \(RT_HIT_FLAG_[A-Z0-9_]*\) .*/\1/p' "$regs_h" | grep -Ev '^RT_HIT_FLAG_(HIT|STATUS|STATUS_BITS)$')" ] ||
  fail "hit flags: rt_regs.h has RT_HIT_FLAG_* constants rt_pkg.sv has no HitFlag* for"

# ---- the per-ray counters: trav_ctr_t (MSB first) is rt_trav_counters (first field first)
ctr_sv=$(sv_struct trav_ctr_t | tac)
ctr_c=$(probe_list counter | sort -n -k1)
[ -n "$ctr_sv" ] || fail "counters: no typedef struct packed trav_ctr_t in rt_pkg.sv"
[ -n "$ctr_c" ] || fail "counters: the probe printed no rt_trav_counters field"
i=0
while read -r field bits; do
  [ -n "$field" ] || continue
  i=$((i + 1))
  same "trav_ctr_t.$field's width" 32 "$bits" "a counter register" trav_ctr_t
  same "counter $i (trav_ctr_t bits $((32 * i - 1)):$((32 * i - 32)), rt_trav_counters)" "$field $bits" \
    "$(echo "$ctr_c" | awk -v i=$((i - 1)) '$1 == i { print $2, $3 }')"
done <<< "$ctr_sv"
same "rt_trav_counters' counters" "$i" "$(echo "$ctr_c" | grep -c .)" trav_ctr_t rt_trav_counters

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
