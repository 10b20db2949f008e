#!/usr/bin/env bash
# CLI: runs that leave the model stop as numerical failures (docs/cli.md, limits): relax
# -p 1e-300 at its first check (step 10), long before its step budget; work is bounded: a cycle
# of more than 1001 levels is refused at once, `analyze /dev/zero` ends with an error,
# and a file longer than its declared counts allow is refused.
source "$(dirname "$0")/d150_fixture.bash" "$1"

set +e
"$gp" relax "$in" -p 1e-300 --max-steps 200000 -o "$tmp/x.gps" --quiet --json > "$tmp/out.json" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "relax -p 1e-300: exit $rc, expected 1"
[ ! -e "$tmp/x.gps" ] || fail "relax -p 1e-300 wrote its output"
python3 - "$tmp/out.json" <<'PY' || fail "relax -p 1e-300: $(cat "$tmp/err")"
import json, re, sys
j = json.load(open(sys.argv[1]))
assert j["termination"] == "numerical_failure", j
step = int(re.search(r"at step (\d+)", j["error"]).group(1))
assert step <= 1000, j  # at the first checks, not near the 20 M-step budget
PY

set +e
"$gp" cycle "$in" --factor 1.000001 --pmax 1e20 --out "$tmp/c" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "at most 1001" "$tmp/err" || fail "cycle --factor 1.000001: exit $rc, $(cat "$tmp/err")"
[ ! -e "$tmp/c/summary.json" ] || fail "a refused cycle wrote a summary"

set +e
timeout 60 "$gp" analyze /dev/zero 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "line longer than" "$tmp/err" || fail "analyze /dev/zero: exit $rc, $(head -c 300 "$tmp/err")"

# Two grains declared, then 20 MB of comment lines: refused at the bound.
{ head -n 11 "$in" | sed 's/^grains .*/grains 2/'
  awk 'BEGIN { for (k = 0; k < 500000; ++k) print "# a comment line that goes on and on and on" }'
} > "$tmp/long.gps"
set +e
"$gp" analyze "$tmp/long.gps" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "more than its declared counts allow" "$tmp/err" \
  || fail "an overlong file: exit $rc, $(cat "$tmp/err")"
# Grain 1 put 0.8 a from grain 0 (h/a = 0.2): analyze warns with the pair, relax stops as
# a numerical failure at once (past the small-strain bound 0.1).
awk '/^0 / { x = $3 + 0.0008; y = $4; z = $5 } /^1 / { $3 = x; $4 = y; $5 = z } { print }' "$in" > "$tmp/deep.gps"
"$gp" analyze "$tmp/deep.gps" > "$tmp/a.txt" || fail "analyze of a deep overlap: exit $?"
grep -qE "^WARNING .*overlap by h/a = 0\.[2-9]" "$tmp/a.txt" || fail "analyze: $(cat "$tmp/a.txt")"
set +e
"$gp" relax "$tmp/deep.gps" -p 1e4 -o "$tmp/deep-out.gps" -q > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "numerical failure at step .*overlap by h/a" "$tmp/err" \
  || fail "relax of a deep overlap: exit $rc, $(cat "$tmp/err")"
echo "runaway_and_bounds: ok"
