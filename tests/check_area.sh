#!/usr/bin/env bash
# Suite area: a short `make area` (tests/area.sh; docs/datapath.md). The
# compare unit, and the traversal core with one slot and its box, triangle
# and set-up units as black boxes (they alone take minutes), synthesize
# with yosys to cell and flip-flop counts above zero, the core's hierarchy
# holds its slot and the three boxes, the logs hold no error and none of
# the warnings of a misread; a planted misread (a struct declared in a
# block, which yosys 0.23 turns into undriven wires) and an unknown unit
# fail with one line.
set -uo pipefail
cd "$(dirname "$0")/.."
suite=area
. tests/sim/check_lib.sh
core=rt_trav_core:NumSlots=1
boxes="rt_box_unit rt_tri_unit rt_ray_setup"
rm -f build/area/rt_fp_cmp.* build/area/rt_trav_core_NumSlots-1.*   # no figures of an earlier run
make --no-print-directory area AREA_UNITS="rt_fp_cmp $core" AREA_BLACKBOX="$boxes" > "$tmp/area.out" 2>&1
rc=$?
ok '[ $rc = 0 ]' "make area failed: $(tail -n 3 "$tmp/area.out")"
cat "$tmp/area.out"
row() { awk -v u="$1" -v c="$2" '$1 == u { print $c }' "$tmp/area.out"; }
for u in rt_fp_cmp "$core"; do
  ok '[ "$(row "$u" 2)" -gt 0 ] 2> /dev/null' "$u: cells '$(row "$u" 2)', expected a count above 0"
  ok '[ "$(row "$u" 3)" -gt 0 ] 2> /dev/null' "$u: flip-flops '$(row "$u" 3)', expected a count above 0"
done
ok '[ "$(row "$core" 2)" -gt "$(row rt_fp_cmp 2)" ] 2> /dev/null' \
  "the core's $(row "$core" 2) cells are not more than the compare unit's $(row rt_fp_cmp 2)"
stat=build/area/rt_trav_core_NumSlots-1.stat
hier=$(sed -n '/=== design hierarchy ===/,$p' "$stat" 2> /dev/null)
ok 'echo "$hier" | grep -q "rt_trav_slot.* 1$"' "$stat: no rt_trav_slot in the core's hierarchy"
for b in $boxes; do
  ok 'echo "$hier" | grep -Eq "^ +$b +1$"' "$stat: $b is not one black-box cell"
done
for log in build/area/rt_fp_cmp.log build/area/rt_trav_core_NumSlots-1.log; do
  ok '[ -s "$log" ] && ! grep -Eq "ERROR|is implicitly declared|is used but has no driver|out of bounds on signal" "$log"' \
    "$log: missing, or $(grep -E -m 1 'ERROR|implicitly declared|no driver|out of bounds' "$log")"
done

# a misread fails, with one line naming the unit
cat > "$tmp/misread.sv" <<'EOF'
package misread_pkg;
  typedef struct packed { logic [3:0] a; logic [3:0] b; } pair_t;
endpackage
module misread (input logic clk_i, input logic [7:0] d_i, output logic [7:0] q_o);
  always_ff @(posedge clk_i) begin
    if (d_i[0]) begin
      misread_pkg::pair_t p;
      p = d_i;
      q_o <= {p.a, p.b};
    end
  end
endmodule
EOF
echo "$tmp/misread.sv" > "$tmp/misread.f"
AREA_FILES=$tmp/misread.f tests/area.sh misread > /dev/null 2> "$tmp/misread.err"
rc=$?
ok '[ $rc = 1 ]' "a block's struct: area.sh did not fail"
ok '[ "$(wc -l < "$tmp/misread.err")" = 1 ] && grep -q "^area: yosys misread misread: .*implicitly declared" "$tmp/misread.err"' \
  "a block's struct: message $(cat "$tmp/misread.err")"
tests/area.sh rt_no_such_unit > /dev/null 2> "$tmp/nounit.err"
rc=$?
ok '[ $rc = 1 ]' "an unknown unit: area.sh did not fail"
ok '[ "$(wc -l < "$tmp/nounit.err")" = 1 ] && grep -q "^area: yosys failed on rt_no_such_unit: ERROR: Module .rt_no_such_unit. not found" "$tmp/nounit.err"' \
  "an unknown unit: message $(cat "$tmp/nounit.err")"

if [ "$checks" -eq 0 ]; then echo "FAIL area: no checks ran"; exit 1; fi
if [ "$failures" -ne 0 ]; then echo "area: $failures of $checks checks failed -> FAIL"; exit 1; fi
echo "area: $checks checks -> PASS"
