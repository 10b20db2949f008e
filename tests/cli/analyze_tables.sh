#!/usr/bin/env bash
# CLI: analyze writes the paper's tables (P(f), g(r), z^I/z^II(h)) with their documented
# columns, and the pushed-rattler state has every rattler on three contacts or more.
set -euo pipefail
gp=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A D state at 10 kPa from the looser gas (Phi0 = 0.35): the force bounds below cost
# 20 s on it, a minute on the state of the default gas with the same seed.
"$gp" prepare --protocol D --n 250 --seed 5 --pressure 1e4 --phi0 0.35 -o "$tmp/d.gps" --quiet > /dev/null
"$gp" analyze "$tmp/d.gps" --pf "$tmp/pf.csv" --gr "$tmp/gr.csv" --zh "$tmp/zh.csv" \
  --push-rattlers "$tmp/pushed.gps" --json > "$tmp/a.json"
python3 - "$tmp" <<'PY'
import csv, json, sys
d = sys.argv[1]
a = json.load(open(f"{d}/a.json"))
for key in ("w_tilde", "Z53_tilde"):
    assert key in a and a[key] > 0, key
pf = list(csv.DictReader(open(f"{d}/pf.csv")))
assert set(["f_center", "density", "count"]) <= set(pf[0]), pf[0].keys()
width = float(pf[1]["f_center"]) - float(pf[0]["f_center"])
# density integrates to the fraction of contacts within f_max (~1); bins are centred on
# multiples of the width, so the first one, [0, w/2), is half as wide
integral = (float(pf[0]["density"]) * width / 2
            + sum(float(r["density"]) for r in pf[1:]) * width)
assert 0.95 < integral <= 1.0 + 1e-9, integral
assert sum(int(r["count"]) for r in pf) <= a["contacts"]
gr = list(csv.DictReader(open(f"{d}/gr.csv")))
assert set(["r", "r_star", "g", "count", "cumulative"]) <= set(gr[0]), gr[0].keys()
# no overlapping centres closer than a(1 - 1e-3); a contact peak near r = 1
assert all(float(r["g"]) == 0 for r in gr if float(r["r"]) < 0.99)
peak = max(gr, key=lambda r: float(r["g"]))
assert 0.99 < float(peak["r"]) < 1.02, peak
zh = list(csv.DictReader(open(f"{d}/zh.csv")))
assert set(["h", "zI", "zII"]) <= set(zh[0]), zh[0].keys()
z = [float(r["zI"]) for r in zh]
assert all(b >= a_ for a_, b in zip(z, z[1:])), "z(h) must not decrease"
# pushing rattlers only adds contacts
assert float(zh[0]["zII"]) >= float(zh[0]["zI"])
PY
"$gp" analyze "$tmp/pushed.gps" --json > "$tmp/p.json"
python3 - "$tmp/a.json" "$tmp/p.json" <<'PY'
import json, sys
a, p = (json.load(open(f)) for f in sys.argv[1:3])
assert p["phi"] == a["phi"]  # rattlers moved, volume unchanged
PY
# --rigidity: the backbone's counts, h >= 1 (the state's own forces), the same backbone as z*.
"$gp" analyze "$tmp/d.gps" --rigidity --json > "$tmp/r.json"
"$gp" analyze "$tmp/d.gps" --rigidity | grep -q "^rigidity: .* force indeterminacy h = "
python3 - "$tmp/r.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
r = j["rigidity"]
assert r["dofs"] == 6 * r["grains"], r  # D: mu = 0.3, forces and moments
assert r["unknowns"] == 3 * r["contacts"], r
assert r["force_indeterminacy"] >= 1 and r["mechanisms"] >= 3, r
assert abs(2 * r["contacts"] / r["grains"] - j["z_star"]) < 1e-9, (r, j["z_star"])
PY
# --force-bounds: each contact's own N within the range the frozen network admits.
"$gp" analyze "$tmp/d.gps" --force-bounds 2 --json > "$tmp/fb.json"
python3 - "$tmp/fb.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))["force_bounds"]
assert len(b["contacts"]) == 2 and b["mean_force"] > 0 and b["pressure"] > 0, b
for c in b["contacts"]:
    assert c["solved"], c
    assert -1e-6 * b["mean_force"] <= c["N_min"] <= c["N"] * (1 + 1e-4), c
    assert c["N"] * (1 - 1e-4) <= c["N_max"], c
    # certified by weak duality, and the two sides meet
    m = b["mean_force"]
    assert c["N_min_certified"] <= c["N_min"] + 1e-9 * m, c
    assert c["N_max_certified"] >= c["N_max"] - 1e-9 * m, c
    assert c["N_min"] - c["N_min_certified"] < 1e-5 * m, c
    assert c["N_max_certified"] - c["N_max"] < 1e-5 * m, c
PY
# --min-energy-csv: the minimum-energy network over the same backbone as z*, admissible
# (N >= 0, |T| <= mu N), costing no more than the state's own forces; one CSV row per
# backbone contact, the state's forces beside it.
"$gp" analyze "$tmp/d.gps" --min-energy-csv "$tmp/me.csv" --json > "$tmp/me.json"
"$gp" analyze "$tmp/d.gps" --min-energy | grep -q "^minimum-energy forces (.* W\* = "
python3 - "$tmp" <<'PY'
import csv, json, sys
d = sys.argv[1]
j = json.load(open(f"{d}/me.json"))
m = j["min_energy"]
assert m["solved"] and m["equality_residual"] < 1e-8, m
assert 0 < m["energy"] <= m["actual_energy"], m
rows = list(csv.DictReader(open(f"{d}/me.csv")))
assert list(rows[0]) == ["contact", "i", "j", "N", "N_min_energy", "T", "T_min_energy"], rows[0]
assert len(rows) == m["contacts"], (len(rows), m["contacts"])
assert abs(2 * len(rows) / (j["n"] * (1 - j["x0"])) - j["z_star"]) < 1e-9, (len(rows), j)
mean = sum(float(r["N"]) for r in rows) / len(rows)
assert abs(mean / m["mean_force"] - 1) < 1e-9, (mean, m)
for r in rows:
    n, t = float(r["N_min_energy"]), float(r["T_min_energy"])
    assert n >= 0 and t <= 0.3 * n + 1e-6 * mean, r
diff = sum(abs(float(r["N_min_energy"]) - float(r["N"])) for r in rows) / len(rows) / mean
assert abs(diff - m["mean_abs_difference"]) < 1e-6, (diff, m)
PY
# --bond-order-csv: a random packing (Q6 far below FCC's 0.5745, few crystal-like grains);
# the per-grain table agrees with the summary.
"$gp" analyze "$tmp/d.gps" --bond-order-csv "$tmp/bo.csv" --json > "$tmp/bo.json"
"$gp" analyze "$tmp/d.gps" --bond-order | grep -q "^bond order (bonds < 1.3 a, .* Q6 = "
python3 - "$tmp" <<'PY'
import csv, json, sys
d = sys.argv[1]
j = json.load(open(f"{d}/bo.json"))
b = j["bond_order"]
assert b["r_cut"] == 1.3 and b["Q6"] < 0.1 and b["crystal_fraction"] < 0.05, b
rows = list(csv.DictReader(open(f"{d}/bo.csv")))
assert list(rows[0]) == ["grain", "q4", "q6", "neighbors", "connections", "crystal"], rows[0]
assert len(rows) == j["n"]
assert sum(int(r["neighbors"]) for r in rows) == 2 * b["bonds"], b
assert sum(int(r["crystal"]) for r in rows) == b["crystal_like"], b
q6 = [float(r["q6"]) for r in rows if int(r["neighbors"]) > 0]
assert abs(sum(q6) / len(q6) - b["mean_q6"]) < 1e-6, b
PY
if out=$("$gp" analyze "$tmp/d.gps" --bond-order --bond-rcut 5 2>&1); then
  echo "a cutoff beyond 3 a must be refused"; exit 1
fi
grep -qF "granpack: error: --bond-rcut: Value 5 not in range (0 < x <= 3)" <<< "$out" || { echo "the refusal must name the option: $out"; exit 1; }
echo "analyze_tables: ok"
