#!/usr/bin/env bash
# Suite sanitizers: builds the C-model, BVH-builder and path-tracer tests and
# the scene-loader, CLI and image tests with AddressSanitizer and
# UndefinedBehaviorSanitizer into build/asan/ (never the normal outputs), runs
# them (the ones that take a size with a smaller one), then feeds every file of
# the fuzz regression corpus (tests/fuzz/corpus/) to the scene-loader fuzz
# target through a plain main() (tests/fuzz/fuzz_main.cpp). It passes when
# every program exits 0 and no sanitizer reports anything (any report aborts
# the program: -fno-sanitize-recover=all).
set -u
cd "$(dirname "$0")/.."
OUT=build/asan
mkdir -p "$OUT"
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
# ASan reports go to files: the mesh reader's child process discards its
# stderr, and a report there must fail the suite too. (gcc's UBSan ignores
# log_path and writes to stderr: in the child it is lost, and only the
# child's exit shows, as the loader's error.)
REPORTS="$OUT/reports"
rm -rf "$REPORTS"
mkdir -p "$REPORTS"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:log_path=$PWD/$REPORTS/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$PWD/$REPORTS/ubsan"

# The programs (Makefile target asan-build: objects in build/asan/obj/).
if ! make --no-print-directory -j"$JOBS" asan-build > "$OUT/build.log" 2>&1; then
  echo "sanitizers: building failed:"
  tail -n 40 "$OUT/build.log"
  exit 1
fi
echo "sanitizers: built with -fsanitize=address,undefined -fno-sanitize-recover=all -g -O1 into $OUT/"

# Reduced sizes: test_isect's ray count, test_trav's ray scale.
runs=(
  "test_isect|$OUT/test_isect 20000"
  "test_bvh_build|$OUT/test_bvh_build"
  "test_trav|$OUT/test_trav 0.1"
  "test_exec|$OUT/test_exec"
  "test_pt_math|$OUT/test_pt_math"
  "test_cli|$OUT/test_cli sim/configs/presets.json"
  "test_scene|$OUT/test_scene"
  "test_image|$OUT/test_image"
  "fuzz_corpus|$OUT/fuzz_corpus tests/fuzz/corpus"
)

fail=0
checks=0
for r in "${runs[@]}"; do
  name=${r%%|*}
  cmd=${r#*|}
  log="$OUT/$name.log"
  start=$(date +%s%N)
  $cmd > "$log" 2>&1
  rc=$?
  ms=$((($(date +%s%N) - start) / 1000000))
  # Its report files (its own and its mesh-reader children's). An
  # out-of-memory report is a mesh reader hitting the memory limit the loader
  # gives it (RLIMIT_AS), which the loader turns into an error as designed;
  # any other report fails the program even if it exited 0.
  mkdir -p "$REPORTS/$name"
  find "$REPORTS" -maxdepth 1 -type f -exec mv {} "$REPORTS/$name/" \;
  bad=""
  for f in "$REPORTS/$name"/*; do
    [ -f "$f" ] || continue
    if ! grep -qE 'AddressSanitizer: (out of memory|requested allocation size|allocation-size-too-big)|AddressSanitizer failed to allocate|allocator is out of memory' "$f"; then
      bad="$bad $f"
    fi
  done
  if [ "$rc" -ne 0 ] || [ -n "$bad" ] || grep -qE 'ERROR: (Address|Leak)Sanitizer|runtime error:|SUMMARY: UndefinedBehaviorSanitizer' "$log"; then
    for f in $bad; do echo "sanitizers: report $f:"; head -n 40 "$f"; done
    echo "sanitizers: $name FAILED (exit $rc) under the sanitizers; its output:"
    tail -n 60 "$log"
    fail=1
  else
    last=$(grep -v '^\s*$' "$log" | tail -n 1)
    printf 'sanitizers: %-14s clean, %d.%03d s: %s\n' "$name" $((ms / 1000)) $((ms % 1000)) "$last"
    checks=$((checks + 1))
  fi
done
if [ "$fail" -ne 0 ]; then
  echo "sanitizers: FAILED"
  exit 1
fi
[ "$checks" -eq "${#runs[@]}" ] || { echo "sanitizers: only $checks of ${#runs[@]} programs ran"; exit 1; }
echo "sanitizers: all ${#runs[@]} programs passed with no sanitizer report"
