#!/usr/bin/env bash
# Wall time, CPU time and DEM steps of `prepare --protocol A|D` at n = 1000 and 4000,
# P = 10 kPa, seed 1 (docs/performance.md). Usage: tools/bench/prepare_timing.sh [OUTDIR]
# Writes OUTDIR/prepare_timing.csv (protocol,n,steps,wall_seconds,cpu_seconds,phi,z_star,x0).
# The gas is PHI0 (default 0.35: the runs/bench states that docs/performance.md and
# docs/validation.md were measured on); GP names another binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-runs/bench}
mkdir -p "$out"
csv="$out/prepare_timing.csv"
echo "protocol,n,steps,wall_seconds,cpu_seconds,phi,z_star,x0,equilibrium" > "$csv"
for n in ${SIZES:-1000 4000}; do
  for proto in A D; do
    json="$out/prepare-$proto-$n.json"
    /usr/bin/time -f "%U %S" -o "$out/time-$proto-$n.txt" \
      ${GP:-build/granpack} prepare --protocol "$proto" --n "$n" --seed 1 --pressure 1e4 \
      --phi0 "${PHI0:-0.35}" -o "$out/prepare-$proto-$n.gps" --json --quiet > "$json" || true
    cpu=$(awk '{print $1 + $2}' "$out/time-$proto-$n.txt")
    python3 - "$json" "$proto" "$n" "$cpu" >> "$csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]},{sys.argv[3]},{j['steps']},{j['wall_seconds']:.1f},{float(sys.argv[4]):.1f},"
      f"{j['phi']:.4f},{j['z_star']:.3f},{j['x0']:.4f},{j['equilibrium']}")
PY
  done
done
cat "$csv"
