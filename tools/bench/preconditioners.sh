#!/bin/bash
# The GMRES preconditioner of the frictional Newton systems (--preconditioner sym,
# slip-free, completed) over the levels of a pressure cycle (docs/performance.md,
# "Preconditioner of the frictional systems"): from each level's state, `relax --solver
# auto` to the next level's pressure, once per preconditioner; one CSV row per run with
# Newton iterations, factorisations, GMRES iterations, final force residual and seconds.
# Usage: tools/bench/preconditioners.sh GRANPACK CYCLE_DIR OUT.csv [extra relax options]
#   PCS="sym slip-free completed" (default) picks the preconditioners; PYTHON the
#   interpreter (default /usr/bin/python3, Debian's, which setup.sh equips).
set -euo pipefail
GP=$1; C=$2; OUT=$3; shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "level,p_from,p_to,pc,newton_its,factorizations,krylov,resid,newton_s,fact_s,total_s,msg" > "$OUT"
mapfile -t P < <(tail -n +2 "$C/cycle.csv" | cut -d, -f3)
for ((i = 0; i < ${#P[@]} - 1; i++)); do
  s=$(printf "%s/states/level-%03d.gps" "$C" "$i")
  for pc in ${PCS:-sym slip-free completed}; do
    "$GP" relax "$s" -p "${P[$((i + 1))]}" --solver auto --preconditioner "$pc" -o "$tmp/out.gps" \
      --json -q "$@" > "$tmp/out.json" 2> /dev/null || true
    "${PYTHON:-/usr/bin/python3}" - "$tmp/out.json" "$i" "${P[$i]}" "${P[$((i + 1))]}" "$pc" >> "$OUT" <<'PY'
import json, sys
try:
    j = json.load(open(sys.argv[1]))
except (OSError, ValueError):  # the run failed before writing its result
    print(f"{sys.argv[2]},{sys.argv[3]},{sys.argv[4]},{sys.argv[5]},,,,,,,,\"no result\"")
    sys.exit(0)
s = j["seconds"]
msg = j["message"][:400].replace('"', "'")
print(f"{sys.argv[2]},{sys.argv[3]},{sys.argv[4]},{sys.argv[5]},{j['iterations']},{j['factorizations']},"
      f"{j['krylov_iterations']},{j['max_force_residual']:.2e},{s['newton']:.2f},"
      f"{s['newton_factorizations']:.2f},{j['solver_seconds']:.2f},\"{msg}\"")
PY
  done
done
