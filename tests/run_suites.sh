#!/usr/bin/env bash
# Run test suites given as "name|command" and end with "N passed, N failed".
# A suite passes when its command exits 0. Up to SUITE_JOBS suites run at
# once (default: the cores; the suites are single-threaded and none depends
# on another's files or timing); each suite's output is printed whole when it
# ends, between its "=== name: command" line and its time.
set -u
jobs=${SUITE_JOBS:-$(nproc 2>/dev/null || echo 1)}
case "$jobs" in '' | *[!0-9]* | 0) echo "run_suites.sh: SUITE_JOBS=$jobs is not a positive count" >&2; exit 2 ;; esac
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"' EXIT
specs=("$@")
passed=0
failed=0
failed_names=()
running=()   # indices of the suites running
declare -A start_of

# finish I: print suite I's block and count its result
finish() {
  local i=$1 spec=${specs[$1]}
  local name=${spec%%|*} rc
  rc=$(cat "$tmp/$i.rc")
  echo "=== $name: ${spec#*|}"
  cat "$tmp/$i.log"
  if [ "$rc" = 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    failed_names+=("$name")
  fi
  local ms=$((($(date +%s%N) - ${start_of[$i]}) / 1000000))
  printf '=== %s: %d.%03d s\n' "$name" $((ms / 1000)) $((ms % 1000))
}

# reap: finish every running suite that has ended; true if one had
reap() {
  local still=() i any=1
  for i in "${running[@]}"; do
    if [ -e "$tmp/$i.rc" ]; then
      finish "$i"
      any=0
    else
      still+=("$i")
    fi
  done
  running=("${still[@]}")
  return $any
}

next=0
while [ "$next" -lt "${#specs[@]}" ] || [ "${#running[@]}" -gt 0 ]; do
  if [ "$next" -lt "${#specs[@]}" ] && [ "${#running[@]}" -lt "$jobs" ]; then
    i=$next
    next=$((next + 1))
    cmd=${specs[$i]#*|}
    start_of[$i]=$(date +%s%N)
    ( $cmd > "$tmp/$i.log" 2>&1; echo $? > "$tmp/$i.rc.part"; mv "$tmp/$i.rc.part" "$tmp/$i.rc" ) &
    running+=("$i")
    continue
  fi
  reap || sleep 0.2
done
if [ "$failed" -gt 0 ]; then
  echo "failed suites: ${failed_names[*]}"
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
