#!/usr/bin/env bash
# CLI: relax --strain exx,eyy,ezz holds the strained cell with every back-end (issue 25).
# A frictionless A packing (n = 100): newton, auto and fire reach the same grains'
# equilibrium (stress to 1e-7 relative), dem the same within its criterion eps_F = 1e-4,
# lbfgs ends with the stress of that state too (it may stop above its own tolerance: exit
# 0 or 3). The D packing (mu = 0.3): dem and auto converge at the strained cell and agree
# to a few 1e-3 P (friction: path-dependent equilibria). Refused: --strain-stick with dem (only Newton holds every contact stuck),
# fire with friction.
source "$(dirname "$0")/d150_fixture.bash" "$1"

"$gp" prepare --protocol A --n 100 -p 1e4 -o "$tmp/a.gps" --quiet > /dev/null
for s in newton auto fire dem lbfgs; do
  "$gp" relax "$tmp/a.gps" -p 1e4 --strain 1e-6,-1e-6,0 --solver $s -o "$tmp/a_$s.gps" --quiet \
    --json > "$tmp/a_$s.json" || [ $s = lbfgs -a $? -eq 3 ] || fail "relax --strain --solver $s: exit $?"
done
for s in dem auto; do
  "$gp" relax "$in" -p 1e4 --strain 1e-6,-1e-6,0 --solver $s -o "$tmp/d_$s.gps" --quiet \
    --json > "$tmp/d_$s.json" || fail "relax --strain (D) --solver $s: exit $?"
done
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
def stress(name):
    j = json.load(open(f"{d}/{name}.json"))
    assert j["strain"] == [1e-6, -1e-6, 0], j["strain"]
    return j, j["stress_voigt"]
def close(a, b, tol):
    return all(abs(x - y) <= tol * 1e4 for x, y in zip(a, b))  # relative to P = 1e4 Pa
_, ref = stress("a_newton")
assert ref[0] < ref[1], ref  # extension along x, compression along y: sigma_xx < sigma_yy
for s, tol in (("a_auto", 1e-7), ("a_fire", 1e-7), ("a_dem", 1e-3), ("a_lbfgs", 1e-4)):
    j, v = stress(s)
    assert close(v, ref, tol), (s, v, ref)
    if s != "a_lbfgs":
        assert j["termination"] == "converged", (s, j["message"])
# With friction the equilibrium depends on the path (auto leaves DEM at 1e-2 and Newton
# finishes with the history frozen there): the two agree to a few 1e-3 P, not to eps_F.
(_, dem), (_, aut) = stress("d_dem"), stress("d_auto")
assert close(dem, aut, 5e-3), (dem, aut)
assert dem[0] < dem[1] and aut[0] < aut[1], (dem, aut)
PY
status=0
"$gp" relax "$in" -p 1e4 --strain 1e-6,0,0 --strain-stick --solver dem -o "$tmp/x.gps" 2> "$tmp/stick.err" || status=$?
[ $status -eq 1 ] && grep -q "strain-stick: needs --solver newton" "$tmp/stick.err" \
  || fail "--strain-stick with dem: exit $status, $(cat "$tmp/stick.err")"
status=0
"$gp" relax "$in" -p 1e4 --strain 1e-6,0,0 --solver fire -o "$tmp/x.gps" 2> "$tmp/fire.err" || status=$?
[ $status -eq 1 ] && grep -q "needs mu = 0" "$tmp/fire.err" || fail "fire with mu > 0: exit $status, $(cat "$tmp/fire.err")"
echo ok
