#!/usr/bin/env bash
# The firmware (BVH builder, launch helper, renderer) and the C model it may
# link must build freestanding for the rv32imf control CPU. Compile each file,
# link them into one relocatable object and check that it needs nothing
# beyond libgcc's helpers (__udivdi3 and friends), the four functions GCC
# requires of any freestanding environment (memcpy, memmove, memset, memcmp),
# the HAL (rt_hal_*, provided by the platform) and the <math.h> functions the
# path tracer calls (sqrtf is an instruction; the libm ones are listed in
# LIBM_ALLOWED and must resolve against picolibc's libm for rv32imf).
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/rv32
mkdir -p "$out"
make -s --no-print-directory build/gen/rt_pkg_codes.h   # the codes of rt_pkg.sv, written at build time
objs=()
for f in rtl_model/cmodel/rt_fp.c rtl_model/cmodel/rt_isect.c rtl_model/cmodel/rt_trav.c \
         firmware/bvh/rt_bvh_build.c firmware/hal/rt_launch.c firmware/render/rt_render.c \
         firmware/render/rt_sample.c firmware/render/rt_light.c firmware/render/rt_bsdf.c; do
  obj=$out/$(basename "$f" .c).o
  riscv64-unknown-elf-gcc --specs=picolibc.specs -std=c11 -O2 -Wall -Wextra -Werror -ffp-contract=off \
    -march=rv32imf -mabi=ilp32f -ffreestanding -fno-math-errno \
    -Irtl_model/cmodel -Ibuild/gen -Ifirmware/bvh -Ifirmware/hal -Ifirmware/render \
    -c "$f" -o "$obj"
  objs+=("$obj")
done
riscv64-unknown-elf-ld -r -m elf32lriscv "${objs[@]}" -o "$out/rtsim_fw_core.o"
LIBM_ALLOWED="cosf sinf powf"
extern=$(riscv64-unknown-elf-nm -u "$out/rtsim_fw_core.o" | awk '{print $2}' | grep -v '^__' |
         grep -v '^rt_hal_' | grep -v -x -e memcpy -e memmove -e memset -e memcmp || true)
libm_used=()
other=()
for sym in $extern; do
  if [[ " $LIBM_ALLOWED " == *" $sym "* ]]; then libm_used+=("$sym"); else other+=("$sym"); fi
done
if [ ${#other[@]} -gt 0 ]; then
  echo "FAIL rv32imf: the firmware and C model need" "${other[@]}"
  exit 1
fi
# Link the libm functions in from picolibc for rv32imf: each must then be
# defined. picolibc keeps them in libc.a (its libm.a is an empty archive, so
# -lm links as usual), hence both.
# (the picolibc spec puts the multilib's library directory first on the link line)
libdir=$(riscv64-unknown-elf-gcc --specs=picolibc.specs -march=rv32imf -mabi=ilp32f -### -x c /dev/null \
         -o /dev/null 2>&1 | tr ' ' '\n' | sed -n 's/^-L//p' | head -n 1)
libm=$libdir/libm.a
if [ ! -f "$libm" ]; then
  echo "FAIL rv32imf: picolibc's libm.a for rv32imf/ilp32f not found (looked for '$libm')"
  exit 1
fi
riscv64-unknown-elf-ld -r -m elf32lriscv "$out/rtsim_fw_core.o" "$libm" "$libdir/libc.a" -o "$out/rtsim_fw_libm.o"
for sym in "${libm_used[@]}"; do
  if ! riscv64-unknown-elf-nm --defined-only "$out/rtsim_fw_libm.o" | awk '{print $3}' | grep -q -x "$sym"; then
    echo "FAIL rv32imf: $sym does not resolve against picolibc in $libdir"
    exit 1
  fi
done
echo "firmware-rv32imf: ${#objs[@]} files built and linked for rv32imf, no external symbols but the HAL" \
     "and libm's ${libm_used[*]:-(none)} (resolved in picolibc) -> PASS"
