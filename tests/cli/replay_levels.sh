#!/usr/bin/env bash
# tools/bench/replay_levels.py replays each level of a cycle from the cycle's own state of
# the level before, with the cycle's parameters. Replayed with the binary that ran the
# cycle, every level must come out as the cycle's table has it: the same DEM steps, Newton
# and GMRES iterations, factorisations, attempts and Phi. The cycle runs with
# non-default quasistatic options (and auto carries its switch tolerance from level to
# level), so a parameter the replay does not pass on shows as a level that differs.
# Usage: replay_levels.sh PATH/TO/granpack
set -euo pipefail
GP=$1
HERE=$(cd "$(dirname "$0")" && pwd)
REPLAY=$HERE/../../tools/bench/replay_levels.py
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$GP" prepare --protocol D --n 150 --seed 3 --pressure 1e4 -o "$T/init.gps" -q > /dev/null
"$GP" cycle "$T/init.gps" --pmax 1e5 --solver auto --newton-rotation-bound 10 \
  --increments-per-decade 6 --preconditioner-refresh 15 -q --out "$T/cyc" > /dev/null
python3 "$REPLAY" --cycle "$T/cyc" --bin same="$GP" --out "$T/replay.csv" > "$T/replay.log"

python3 - "$T/cyc/cycle.csv" "$T/replay.csv" <<'PY'
import csv, sys
cycle = {r["level"]: r for r in csv.DictReader(open(sys.argv[1]))}
replay = list(csv.DictReader(open(sys.argv[2])))
assert len(replay) == len(cycle) == 5, (len(replay), len(cycle))
for r in replay:
    c = cycle[r["level"]]
    for key in ("dem_steps", "iterations", "factorizations", "krylov_iterations", "newton_attempts"):
        assert int(r[key]) == int(c[key]), f"level {r['level']}: {key} {r[key]} replayed, {c[key]} in the cycle"
    # the table prints Phi with 12 significant digits
    assert abs(float(r["phi"]) - float(c["phi"])) <= 1e-11, f"level {r['level']}: phi {r['phi']} vs {c['phi']}"
    assert float(r["max_force_residual"]) <= 1e-10, f"level {r['level']}: |F| {r['max_force_residual']}"
PY
grep -q "same: steps" "$T/replay.log" || fail "no totals line: $(cat "$T/replay.log")"

# The options given with --extra replace the cycle's: a switch tolerance of 1e-3 instead of
# the default 1e-2 is passed once (relax refuses an option given twice) and changes the DEM work.
python3 "$REPLAY" --cycle "$T/cyc" --bin same="$GP" --bin other="$GP" \
  --extra "other=--switch-tol 1e-3" --levels 1-4 --out "$T/other.csv" > "$T/other.log" \
  || fail "replay with --extra: $(tail -3 "$T/other.log")"
python3 - "$T/other.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
work = {}
for r in rows:
    work.setdefault(r["binary"], []).append((r["iterations"], r["krylov_iterations"], r["phi"]))
assert len(work["same"]) == len(work["other"]) == 4, work
assert work["same"] != work["other"], "--extra had no effect on any level"
PY
echo "ok"
