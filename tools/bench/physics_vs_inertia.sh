#!/bin/bash
# Physics against I (issue 4): Phi, z*, x0 after one sqrt(10) compression step and one
# sqrt(10) decompression step, by DEM at I_max = 1e-2, 1e-3, 1e-4 and by the quasistatic
# solver (Newton, incremental friction). Usage:
#   tools/bench/physics_vs_inertia.sh START.gps P0 OUTDIR      (START in equilibrium at P0)
#   MU=0.3 tools/bench/physics_vs_inertia.sh ...                  (friction for the steps;
#                                                                   default: the state's)
# Writes OUTDIR/physics_vs_inertia.csv: step,solver,imax,phi,z_star,x0,max_force_residual,dem_steps,iterations,seconds
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$1; p0=$2; out=$3
mkdir -p "$out"
cp build/granpack "$out/gp"
gp="$out/gp"
mu=()
[ -n "${MU:-}" ] && mu=(--mu "$MU")
p1=$(python3 -c "print($p0 * 10 ** 0.5)")
csv="$out/physics_vs_inertia.csv"
echo "step,solver,imax,phi,z_star,x0,max_force_residual,dem_steps,iterations,seconds" > "$csv"
row() {  # step solver imax json
  python3 - "$@" >> "$csv" <<'PY'
import json, sys
step, solver, imax, path = sys.argv[1:5]
j = json.load(open(path))
print(",".join(str(v) for v in [step, solver, imax, j["phi"], j["z_star"], j["x0"],
      j["max_force_residual"], j["dem_steps"], j["iterations"], j["solver_seconds"]]))
PY
}
# The compressed state every decompression starts from: DEM at the paper's I_up = 1e-3.
"$gp" relax "$start" "${mu[@]}" -p "$p1" --imax 1e-3 -o "$out/up-ref.gps" --json -q > "$out/up-ref.json"
for imax in 1e-2 1e-3 1e-4; do
  "$gp" relax "$start" "${mu[@]}" -p "$p1" --imax $imax -o "$out/up-$imax.gps" --json -q > "$out/up-$imax.json"
  row up dem $imax "$out/up-$imax.json"
  "$gp" relax "$out/up-ref.gps" "${mu[@]}" -p "$p0" --imax $imax -o "$out/down-$imax.gps" --json -q > "$out/down-$imax.json"
  row down dem $imax "$out/down-$imax.json"
done
"$gp" relax "$start" "${mu[@]}" -p "$p1" --solver newton --newton-tol 1e-8 -o "$out/up-qs.gps" --json -q > "$out/up-qs.json" || true
row up newton 0 "$out/up-qs.json"
"$gp" relax "$out/up-ref.gps" "${mu[@]}" -p "$p0" --solver newton --newton-tol 1e-8 -o "$out/down-qs.gps" --json -q > "$out/down-qs.json" || true
row down newton 0 "$out/down-qs.json"
cat "$csv"
