# cpu_lib.sh - the CPU calibration's steps, sourced by calibrate_cpu.sh and
# check_cpu_calibration.sh (docs/timing.md, "The control CPU").
#
#   cpu_measure DIR NAME SCENE RTSIM_ARGS...
#       rtsim (golden engine) writes the frame's scene block and stats to
#       DIR/NAME/; the rv32imf harness renders the same block under
#       qemu-riscv32 with the counting plugin: DIR/NAME.icount, one line per
#       kernel call, "kernel items inner instructions".
#   cpu_fit ICOUNT...
#       least squares per kernel over every call (the BVH build's calls
#       weighted by 1 / instructions, the others alike): instructions = fixed +
#       per_item * items + per_inner * inner + per_nlogn * items * log2(items)
#       (per_nlogn for the BVH build only, which has no fixed term: its
#       fit over 12 to 71,686 triangles would make it negative; per_inner
#       where the kernel has inner items); prints "kernel fixed per_item per_inner per_nlogn".
#   cpu_predict TABLE ICOUNT
#       per kernel: "kernel calls items inner measured predicted", predicted
#       from TABLE (cpu_fit's lines or the header's rows) call by call,
#       each call's prediction rounded as the platform rounds it.
CPU_BUILD=build/rv32-cpu
CPU_MEM_BYTES=33554432   # device memory of the measured frames (the harness holds 48 MiB)

cpu_measure() {
  local dir=$1 name=$2 scene=$3
  shift 3
  build/rtsim --scene "$scene" --engine golden --set platform.device_memory_bytes=$CPU_MEM_BYTES \
    --write-scene-block "$dir/$name.blk" --out "$dir/$name" -q "$@" || return 1
  qemu-riscv32 -plugin "$CPU_BUILD/qemu_icount.so,out=$dir/$name.icount" \
    "$CPU_BUILD/cpu_harness.elf" "$dir/$name.blk" > "$dir/$name.harness" || return 1
}

# The kernels' names in rt_cpu_kernel order, from rt_hal.h's list.
cpu_kernel_names() {
  sed -n 's/^ *X(RT_CPU_[A-Z_]*, \([a-z_]*\),.*/\1/p' firmware/hal/rt_hal.h
}

cpu_fit() {
  cat "$@" | awk '
    function solve(k, m,    i, j, r, p, f, t) {   # Gaussian elimination on A[k] x = b[k], m unknowns
      for (i = 0; i < m; i++) { for (j = 0; j < m; j++) M[i, j] = A[k, i, j]; v[i] = B[k, i] }
      for (i = 0; i < m; i++) {
        p = i
        for (r = i + 1; r < m; r++) if ((M[r, i] < 0 ? -M[r, i] : M[r, i]) > (M[p, i] < 0 ? -M[p, i] : M[p, i])) p = r
        for (j = 0; j < m; j++) { t = M[i, j]; M[i, j] = M[p, j]; M[p, j] = t }
        t = v[i]; v[i] = v[p]; v[p] = t
        if (M[i, i] == 0) return 0
        for (r = i + 1; r < m; r++) {
          f = M[r, i] / M[i, i]
          for (j = i; j < m; j++) M[r, j] -= f * M[i, j]
          v[r] -= f * v[i]
        }
      }
      for (i = m - 1; i >= 0; i--) {
        t = v[i]
        for (j = i + 1; j < m; j++) t -= M[i, j] * x[j]
        x[i] = t / M[i, i]
      }
      return 1
    }
    {
      k = $1; n = $2 + 0; q = $3 + 0; y = $4 + 0
      c[0] = 1; c[1] = n; c[2] = q; c[3] = n > 1 ? n * log(n) / log(2) : 0
      # the BVH build, once per frame from 12 to 71,686 triangles: its
      # relative and absolute errors balanced (each call weighted by 1 / y)
      w = k == 0 && y > 0 ? 1 / y : 1
      if (!(k in seen)) { seen[k] = 1; first_n[k] = n; first_q[k] = q }
      if (n != first_n[k]) vary_n[k] = 1
      if (q != first_q[k]) vary_q[k] = 1
      if (q != 0) has_q[k] = 1
      for (i = 0; i < 4; i++) { for (j = 0; j < 4; j++) G[k, i, j] += w * c[i] * c[j]; H[k, i] += w * c[i] * y }
      if (k + 0 > kmax) kmax = k + 0
    }
    END {
      for (k = 0; k <= kmax; k++) {
        out[0] = out[1] = out[2] = out[3] = 0
        if (k in seen) {
          # the terms this kernel'"'"'s calls can tell apart
          m = 0
          if (vary_n[k] && k != 0) use[m++] = 0   # the BVH build: n and n log2 n alone
          use[m++] = 1
          if (has_q[k] && vary_q[k]) use[m++] = 2
          if (k == 0 && vary_n[k]) use[m++] = 3
          for (i = 0; i < m; i++) { for (j = 0; j < m; j++) A[k, i, j] = G[k, use[i], use[j]]; B[k, i] = H[k, use[i]] }
          if (!solve(k, m)) { print "cpu_fit: kernel " k ": singular system" > "/dev/stderr"; exit 1 }
          for (i = 0; i < m; i++) out[use[i]] = x[i]
        }
        printf "%d %.4f %.6f %.6f %.6f\n", k, out[0], out[1], out[2], out[3]
      }
    }'
}

cpu_predict() {
  awk 'NR == FNR { if ($1 ~ /^[0-9]+$/) { f[$1] = $2; a[$1] = $3; b[$1] = $4; l[$1] = $5 } next }
       {
         k = $1; n = $2 + 0; q = $3 + 0
         p = f[k] + a[k] * n + b[k] * q + (n > 1 ? l[k] * n * log(n) / log(2) : 0)
         p = p < 0 ? 0 : int(p + 0.5)
         calls[k]++; items[k] += n; inner[k] += q; meas[k] += $4; pred[k] += p
       }
       END { for (k in calls) print k, calls[k], items[k], inner[k], meas[k], pred[k] }' "$1" "$2" | sort -n
}

# The calibration frames: the Cornell box at three sizes, the stencil,
# many lights (with learned occlusion), the furnace's six lights, and the
# BVH builds of 12 to 71,686 triangles.
cpu_calibration_runs() {
  echo "cornell16|scenes/cornell.json|--res 16x16 --spp 2"
  echo "cornell24|scenes/cornell.json|--res 24x24 --spp 1"
  echo "cornell8|scenes/cornell.json|--res 8x8 --spp 4"
  echo "stencil16|scenes/cornell.json|--res 16x16 --spp 1 --set render.wavefront=stencil"
  echo "many12|scenes/many-lights.json|--res 12x12 --spp 1"
  echo "learned16|scenes/many-lights.json|--res 16x16 --spp 2 --set render.learned_occlusion=true --set render.occlusion_tile=4"
  echo "furnace12|scenes/furnace.json|--res 12x12 --spp 1"
  echo "glass8|scenes/glass.json|--res 8x8 --spp 1"
  echo "glossy4|scenes/glossy.json|--res 4x4 --spp 1"
}
