# check_lib.sh - what the rtsim shell suites share; source it with the
# suite's name in $suite. A scratch directory $tmp (removed on exit), check
# counting (ok EXPR MESSAGE: a failed EXPR prints "FAIL suite: MESSAGE"),
# stat DIR NAME: a value of DIR/stats.txt, and expect CODE PATTERN ARGS...:
# $bin ARGS exits with CODE and prints one line on stderr that holds PATTERN
# (a regular expression); refused PATTERN ARGS...: `$bin sweep ARGS` exits
# with 2 and one line holding PATTERN (a fixed string).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
checks=0
failures=0
fail() { echo "FAIL $suite: $*"; failures=$((failures + 1)); }
ok() { checks=$((checks + 1)); if ! eval "$1"; then fail "$2"; fi; }
stat() { awk -v k="$2" '$1 == k { print $2 }' "$1/stats.txt"; }
# match_one CODE GREP_MODE PATTERN ARGS...: $bin ARGS exits with CODE and
# prints one line on stderr that holds PATTERN (grep -G or -F).
match_one() {
  local code=$1 mode=$2 pat=$3; shift 3
  local out rc
  out=$(timeout 60 "$bin" "$@" 2>&1 >/dev/null)
  rc=$?
  checks=$((checks + 1))
  if [ "$rc" != "$code" ] || ! echo "$out" | grep -q "$mode" -- "$pat" || [ "$(echo "$out" | wc -l)" != 1 ]; then
    fail "$(basename "$bin") $*: exit $rc (want $code), message: $out"
  fi
}
expect() { local code=$1 pat=$2; shift 2; match_one "$code" -G "$pat" "$@"; }

# shot PAGE PNG LOG: headless Chromium loads PAGE and screenshots it, its
# console into LOG; page_ok PAGE NAME: the checks every self-contained page
# gets (nothing referenced that is not embedded, a screenshot that is not
# blank, no console message: the pages have no script, so any is an error).
shot() {
  timeout 60 chromium --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 \
    --user-data-dir="$tmp/profile" --screenshot="$2" --window-size=1200,2000 "file://$1" > "$3" 2>&1
}
page_ok() {
  local page=$1 name=$2
  ok '! grep -Eiq "(src|href)=\"(https?:|//|file:|[a-z0-9_./-]+\.(png|svg|css|js)\")|<link|<script|<iframe|@import|url\((https?:|//)" $page' \
     "$name references something that is not embedded: $(grep -Eio '(src|href)="[^"]{0,40}' $page | grep -v '="data:' | head -2)"
  shot "$page" "$tmp/$name.png" "$tmp/$name.chromium.log"
  ok '[ -s $tmp/$name.png ] && ! grep -Eq ":CONSOLE|Uncaught" $tmp/$name.chromium.log' \
     "$name in chromium: no screenshot or console messages: $(grep -E ':CONSOLE|Uncaught' $tmp/$name.chromium.log | head -2)"
  # the standard deviation of the screenshot's pixels, per channel (0 = blank)
  local sd
  sd=$(oiiotool --stats "$tmp/$name.png" 2>/dev/null | awk '/Stats StdDev/ { print $3 }')
  ok 'awk "BEGIN { exit !(${sd:-0} > 20) }"' "$name: the screenshot looks blank (standard deviation ${sd:-none} of 255)"
}

# refused PATTERN ARGS...: `$bin sweep ARGS` is refused with one line holding
# PATTERN (a fixed string) and exit 2 (a bad command line).
refused() { local pat=$1; shift; match_one 2 -F "$pat" sweep "$@"; }
