#!/usr/bin/env bash
# CLI: a cycle that fails says so in summary.json (docs/cycle.md, docs/cli.md): a level
# pushed past the small-strain bound (--factor 1e6 --pmax 1e20: 1e10 Pa) stops as
# numerical_failure, exit 1, with the pair and h/a in the message and no state written
# for it; an error on the way (a level's state path taken by a directory) leaves status
# "failed" and its message.
source "$(dirname "$0")/d150_fixture.bash" "$1"

set +e
"$gp" cycle "$in" --factor 1e6 --pmax 1e20 --max-steps 200000 --out "$tmp/hot" -q > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "cycle to 1e20 Pa: exit $rc, expected 1 ($(cat "$tmp/err"))"
grep -q "granpack: error: cycle: level 1 .*numerical failure" "$tmp/err" || fail "message: $(cat "$tmp/err")"
python3 - "$tmp/hot/summary.json" <<'PY' || fail "summary: $(cat "$tmp/hot/summary.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "numerical_failure", s["status"]
assert "h/a" in s["message"] and "level 1" in s["message"], s["message"]
assert s["levels_done"] == 1, s["levels_done"]
PY
[ ! -e "$tmp/hot/states/level-001-unfinished.gps" ] || fail "a numerically failed level wrote its state"

mkdir -p "$tmp/blocked/states/level-001.gps"
set +e
"$gp" cycle "$in" --pmax 1e5 --out "$tmp/blocked" -q > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "blocked cycle: exit $rc"
python3 - "$tmp/blocked/summary.json" <<'PY' || fail "summary: $(cat "$tmp/blocked/summary.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "failed", s["status"]
assert "not a regular file" in s["message"], s["message"]
PY
echo "cycle_failures: ok"
