#!/usr/bin/env bash
# CLI: granpack moduli on the D packing of tests/data (n = 150, mu = 0.3, 10 kPa): the
# JSON keys of issue 25, the Voigt bounds, the three contact treatments (frictionless: no
# backbone, not rigid; sliding: rigid or reported unstable), a state out of
# equilibrium warned with its residual, an unknown --contacts refused.
source "$(dirname "$0")/d150_fixture.bash" "$1"

for c in stick sliding frictionless; do  # frictionless: exits 3 (below)
  "$gp" moduli "$in" --contacts $c --json > "$tmp/$c.json" 2> "$tmp/$c.err" || [ $? -eq 3 ]
done
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
m = {c: json.load(open(f"{d}/{c}.json")) for c in ("stick", "sliding", "frictionless")}
# Without friction the D network (z* ~ 4.2 < 6) has no backbone (k_min = 4): not rigid.
f = m.pop("frictionless")
assert f["rigid"] is False and "no backbone" in f["message"], f
assert f["stiffness_tensor"] is None and f["bulk_modulus"] is None, f
for c, j in m.items():
    for k in ("stiffness_tensor", "bulk_modulus", "shear_modulus", "bulk_modulus_voigt",
              "shear_modulus_voigt", "rigid"):
        assert k in j, (c, k)
    C = j["stiffness_tensor"]
    if c == "sliding" and not j["rigid"]:  # the loading response may be unstable: no tensor
        assert C is None and "not rigid" in j["message"], j
        continue
    assert j["rigid"] is True, (c, j["message"])
    assert len(C) == 6 and all(len(r) == 6 for r in C), C
    assert all(C[i][i] > 0 for i in range(6)), (c, C)
    assert 0 < j["bulk_modulus"] <= j["bulk_modulus_voigt"], (c, j)
    assert 0 < j["shear_modulus"] <= j["shear_modulus_voigt"], (c, j)
assert m["stick"]["positive_definite"] is True and m["stick"]["lowest_eigenvalues"][0] > 0, m["stick"]
PY
grep -q "not in equilibrium" "$tmp/stick.err" && fail "the fixture is in equilibrium: $(cat "$tmp/stick.err")"

# Ten DEM steps after a pressure jump: not in equilibrium; the warning names the residual.
"$gp" relax "$in" -p 2e4 --max-steps 10 -o "$tmp/off.gps" --quiet > /dev/null || [ $? -eq 3 ]
"$gp" moduli "$tmp/off.gps" > "$tmp/off.txt" 2> "$tmp/off.err" || [ $? -eq 3 ]
grep -q "warning: the state is not in equilibrium (force residual" "$tmp/off.err" \
  || fail "no residual warning: $(cat "$tmp/off.err")"

status=0
"$gp" moduli "$in" --contacts glue > /dev/null 2> "$tmp/glue.err" || status=$?
[ $status -eq 1 ] || fail "--contacts glue must exit 1, got $status"
grep -q -- "--contacts: glue not in {stick,sliding,frictionless}" "$tmp/glue.err" \
  || fail "unclear error: $(cat "$tmp/glue.err")"
echo ok
