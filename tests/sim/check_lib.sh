# check_lib.sh - what the rtsim shell suites share; source it with the
# suite's name in $suite. A scratch directory $tmp (removed on exit), check
# counting (ok EXPR MESSAGE: a failed EXPR prints "FAIL suite: MESSAGE"),
# and stat DIR NAME: a value of DIR/stats.txt.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
checks=0
failures=0
fail() { echo "FAIL $suite: $*"; failures=$((failures + 1)); }
ok() { checks=$((checks + 1)); if ! eval "$1"; then fail "$2"; fi; }
stat() { awk -v k="$2" '$1 == k { print $2 }' "$1/stats.txt"; }
