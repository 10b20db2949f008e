#!/usr/bin/env bash
# Directories written by an older granpack (summary.json without a schema number, the
# parameters under their old keys) still resume, and end with the rows of an
# uninterrupted run (wall_seconds apart):
#   tests/data/resume/cycle-auto   `cycle tests/data/D-n150-seed4-10kPa.gps --pmax 1e5
#                                  --solver auto`, interrupted (SIGINT) after level 0
#   tests/data/resume/ensemble-D   `ensemble --protocol D --n 80 --seed 11 --pressure 1e4
#                                  --pmax 3.2e4 --factor 3.2 --samples 2 --jobs 2`,
#                                  interrupted (SIGINT) with sample 0 after level 1;
#                                  sample 1 kept as prepared (its cycle not started)
# Both made at commit 1ed9554 (the inspection file states/level-NNN-unfinished.gps and
# the workers' log.txt left out); *.expected.csv: the tables of the uninterrupted runs
# at that commit, without wall_seconds.
# Usage: resume_fixtures.sh PATH/TO/granpack
source "$(dirname "$0")/d150_fixture.bash"
fixtures="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../data/resume"
table() { cut -d, -f1-15,17-22 "$1"; }  # without wall_seconds (and next_switch_tol, added since)

cp -r "$fixtures/cycle-auto" "$tmp/cycle"
"$gp" cycle "$in" --pmax 1e5 --solver auto --out "$tmp/cycle" -q > "$tmp/cycle.out" \
  || fail "old cycle directory: $(cat "$tmp/cycle.out")"
grep -q "5 of 5 levels done (1 resumed)" "$tmp/cycle.out" || fail "cycle resume: $(cat "$tmp/cycle.out")"
diff <(table "$tmp/cycle/cycle.csv") "$fixtures/cycle-auto.expected.csv" > /dev/null \
  || fail "resumed old cycle directory: rows differ from the uninterrupted run"
"$gp" cycle "$in" --pmax 1e5 --solver auto --out "$tmp/fresh" -q > /dev/null
diff <(table "$tmp/fresh/cycle.csv") "$fixtures/cycle-auto.expected.csv" > /dev/null \
  || fail "uninterrupted cycle: rows differ from the fixture's"
grep -q '"schema": 3' "$tmp/cycle/summary.json" || fail "resumed summary.json has no schema 3"
# The old summary's carried tolerance (switch_tol [0.01]) now in the table's last column.
[ "$(sed -n 2p "$tmp/cycle/cycle.csv" | awk -F, '{print $NF}')" = 0.01 ] \
  || fail "level 0's carried switch tolerance not moved to the table: $(sed -n 2p "$tmp/cycle/cycle.csv")"
! grep -q '"pressures"' "$tmp/cycle/summary.json" || fail "resumed summary.json keeps its pressures"
grep -q '"switch_tol": 0.01' "$tmp/cycle/summary.json" || fail "resumed summary.json: switch_tol_force not renamed"
# The old directory resumed with another Newton target is refused, the parameter named.
rc=0
"$gp" cycle "$in" --pmax 1e5 --solver auto --newton-tol 1e-9 --out "$tmp/cycle" -q \
  > /dev/null 2> "$tmp/refused.err" || rc=$?
[ "$rc" -eq 1 ] || fail "other --newton-tol on the resumed directory: exit $rc, expected 1"
grep -q "newton_tol" "$tmp/refused.err" || fail "refusal does not name newton_tol: $(cat "$tmp/refused.err")"

cp -r "$fixtures/ensemble-D" "$tmp/ens"
"$gp" ensemble --protocol D --n 80 --seed 11 --pressure 1e4 --pmax 3.2e4 --factor 3.2 \
  --phi0 0.35 --samples 2 --jobs 2 -q --out "$tmp/ens" > "$tmp/ens.out" \
  || fail "old ensemble directory: $(cat "$tmp/ens.out")"
grep -q "2 samples with a cycle table (2 complete), 2 prepared" "$tmp/ens.out" \
  || fail "ensemble resume: $(cat "$tmp/ens.out")"
grep -q "3 of 3 levels" "$tmp/ens/sample-0/log.txt" || fail "sample 0: $(cat "$tmp/ens/sample-0/log.txt")"
for k in 0 1; do
  cmp -s "$fixtures/ensemble-D/sample-$k/initial.gps" "$tmp/ens/sample-$k/initial.gps" \
    || fail "sample $k was prepared again"
  diff <(table "$tmp/ens/sample-$k/cycle.csv") "$fixtures/ensemble-D.sample-$k.expected.csv" > /dev/null \
    || fail "resumed old ensemble, sample $k: rows differ from the uninterrupted run"
done
echo "resume_fixtures: ok"
