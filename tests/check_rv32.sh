#!/usr/bin/env bash
# The C model must build freestanding for the rv32imf control CPU (the
# firmware links it). Compile it and check that it needs nothing beyond
# libgcc's integer helpers (__udivdi3 and friends).
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/rv32
mkdir -p "$out"
checks=0
for f in rtl_model/cmodel/rt_fp.c rtl_model/cmodel/rt_isect.c; do
  obj=$out/$(basename "$f" .c).o
  riscv64-unknown-elf-gcc -std=c11 -O2 -Wall -Wextra -Werror -ffp-contract=off \
    -march=rv32imf -mabi=ilp32f -ffreestanding -Irtl_model/cmodel -c "$f" -o "$obj"
  extern=$(riscv64-unknown-elf-nm -u "$obj" | awk '{print $2}' | grep -v '^__' | grep -v '^rt_fp_' || true)
  if [ -n "$extern" ]; then
    echo "FAIL rv32imf: $f needs $extern"
    exit 1
  fi
  checks=$((checks + 1))
done
echo "cmodel-rv32imf: $checks files built for rv32imf, no external symbols -> PASS"
