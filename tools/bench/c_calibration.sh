#!/usr/bin/env bash
# One protocol C trial at n = 1000 for the calibration of docs/validation.md ("C at
# n = 1000"): the taps given as prepare options, applied to an A state made once with
#   granpack prepare --protocol A --n $N --seed $SEED --pressure $P -o A_STATE
# (the A stage of `prepare --protocol C` with the same n, seed and P). The trial's C
# preparation is seeded at its tap 1 through the resume record (its first tap starts from
# that equilibrium, as it would after a checkpoint), so the A stage runs once for every
# trial. Appends label, options, Phi, z*, x0, the taps' DEM steps and wall time to CSV.
# Usage: tools/bench/c_calibration.sh A_STATE OUTDIR CSV LABEL [prepare options...]
# Environment: GRANPACK (default build/granpack of this checkout), N (1000), SEED (1),
#              P (1e4), NICE (10).
set -euo pipefail
checkout=$(cd "$(dirname "$0")/../.." && pwd)
GP=${GRANPACK:-$checkout/build/granpack}
A_STATE=${1:?usage: c_calibration.sh A_STATE OUTDIR CSV LABEL [prepare options...]}
OUTDIR=${2:?} CSV=${3:?} LABEL=${4:?}
shift 4
N=${N:-1000} SEED=${SEED:-1} P=${P:-1e4} NICE=${NICE:-10}
mkdir -p "$OUTDIR"
out="$OUTDIR/$LABEL.gps"
common=(prepare --protocol C --n "$N" --seed "$SEED" --pressure "$P" "$@" -q -o "$out")
rm -f "$out" "$out.resume.json"
# A one-step run writes the record of exactly these parameters (exit 3: not converged).
"$GP" "${common[@]}" --max-steps 1 > /dev/null || [ $? -eq 3 ]
python3 - "$out.resume.json" "$A_STATE" <<'PY'
import json, os, shutil, sys
record, a_state = sys.argv[1], sys.argv[2]
r = json.load(open(record))
r.update(termination="running", message="checkpoint", steps=0, wall_seconds=0.0,
         stage={"tap": 1, "phase": "start", "agitation_steps": 0})
shutil.copyfile(a_state, os.path.join(os.path.dirname(record), r["state"]))
json.dump(r, open(record, "w"), indent=2)
PY
nice -n "$NICE" "$GP" "${common[@]}" --json > "$out.json" || true
[ -s "$CSV" ] || echo "label,options,phi,z_star,x0,tap_steps,wall_seconds,equilibrium" > "$CSV"
python3 - "$out.json" "$LABEL" "$*" >> "$CSV" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
r = j.get("report", j)
print(f'{sys.argv[2]},"{sys.argv[3]}",{r["phi"]:.5f},{r["z_star"]:.4f},{r["x0"]:.4f},'
      f'{j.get("steps", "")},{j.get("wall_seconds", "")},{r.get("equilibrium", "")}')
PY
tail -1 "$CSV"
