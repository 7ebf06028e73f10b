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
# throughput bound. Every figure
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
