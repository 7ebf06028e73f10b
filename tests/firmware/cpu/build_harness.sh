#!/usr/bin/env bash
# Builds the CPU calibration's two programs into build/rv32-cpu/:
#   cpu_harness.elf  the firmware (renderer, BVH builder, launch helper) and
#                    the C model for rv32imf, with the harness's HAL
#                    (cpu_harness.c), as a static Linux-user program;
#   qemu_icount.so   the QEMU TCG plugin that counts its instructions;
#   icount_selftest.elf  a program whose counts are known (the plugin's test).
# The firmware's flags are tests/check_rv32.sh's (suite firmware-rv32imf).
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=build/rv32-cpu
mkdir -p "$out"
make -s --no-print-directory build/gen/rt_pkg_codes.h   # the codes of rt_pkg.sv, written at build time
here=tests/firmware/cpu
cflags=(--specs=picolibc.specs -std=c11 -O2 -Wall -Wextra -Werror -ffp-contract=off
        -march=rv32imf -mabi=ilp32f -ffreestanding -fno-math-errno
        -Irtl_model/cmodel -Ibuild/gen -Ifirmware/bvh -Ifirmware/hal -Ifirmware/render -I$here)
objs=()
for f in rtl_model/cmodel/rt_fp.c rtl_model/cmodel/rt_isect.c rtl_model/cmodel/rt_trav.c \
         firmware/bvh/rt_bvh_build.c firmware/hal/rt_launch.c firmware/render/rt_render.c \
         firmware/render/rt_sample.c firmware/render/rt_light.c firmware/render/rt_bsdf.c \
         $here/cpu_harness.c; do
  obj=$out/$(basename "$f" .c).o
  if [ ! -f "$obj" ] || [ "$f" -nt "$obj" ] || [ -n "$(find firmware rtl_model/cmodel build/gen $here -name '*.h' -newer "$obj")" ]; then
    riscv64-unknown-elf-gcc "${cflags[@]}" -c "$f" -o "$obj"
  fi
  objs+=("$obj")
done
# Linked without picolibc's start-up and linker script (a bare-metal memory
# map): the default ELF layout Linux loads, picolibc's libc.a and libm.a.
libdir=$(riscv64-unknown-elf-gcc --specs=picolibc.specs -march=rv32imf -mabi=ilp32f -### -x c /dev/null \
         -o /dev/null 2>&1 | tr ' ' '\n' | sed -n 's/^-L//p' | head -n 1)
riscv64-unknown-elf-gcc -march=rv32imf -mabi=ilp32f -static -nostdlib -Wl,--no-relax "${objs[@]}" \
  -L"$libdir" -lc -lm -lgcc -o "$out/cpu_harness.elf"
riscv64-unknown-elf-gcc -march=rv32imf -mabi=ilp32f -nostdlib -static -Wl,--no-relax -I$here \
  $here/icount_selftest.S -o "$out/icount_selftest.elf"
if [ ! -f "$out/qemu_icount.so" ] || [ $here/qemu_icount.c -nt "$out/qemu_icount.so" ] ||
   [ $here/rt_icount.h -nt "$out/qemu_icount.so" ]; then
  gcc -std=c11 -O2 -Wall -Wextra -Werror -shared -fPIC -I$here $here/qemu_icount.c -o "$out/qemu_icount.so"
fi
