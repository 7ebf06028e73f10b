#!/usr/bin/env bash
# Run test suites given as "name|command" and end with "N passed, N failed".
# A suite passes when its command exits 0; its output is shown as it runs.
set -u
passed=0
failed=0
failed_names=()
for spec in "$@"; do
  name=${spec%%|*}
  cmd=${spec#*|}
  echo "=== $name: $cmd"
  start=$(date +%s%N)
  if $cmd; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    failed_names+=("$name")
  fi
  ms=$((($(date +%s%N) - start) / 1000000))
  printf '=== %s: %d.%03d s\n' "$name" $((ms / 1000)) $((ms % 1000))
done
if [ "$failed" -gt 0 ]; then
  echo "failed suites: ${failed_names[*]}"
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
