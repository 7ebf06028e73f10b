#!/usr/bin/env bash
# make bench, execution schemes: the Cornell box with the bunny
# (scenes/cornell-bunny.json, 128 x 128, 2 spp) rendered by build/rtsim's
# golden engine under each execution scheme, packets with as many lanes per
# unit issue as rays per packet. For camera rays (bounce 0), the first
# diffuse bounce (bounce 1) and the shadow rays of NEE: simd efficiency
# (useful / issued lane slots), interior node fetches per ray and
# accelerator memory bytes per ray (uncached: every request); for the
# stencil the enabled fraction of its passes. Then the frame on the RTL
# engine under mimd and the stencil: cycles per ray and cycles over the
# throughput bound; then SIMD lockstep groups (simd:W) on the RTL engine:
# their efficiency by ray kind and cycles per ray. Every figure
# comes from the runs' stats.txt (docs/execution-schemes.md).
# BENCH_QUICK=1: a 16 x 16 frame at 1 spp.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${SCENE:-scenes/cornell-bunny.json}
frame=(--res 128x128 --spp 2)
if [ -n "${BENCH_QUICK:-}" ]; then frame=(--res 16x16 --spp 1); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
stat() { awk -v k="$2" '$1 == k { print $2 }' "$1/stats.txt"; }
schemes="mimd packet:4 packet:8 packet:16 stencil"
digest=""
for x in $schemes; do
  lanes=1
  case "$x" in packet:*) lanes=${x#packet:} ;; esac
  build/rtsim --scene "$scene" "${frame[@]}" --engine golden --exec "$x" \
    --set accel.box_lanes="$lanes" --set accel.tri_lanes="$lanes" --out "$tmp/$x" --quiet
  d=$(stat "$tmp/$x" image.digest)
  [ -z "$digest" ] && digest=$d
  if [ "$d" != "$digest" ]; then
    echo "bench_exec.sh: --exec $x rendered another image ($d, mimd $digest)" >&2
    exit 1
  fi
done
echo "Execution schemes, $scene, ${frame[1]}, ${frame[3]} spp, golden engine (the same image under each: digest $digest)"
printf '  %-10s %-7s %8s %10s %10s %9s\n' scheme rays simd_eff nodes/ray bytes/ray enabled
for x in $schemes; do
  o=$tmp/$x
  en=-
  [ "$x" = stencil ] && en=$(stat "$o" stencil.enabled_fraction)
  for k in camera diffuse shadow; do
    case $k in
      camera) p=pt.bounce.0 ;;
      diffuse) p=pt.bounce.1 ;;
      shadow) p=exec.shadow ;;
    esac
    printf '  %-10s %-7s %8.3f %10.2f %10.1f %9s\n' "$x" "$k" "$(stat "$o" $p.simd_efficiency)" \
      "$(stat "$o" $p.node_fetches_per_ray)" "$(stat "$o" $p.mem_bytes_per_ray)" "$en"
  done
done
for x in mimd packet:4 packet:8 packet:16 stencil; do
  build/rtsim --scene "$scene" "${frame[@]}" --engine rtl --exec "$x" --out "$tmp/rtl-$x" --quiet
  o=$tmp/rtl-$x
  if [ "$(stat "$o" image.digest)" != "$digest" ]; then
    echo "bench_exec.sh: --engine rtl --exec $x rendered another image" >&2
    exit 1
  fi
  printf '  %-7s on the RTL engine: %.1f cycles/ray, %s cycles over the throughput bound (%s)\n' "$x" \
    "$(awk -v c="$(stat "$o" sim.cycles)" -v r="$(stat "$o" rays.total)" 'BEGIN { print c / r }')" \
    "$(stat "$o" bound.achieved_over_bound)" \
    "box $(stat "$o" bound.box_cycles), triangle $(stat "$o" bound.tri_cycles), DRAM $(stat "$o" bound.dram_cycles) cycles"
done
# SIMD lockstep (Aila and Laine 2009; docs/execution-schemes.md, simd:W):
# the groups' useful lane-issues by ray kind (the same on both engines under
# group refill), and the cycles per ray on the RTL engine at equal units
# (the linked build: 16 slots, one box and one triangle unit)
echo "SIMD lockstep, $scene, ${frame[1]}, ${frame[3]} spp: lockstep efficiency (useful lane-issues), RTL cycles per ray"
printf '  %-26s %7s %8s %7s %7s %11s %8s\n' scheme camera bounce1 shadow all cycles/ray x_bound
for x in mimd simd:8 simd:8:if-if simd:8+persistent simd:8:if-if+persistent simd:16 simd:16:if-if+persistent; do
  o=$tmp/lock-$x
  build/rtsim --scene "$scene" "${frame[@]}" --engine rtl --exec "$x" --out "$o" --quiet
  if [ "$(stat "$o" image.digest)" != "$digest" ]; then
    echo "bench_exec.sh: --engine rtl --exec $x rendered another image" >&2
    exit 1
  fi
  eff() { local v; v=$(stat "$o" "$1"); [ -n "$v" ] && printf '%.3f' "$v" || printf '%s' -; }
  printf '  %-26s %7s %8s %7s %7s %11.1f %8s\n' "$x" "$(eff pt.bounce.0.lockstep_efficiency)" \
    "$(eff pt.bounce.1.lockstep_efficiency)" "$(eff lockstep.shadow.efficiency)" "$(eff lockstep.efficiency)" \
    "$(awk -v c="$(stat "$o" sim.cycles)" -v r="$(stat "$o" rays.total)" 'BEGIN { print c / r }')" \
    "$(stat "$o" bound.achieved_over_bound)"
done
