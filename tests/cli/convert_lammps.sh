#!/usr/bin/env bash
# CLI: convert takes a state to LAMMPS's data and dump formats and back with the same
# measured state (Phi, z, stress: positions and radii exactly), sets what the input lacks,
# and names the file and line of a bad LAMMPS file.
set -euo pipefail
gp=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$gp" prepare --protocol D --n 200 --seed 3 --pressure 1e4 -o "$tmp/d.gps" --quiet > /dev/null
"$gp" convert "$tmp/d.gps" "$tmp/d.data" 2> "$tmp/msg"
grep -q "LAMMPS data), the tangential history of [0-9]* contacts dropped" "$tmp/msg"
"$gp" convert "$tmp/d.data" "$tmp/d.dump" -q
"$gp" convert "$tmp/d.dump" "$tmp/back.gps" --mu 0.3 --pressure 1e4 -q
for f in d.gps d.data back.gps; do "$gp" analyze "$tmp/$f" --json > "$tmp/$f.json"; done
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
a, b, c = (json.load(open(f"{d}/{f}.json")) for f in ("d.gps", "d.data", "back.gps"))
for key in ("phi", "z", "contacts"):
    assert a[key] == b[key] == c[key], (key, a[key], b[key], c[key])
# Without the tangential history the diagonal stresses change, not their trace (r.T = 0):
# the mean stress to round-off. The dump's density comes from its mass column, which changes
# the kinetic term of the stress at round-off.
assert abs(a["pressure"] - b["pressure"]) < 1e-12 * a["pressure"], (a["pressure"], b["pressure"])
assert a["stress"] != b["stress"]
for s, t in zip(b["stress"], c["stress"]):
    assert abs(s - t) < 1e-9 * abs(s), (b["stress"], c["stress"])
PY
# A LAMMPS data file in other units is refused with the file and line.
printf 'LAMMPS data file via write_data, version 2 Aug 2023, timestep = 0, units = real\n\n1 atoms\n' > "$tmp/real.data"
set +e
"$gp" convert "$tmp/real.data" "$tmp/x.gps" 2> "$tmp/err"
status=$?
set -e
test "$status" -eq 1
grep -q "real.data:1: the title says 'units = real'" "$tmp/err"
"$gp" convert --help | grep -q "atom_style sphere"
