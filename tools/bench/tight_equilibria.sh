#!/bin/bash
# Tight equilibria (issue 4, item 4): `relax --solver auto` to max force residual <= TOL P a^2
# and stress error <= TOL at 10 kPa, 1 MPa and 100 MPa, from the level states of a pressure
# cycle started at 10 kPa (levels 0, 4, 8 are 10 kPa, 1 MPa, 100 MPa):
#   - "same P": from the DEM equilibrium (eps_F = 1e-4) at that pressure;
#   - "step":   from the level below (P / sqrt(10)): DEM takes the step to eps_F = 1e-2
#               (--switch-tol), Newton finishes — auto from a DEM state at 1e-2.
# Usage: tools/bench/tight_equilibria.sh LABEL CYCLE_DIR OUTDIR [TOL]
# Appends rows to OUTDIR/tight_equilibria.csv:
#   label,case,pressure,start,max_force_residual,max_moment_residual,stress_error,dem_steps,iterations,newton_attempts,cpu_seconds,wall_seconds
set -euo pipefail
cd "$(dirname "$0")/../.."
label=$1; cycle=$2; out=$3; tol=${4:-1e-10}
mkdir -p "$out"
[ -x "$out/gp" ] || cp build/granpack "$out/gp"
gp="$out/gp"
csv="$out/tight_equilibria.csv"
[ -f "$csv" ] || echo "label,case,pressure,start,max_force_residual,max_moment_residual,stress_error,dem_steps,iterations,newton_attempts,cpu_seconds,wall_seconds" > "$csv"
run() {  # case pressure start_state
  local case=$1 p=$2 start=$3 tag="$label-$1-$2"
  [ -f "$start" ] || { echo "tight_equilibria: $start missing, skipped" >&2; return; }
  /usr/bin/time -f "%U %S" -o "$out/$tag.time" "$gp" relax "$start" -p "$p" --solver auto \
    --newton-tol "$tol" -o "$out/$tag.gps" --json -q > "$out/$tag.json" || true
  python3 - "$label" "$case" "$p" "$start" "$out/$tag.json" "$out/$tag.time" >> "$csv" <<'PY'
import json, sys
label, case, p, start, path, tpath = sys.argv[1:7]
j = json.load(open(path))
cpu = sum(float(x) for x in open(tpath).read().split()[-2:])
print(",".join(str(v) for v in [label, case, p, start, j["max_force_residual"], j["max_moment_residual"],
      j["stress_error"], j["dem_steps"], j["iterations"], j["newton_attempts"], round(cpu, 2),
      round(j["wall_seconds"], 2)]))
PY
  tail -1 "$csv"
}
s="$cycle/states"
run same 1e4 "$s/level-000.gps"
run same 1e6 "$s/level-004.gps"
run same 1e8 "$s/level-008.gps"
run step 1e6 "$s/level-003.gps"
run step 1e8 "$s/level-007.gps"
