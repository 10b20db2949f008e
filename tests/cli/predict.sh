#!/usr/bin/env bash
# granpack predict: targets of one reference state, and a whole cycle beside its
# homogeneous-strain prediction. At the reference's own level the prediction is the
# state itself (its touching pairs, its pressure within the equilibrium tolerance); the
# down branch is predicted from the top level; bad requests exit 1 with a message.
# Usage: predict.sh PATH/TO/granpack
set -euo pipefail
GP=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$GP" prepare --protocol D --n 150 --seed 3 --pressure 1e4 -o "$T/init.gps" -q > /dev/null
"$GP" cycle "$T/init.gps" --pmax 1e5 -q --out "$T/cyc" > /dev/null

"$GP" predict "$T/cyc/states/level-000.gps" --phi 0.602,0.604 --pressure 1e5,1e6 --push \
  -o "$T/targets.csv" 2> "$T/targets.err"
grep -q "reference .*level-000.gps: Phi = " "$T/targets.err" || fail "no summary: $(cat "$T/targets.err")"
"$GP" predict --cycle "$T/cyc" --push -q -o "$T/cycle.csv"

python3 - "$T/targets.csv" "$T/cycle.csv" <<'PY'
import csv, sys
t = list(csv.DictReader(open(sys.argv[1])))
assert [r["target"] for r in t] == ["phi", "phi", "pressure", "pressure"], t
assert abs(float(t[0]["phi"]) - 0.602) < 1e-12 and abs(float(t[3]["pressure"]) / 1e6 - 1) < 1e-9, t
# shrinking: P and z grow with Phi, contacts only close
assert float(t[0]["pressure"]) < float(t[1]["pressure"]) and float(t[0]["z"]) <= float(t[1]["z"]), t
assert all(int(r["opened"]) == 0 for r in t), t
assert float(t[2]["phi"]) < float(t[3]["phi"]), t

c = list(csv.DictReader(open(sys.argv[2])))
assert [r["branch"] for r in c] == ["up", "up", "up", "down", "down"], c
assert [r["reference_level"] for r in c] == ["0", "0", "0", "2", "2"], c
for r in (c[0],):  # the reference of the up branch predicts itself
    assert r["z_at_phi"] == r["zI0"], r
    assert abs(float(r["pressure_at_phi"]) / float(r["pressure"]) - 1) < 2e-4, r
    assert abs(float(r["phi_at_pressure"]) - float(r["phi"])) < 1e-6, r
    assert abs(float(r["zII_at_phi"]) - float(r["zII0"])) < 1e-12, r
# expansion from the top: fewer contacts at the lower levels than the top had
assert float(c[4]["z_at_phi"]) < float(c[2]["zI0"]), c
open(sys.argv[2] + ".phi3", "w").write(c[3]["phi"] + " " + c[3]["z_at_phi"] + "\n")
PY
# The down branch's prediction is the top state's, as predict REF gives it.
read -r PHI3 Z3 < "$T/cycle.csv.phi3"
"$GP" predict "$T/cyc/states/level-002.gps" --phi "$PHI3" -q | tail -1 | cut -d, -f6 > "$T/z3"
python3 -c "import sys; a, b = float(open('$T/z3').read()), float('$Z3'); sys.exit(abs(a - b) > 1e-9)" \
  || fail "level 3 predicted from the top: $(cat "$T/z3") directly, $Z3 in the cycle table"

# Bad requests: exit 1 and say what to do.
expect_error() {
  local want=$1; shift
  set +e; "$GP" "$@" > "$T/out" 2> "$T/err"; local rc=$?; set -e
  [ "$rc" -eq 1 ] || fail "$*: exit $rc, expected 1"
  grep -q -- "$want" "$T/err" || fail "$*: message $(cat "$T/err"), expected '$want'"
}
expect_error "give the targets" predict "$T/init.gps"
expect_error "not both" predict "$T/init.gps" --cycle "$T/cyc" --phi 0.6
expect_error "give a reference state, or --cycle" predict --phi 0.6
expect_error "no --phi" predict --cycle "$T/cyc" --phi 0.6
rm "$T/cyc/states/level-001.gps"
expect_error "level-001.gps" predict --cycle "$T/cyc" -q
echo ok
