#!/usr/bin/env bash
# CLI: cycle --moduli writes DIR/moduli.csv, one row per level (issue 25): on the D packing
# (n = 150) taken 10 kPa -> 100 kPa -> 10 kPa, every level is rigid, K <= K_V and G <= G_V,
# K and G rise with P on the way up with a log-log slope near Hertz's 1/3 (0.25-0.45), and
# tools/plot/plot_moduli.py draws them.
source "$(dirname "$0")/d150_fixture.bash" "$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"

"$gp" cycle "$in" -o "$tmp/cyc" --pmax 1e5 --solver auto --moduli --quiet > /dev/null
python3 - "$tmp/cyc" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/moduli.csv")))
levels = [int(r["level"]) for r in csv.DictReader(open(sys.argv[1] + "/cycle.csv"))]
assert [int(r["level"]) for r in rows] == levels, (rows, levels)
for r in rows:
    assert r["rigid"] == "1", r
    K, G, KV, GV = (float(r[k]) for k in ("bulk_modulus", "shear_modulus", "bulk_modulus_voigt",
                                          "shear_modulus_voigt"))
    assert 0 < K <= KV and 0 < G <= GV, r
p = [float(r["pressure"]) for r in rows]
top = p.index(max(p))
for key in ("bulk_modulus", "shear_modulus"):
    m = [float(r[key]) for r in rows]
    assert all(m[i] < m[i + 1] for i in range(top)), (key, m)
    slope = math.log(m[top] / m[0]) / math.log(p[top] / p[0])
    assert 0.25 < slope < 0.45, (key, slope)
PY
# Debian's python3 has matplotlib (tools/setup.sh); the first python3 on PATH may not.
py=/usr/bin/python3
if ! "$py" -c "import matplotlib" 2> /dev/null; then
  echo "cycle_moduli: plot part skipped: $py cannot import matplotlib (Debian: python3-matplotlib)"
else
  "$py" "$root/tools/plot/plot_moduli.py" --out "$tmp/fig" D="$tmp/cyc"
  [ -s "$tmp/fig/moduli_vs_pressure.png" ] || fail "no figure"
  # The per-level CSV (docs/bench's files) gives the same table as the directory it came from.
  "$py" "$root/tools/plot/plot_moduli.py" --csv "$tmp/joined.csv" D="$tmp/cyc"
  "$py" "$root/tools/plot/plot_moduli.py" --table D="$tmp/cyc" > "$tmp/from_dir.md"
  "$py" "$root/tools/plot/plot_moduli.py" --table D="$tmp/joined.csv" > "$tmp/from_csv.md"
  [ "$(grep -c '^| D |' "$tmp/from_dir.md")" -ge 2 ] || fail "no rigid level in the table"
  cmp -s "$tmp/from_dir.md" "$tmp/from_csv.md" || fail "the CSV's table differs from the directory's"
fi
echo ok
