#!/usr/bin/env bash
# CLI: a cycle level whose network is not rigid on the way is flagged. The first level of
# a cycle started from a dilated D state (relax --dilate --max-steps 0: every contact
# open) carries no stress until the grains jam again: min_stress_ratio 0, listed in
# summary.json "collapses", said on stderr and in the last line; the levels after it (a
# rigid network's sqrt(10) steps) are not. aggregate counts the collapsed samples.
source "$(dirname "$0")/d150_fixture.bash" "$1"

"$gp" relax "$in" -p 1e4 --dilate 0.005 --max-steps 0 -o "$tmp/open.gps" --quiet > /dev/null || [ $? -eq 3 ]
mkdir -p "$tmp/ens"
"$gp" cycle "$tmp/open.gps" --pmax 31622.7766017 -o "$tmp/ens/sample-0" > "$tmp/out.txt" 2> "$tmp/err.txt"
grep -q "level 0/2: COLLAPSE" "$tmp/err.txt" || fail "no collapse line on stderr: $(grep -i collapse "$tmp/err.txt")"
grep -q "1 level(s) collapsed (mean stress below 0.01 P on the way): 0" "$tmp/out.txt" \
  || fail "last line: $(cat "$tmp/out.txt")"
python3 - "$tmp/ens/sample-0" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/cycle.csv")))
s = json.load(open(d + "/summary.json"))
r = [float(x["min_stress_ratio"]) for x in rows]
assert r[0] == 0.0, r                           # every contact open at the start
assert 0.3 < r[1] < 0.33 and 0.5 < r[2] < 1.0, r  # sqrt(10) up from P0, then back down
assert s["collapses"] == [0], s["collapses"]
assert s["collapse_stress_ratio"] == 0.01
assert s["initial"]["min_stress_ratio"] == 0.0
PY
# A stricter threshold (reporting only: the same directory, no rerun) lists none.
"$gp" cycle "$tmp/open.gps" --pmax 31622.7766017 --collapse-ratio 0 -q -o "$tmp/ens/sample-0" > "$tmp/again.txt"
grep -q "collapsed" "$tmp/again.txt" && fail "--collapse-ratio 0 still reports: $(cat "$tmp/again.txt")"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['collapses'] == [], s['collapses']" "$tmp/ens/sample-0/summary.json"
# aggregate: the collapse column counts the samples.
"$gp" aggregate "$tmp/ens" > /dev/null
python3 - "$tmp/ens/mean.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["collapses"] for r in rows] == ["1", "0", "0"], [r["collapses"] for r in rows]
assert "min_stress_ratio_mean" not in rows[0]
PY
echo "cycle_collapse: ok"
