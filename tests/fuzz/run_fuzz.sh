#!/usr/bin/env bash
# make fuzz: builds the scene-loader fuzz target (tests/fuzz/fuzz_scene.cpp)
# with clang's libFuzzer, ASan and UBSan into build/fuzz/, seeds it with the
# shipped scenes (scenes/*.json; cornell-bunny.json with meshes/bunny.ply
# appended as its mesh) and the regression corpus (tests/fuzz/corpus/), runs
# it for FUZZ_SECONDS (default 60) and copies every input that crashed, hung
# (over 20 s) or ran out of memory into tests/fuzz/corpus/.
set -u
cd "$(dirname "$0")/../.."
SECONDS_TO_RUN=${FUZZ_SECONDS:-60}
OUT=build/fuzz
mkdir -p "$OUT/seeds" "$OUT/work" "$OUT/artifacts"
CLANGXX=${CLANGXX:-clang++}
command -v "$CLANGXX" > /dev/null || { echo "fuzz: $CLANGXX not found (make deps installs clang)"; exit 1; }

src="tests/fuzz/fuzz_scene.cpp $(ls sim/scene/*.cpp sim/io/*.cpp)"
if [ ! -x "$OUT/fuzz_scene" ] || [ -n "$(find $src sim/scene/*.h sim/io/*.h -newer "$OUT/fuzz_scene" 2>/dev/null)" ]; then
  echo "fuzz: building $OUT/fuzz_scene"
  # shellcheck disable=SC2086
  "$CLANGXX" -std=c++17 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1 \
    -Isim/scene -Isim/io $src -lcjson -lassimp -o "$OUT/fuzz_scene" || exit 1
fi

# Seeds: a scene's mesh, if any, follows it after the line "#mesh#" as
# mesh.ply (fuzz_scene.cpp).
for f in scenes/*.json; do
  base=$(basename "$f" .json)
  if grep -q '"meshes/bunny.ply"' "$f"; then
    { sed 's|"meshes/bunny.ply"|"mesh.ply"|' "$f"; printf '\n#mesh#\n'; cat scenes/meshes/bunny.ply; } > "$OUT/seeds/$base"
  else
    cp "$f" "$OUT/seeds/$base"
  fi
done

before=$(ls "$OUT/artifacts" | wc -l)
echo "fuzz: running for $SECONDS_TO_RUN s (corpus $OUT/work, seeds $OUT/seeds and tests/fuzz/corpus)"
ASAN_OPTIONS=detect_leaks=1 "$OUT/fuzz_scene" -max_total_time="$SECONDS_TO_RUN" -timeout=20 -rss_limit_mb=4096 \
  -max_len=200000 -artifact_prefix="$OUT/artifacts/" -print_final_stats=1 \
  "$OUT/work" "$OUT/seeds" tests/fuzz/corpus 2>&1 | tail -n 40
rc=${PIPESTATUS[0]}
found=0
for a in "$OUT"/artifacts/*; do
  [ -f "$a" ] || continue
  name=$(basename "$a")
  if [ ! -f "tests/fuzz/corpus/$name" ]; then
    cp "$a" "tests/fuzz/corpus/$name"
    echo "fuzz: new finding tests/fuzz/corpus/$name ($(wc -c < "$a") bytes)"
    found=$((found + 1))
  fi
done
echo "fuzz: fuzzer exit $rc; $found new inputs copied into tests/fuzz/corpus/ ($before artifacts before this run)"
[ "$rc" -eq 0 ]
