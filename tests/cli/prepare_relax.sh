#!/usr/bin/env bash
# CLI: prepare --protocol D --n 300 reaches the paper's equilibrium; relax and analyze
# report the JSON keys of docs/cli.md; analyze agrees with relax on the state it wrote.
set -euo pipefail
gp=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$gp" prepare --protocol D --n 300 --seed 3 --pressure 1e4 -o "$tmp/d.gps" --json --quiet > "$tmp/prep.json"
python3 - "$tmp/prep.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
keys = ["n", "pressure", "stress", "kappa", "phi", "z", "z_star", "x0", "contacts", "Z2", "M1",
        "M2", "max_force_residual", "max_moment_residual", "stress_error", "kinetic_energy",
        "equilibrium", "steps", "wall_seconds"]
missing = [k for k in keys if k not in j]
assert not missing, f"missing keys {missing}"
assert j["n"] == 300
assert j["equilibrium"] is True, j
assert j["max_force_residual"] < 1e-4 and j["max_moment_residual"] < 1e-4, j
assert j["stress_error"] < 1e-4 and j["kinetic_energy"] < 1e-7, j
assert 0.55 < j["phi"] < 0.62, j["phi"]          # loose frictional packing
assert 4.0 < j["z_star"] < 5.2, j["z_star"]      # paper D: 4.55 at n = 4000
assert abs(j["pressure"] / 1e4 - 1) < 1e-4
PY

# One paper step up; the state written must analyse to the same Phi and contacts.
"$gp" relax "$tmp/d.gps" --pressure 31623 -o "$tmp/d2.gps" --json --quiet > "$tmp/relax.json"
"$gp" analyze "$tmp/d2.gps" --json > "$tmp/an.json"
python3 - "$tmp/relax.json" "$tmp/an.json" <<'PY'
import json, sys
r, a = (json.load(open(f)) for f in sys.argv[1:3])
assert r["equilibrium"] is True, r
assert r["phi"] == a["phi"], (r["phi"], a["phi"])
assert r["contacts"] == a["contacts"], (r["contacts"], a["contacts"])
assert abs(a["pressure"] / 31623 - 1) < 1e-4, a["pressure"]
# Static residuals of the written state stay at the equilibrium tolerance.
assert a["max_force_residual"] < 1e-4, a["max_force_residual"]
PY

# The same step by auto: Newton to 1e-10, and the time it reports adds up.
"$gp" relax "$tmp/d.gps" --pressure 31623 --solver auto -o "$tmp/d3.gps" --json --quiet > "$tmp/auto.json"
python3 - "$tmp/auto.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["equilibrium"] is True and r["max_force_residual"] < 1e-10, r["message"]
t = r["seconds"]
assert r["newton_attempts"] >= 1 and r["dem_steps"] > 0, r
assert t["dem"] > 0 and t["newton"] > 0, t
assert t["dem"] + t["newton"] <= r["solver_seconds"] * 1.001, (t, r["solver_seconds"])
assert 0 < t["newton_factorizations"] <= t["newton_linear_solves"] <= t["newton"], t
assert 0 < t["newton_assembly"] <= t["newton"], t
PY

# The same step with CHOLMOD's double-precision preconditioner solves: an equilibrium at
# 1e-10 too. The single-precision factor changes GMRES's iterates, and with friction the
# path through the stick/slip statuses picks the equilibrium: the two agree to the
# physics, not to the bits (seed 3 from the 0.45 gas: Phi 2.8e-8 apart, 617 and 613
# contacts, z* 4.657 and 4.644).
"$gp" relax "$tmp/d.gps" --pressure 31623 --solver auto --double-precision-preconditioner \
  -o "$tmp/d4.gps" --json --quiet > "$tmp/auto_double.json"
python3 - "$tmp/auto.json" "$tmp/auto_double.json" <<'PY'
import json, sys
s, d = (json.load(open(f)) for f in sys.argv[1:3])
assert d["equilibrium"] is True and d["max_force_residual"] < 1e-10, d["message"]
assert s["krylov_iterations"] > 0 and d["krylov_iterations"] > 0, (s, d)  # GMRES ran (mu > 0)
assert abs(d["contacts"] - s["contacts"]) <= 0.02 * s["contacts"], (d["contacts"], s["contacts"])
assert abs(d["phi"] / s["phi"] - 1) < 1e-6, (d["phi"], s["phi"])
assert abs(d["z_star"] - s["z_star"]) < 0.05, (d["z_star"], s["z_star"])
PY

# The extended XYZ copy analyses to the same Phi (no history: tangential forces lost).
"$gp" relax "$tmp/d2.gps" --pressure 31623 --max-steps 0 -o "$tmp/d2.xyz" --quiet > /dev/null
"$gp" analyze "$tmp/d2.xyz" --json > "$tmp/xyz.json"
python3 - "$tmp/an.json" "$tmp/xyz.json" <<'PY'
import json, sys
a, x = (json.load(open(f)) for f in sys.argv[1:3])
assert a["phi"] == x["phi"], (a["phi"], x["phi"])
assert x["M1"] == 0 and x["M2"] == 0
PY
echo "prepare_relax: ok"
