#!/usr/bin/env bash
# report.html of an rtsim run (docs/platform.md, "report.html"): it embeds
# everything it shows (no reference to a file or a host), holds the plots
# gnuplot drew as inline SVG, the configuration that differs from the
# defaults and the heatmaps; timeline.csv adds up to the run's totals and
# sampling changes no cycle; headless Chromium loads it with no console
# message and its screenshot is not blank (a page with a planted script
# error shows the console check can fail); without gnuplot the run still
# succeeds, with one warning line and a page without plots; likewise with a
# gnuplot that fails.
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=build/rtsim
export SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1
suite=report
. tests/sim/check_lib.sh
for tool in gnuplot chromium oiiotool; do
  command -v $tool > /dev/null || { echo "FAIL report: $tool is missing (make deps)"; exit 1; }
done

# An RTL run with two parameters off their defaults; render.nee=false also
# switches render.mis off in effect.
"$bin" --scene scenes/cornell.json --res 32x32 --spp 2 --engine rtl --traversal restart-trail \
  --set render.nee=false --out "$tmp/r" --quiet > "$tmp/r.log" 2>&1
rc=$?
page=$tmp/r/report.html
ok '[ $rc = 0 ] && [ -s $page ] && [ ! -s $tmp/r.log ]' "the run failed or printed something: $(head -3 $tmp/r.log)"
ok '[ "$(grep -o "<img [^>]*src=\"data:image/png;base64," $page | wc -l)" = 4 ]' \
   "want the image and three heatmaps embedded as PNG data: $(grep -o '<img' $page | wc -l) images"
# 8 plots: per bounce, live paths, per ray kind, three histograms (nodes,
# triangle tests, cycles), unit cycles, the timeline
ok '[ "$(grep -c "^<figure><svg" $page)" = 8 ] && [ "$(grep -c "</svg>" $page)" = 8 ]' \
   "want 8 inline SVG plots, found $(grep -c '<svg' $page)"
# SIMD lockstep adds the plot of its lane-issues by step kind, useful or idle
"$bin" --scene scenes/cornell.json --res 16x16 --spp 1 --engine golden --exec simd:8 --out "$tmp/simd" --quiet \
  > "$tmp/simd.log" 2>&1
simd_rc=$?
ok '[ $simd_rc = 0 ] && grep -q "<text>SIMD lockstep: lane-issues of each step kind" $tmp/simd/report.html &&
    ! grep -q "SIMD lockstep" $page' \
   "simd:8: want the lockstep plot in its report.html (and none under mimd): $(head -3 $tmp/simd.log)"
# Each plot's ids are its own (gnuplot gives every file the same ones), and
# every reference inside a plot names an id of the page.
ids=$(grep -o " id=['\"][^'\"]*" $page | cut -c6-)
refs=$(grep -o "href=['\"]#[^'\"]*\|url(#[^)]*" $page | sed "s/^href=.#//; s/^url(#//" | sort -u)
ok '[ -n "$ids" ] && [ -z "$(echo "$ids" | sort | uniq -d)" ] && [ -n "$refs" ] &&
    [ -z "$(comm -23 <(echo "$refs") <(echo "$ids" | sort -u))" ]' \
   "duplicate or dangling ids: $(echo "$ids" | sort | uniq -d | head -2) $(comm -23 <(echo "$refs") <(echo "$ids" | sort -u) | head -2)"
# The timeline (report.sample_cycles, default 1000): its intervals add up to
# the run's cycles, DRAM bytes, cache hits and unit issues; sampled every 7
# cycles, the same totals and the same cycle count (sampling reads the
# counters between clock edges and changes nothing).
sums() { awk -F, 'NR > 1 { n++; for (k = 2; k <= 7; k++) s[k] += $k }
                  END { printf "%d %d %d %d %d %d", n, s[2], s[3], s[5], s[6], s[7] }' "$1/timeline.csv"; }
want() { echo "$(stat $1 sim.cycles) $(stat $1 mem.dram_bytes) $(stat $1 mem.cache_hits) $(stat $1 exec.box_issues) $(stat $1 exec.tri_issues)"; }
"$bin" --scene scenes/cornell.json --res 32x32 --spp 2 --engine rtl --traversal restart-trail \
  --set render.nee=false --set report.sample_cycles=7 --out "$tmp/r7" --quiet > "$tmp/r7.log" 2>&1
ok 'n=$(stat $tmp/r sim.cycles); [ "$(sums $tmp/r)" = "$(( (n + 999) / 1000 )) $(want $tmp/r)" ] &&
    [ "$(sums $tmp/r7)" = "$(( (n + 6) / 7 )) $(want $tmp/r)" ] && [ "$(stat $tmp/r7 sim.cycles)" = "$n" ]' \
   "timeline.csv: sums $(sums $tmp/r) (every 7: $(sums $tmp/r7)), want the intervals and $(want $tmp/r)"
ok 'grep -q "accel.traversal</td><td>restart-trail</td><td>short-stack</td><td>--traversal" $page &&
    grep -q "render.nee</td><td>false</td><td>true</td><td>--set" $page &&
    grep -q "render.mis</td><td>true (in effect: false, because render.nee=false)" $page &&
    [ "$(grep -c "^<tr><td>[a-z_]*\.[a-z_.]*</td><td>" $page)" = 4 ]' \
   "the configuration table should list accel.traversal, render.nee, render.mis and render.res, nothing else"
ok 'grep -q "<td>$(stat $tmp/r rays.total)</td>" $page || grep -q ">$(stat $tmp/r rays.total)</td><td>rays.total" $page' \
   "the figures table does not show rays.total $(stat $tmp/r rays.total)"

# Headless Chromium: no console message (the page has no script, so any is
# an error: a failed load, a parse error), a screenshot that is not blank.
page_ok "$page" report.html
sed 's|</body>|<script>no_such_function();</script></body>|' "$page" > "$tmp/planted.html"
shot "$tmp/planted.html" "$tmp/planted.png" "$tmp/planted.log"
ok 'grep -q "Uncaught ReferenceError" $tmp/planted.log' "the console check misses a planted script error"

# Without gnuplot: exit 0, one warning line, the page without plots.
PATH=/nonexistent "$PWD/$bin" --scene scenes/cornell.json --res 16x16 --spp 1 --engine golden \
  --out "$tmp/nogp" --quiet > "$tmp/nogp.out" 2> "$tmp/nogp.err"
rc=$?
ok '[ $rc = 0 ] && [ "$(wc -l < $tmp/nogp.err)" = 1 ] &&
    grep -q "^rtsim: warning: report.html has no plots: gnuplot not found" $tmp/nogp.err &&
    ! grep -q "<svg" $tmp/nogp/report.html && grep -q "No plots: gnuplot not found" $tmp/nogp/report.html &&
    [ -s $tmp/nogp/image.png ]' \
   "without gnuplot: want exit 0, one warning line, a page without plots (rc $rc: $(head -2 $tmp/nogp.err))"
# A gnuplot that fails: the same, with gnuplot's failure in the line.
mkdir -p "$tmp/fakebin"
printf '#!/bin/sh\necho "broken" >&2\nexit 3\n' > "$tmp/fakebin/gnuplot"
chmod +x "$tmp/fakebin/gnuplot"
PATH="$tmp/fakebin:$PATH" "$bin" --scene scenes/cornell.json --res 16x16 --spp 1 --engine golden \
  --out "$tmp/badgp" --quiet > /dev/null 2> "$tmp/badgp.err"
rc=$?
ok '[ $rc = 0 ] && [ "$(cat $tmp/badgp.err)" = "rtsim: warning: report.html has no plots: gnuplot failed: broken" ] &&
    ! grep -q "<svg" $tmp/badgp/report.html' \
   "a failing gnuplot: want exit 0 and one warning line (rc $rc: $(head -2 $tmp/badgp.err))"
# The golden engine is untimed: no cycles heatmap or histogram, no
# unit-cycles plot or timeline; the other five plots.
"$bin" --scene scenes/cornell.json --engine golden --out "$tmp/g" --quiet > "$tmp/g.log" 2>&1
ok '[ $? = 0 ] && [ "$(grep -c "^<figure><svg" $tmp/g/report.html)" = 5 ] && [ ! -e $tmp/g/timeline.csv ] &&
    [ "$(grep -o "<img " $tmp/g/report.html | wc -l)" = 3 ] &&
    grep -q "Every parameter has its default value" $tmp/g/report.html' \
   "golden engine: want 5 plots and no parameter off its default: $(head -2 $tmp/g.log)"

echo "report: $checks checks, $failures failed"
[ "$failures" = 0 ]
