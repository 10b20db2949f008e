#!/usr/bin/env bash
# granpack cycle on a small disordered D packing: the table's columns and the summary's
# keys as documented (docs/cycle.md); a run resumed after its last levels were deleted,
# and one resumed after SIGINT, end with the same table as the uninterrupted run
# (wall_seconds apart); other parameters in the same directory are refused.
# Usage: cycle_resume.sh PATH/TO/granpack
set -euo pipefail
GP=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
table() { cut -d, -f1-15,17- "$1"; }  # without wall_seconds

"$GP" prepare --protocol D --n 150 --seed 3 --pressure 1e4 -o "$T/init.gps" -q > /dev/null
CYCLE=(cycle "$T/init.gps" --pmax 1e5 -q)

"$GP" "${CYCLE[@]}" --out "$T/full" > "$T/full.out"
grep -q "5 of 5 levels done (0 resumed)" "$T/full.out" || fail "first run: $(cat "$T/full.out")"
[ "$(head -1 "$T/full/cycle.csv")" = \
  "level,branch,pressure,kappa,phi,z,z_star,x0,Z2,M1,M2,w_tilde,Z53_tilde,max_force_residual,steps,wall_seconds,dem_steps,iterations,factorizations,krylov_iterations,newton_attempts,min_stress_ratio,next_switch_tol" ] \
  || fail "header: $(head -1 "$T/full/cycle.csv")"
[ "$(wc -l < "$T/full/cycle.csv")" -eq 6 ] || fail "expected 5 rows"
[ "$(cut -d, -f2 "$T/full/cycle.csv" | tr '\n' ' ')" = "branch up up up down down " ] \
  || fail "branches: $(cut -d, -f2 "$T/full/cycle.csv" | tr '\n' ' ')"
for k in 000 001 002 003 004; do
  [ -f "$T/full/states/level-$k.gps" ] || fail "missing states/level-$k.gps"
done
for key in format input parameters levels_total levels_done complete status message \
           total_steps total_wall_seconds initial top final delta_phi_cycle \
           input_digest p0 pmax factor imax_up imax_down mu solver collapses collapse_stress_ratio; do
  grep -q "\"$key\":" "$T/full/summary.json" || fail "summary.json has no key $key"
done
# No per-level arrays: they are the table's (the summary stays small).
for key in pressures branches; do
  ! grep -q "\"$key\":" "$T/full/summary.json" || fail "summary.json still has $key"
done
grep -q '"complete": true' "$T/full/summary.json" || fail "summary not complete"

# Resume after the last two levels were lost: a row deleted, a state file deleted.
cp -r "$T/full" "$T/cut"
head -n 5 "$T/full/cycle.csv" > "$T/cut/cycle.csv"
rm "$T/cut/states/level-003.gps"
"$GP" "${CYCLE[@]}" --out "$T/cut" > "$T/cut.out"
grep -q "(3 resumed)" "$T/cut.out" || fail "resume after deletion: $(cat "$T/cut.out")"
diff <(table "$T/full/cycle.csv") <(table "$T/cut/cycle.csv") > /dev/null \
  || fail "table after resume (deleted levels) differs"

# Resume after SIGINT in the middle of the run.
"$GP" "${CYCLE[@]}" --out "$T/int" > "$T/int.out" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  rows=$( [ -f "$T/int/cycle.csv" ] && wc -l < "$T/int/cycle.csv" || echo 0)
  [ "$rows" -ge 3 ] && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
kill -INT "$pid" 2> /dev/null || true
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 130 ] || [ "$rc" -eq 0 ] || fail "interrupted run exited $rc"
echo "interrupted run: exit $rc after $(($(wc -l < "$T/int/cycle.csv") - 1)) levels"
if [ "$rc" -eq 130 ]; then
  grep -q '"status": "interrupted"' "$T/int/summary.json" || fail "summary status not interrupted"
fi
"$GP" "${CYCLE[@]}" --out "$T/int" > "$T/int2.out"
grep -q "5 of 5 levels done" "$T/int2.out" || fail "resume after SIGINT: $(cat "$T/int2.out")"
diff <(table "$T/full/cycle.csv") <(table "$T/int/cycle.csv") > /dev/null \
  || fail "table after resume (SIGINT) differs"

# Other parameters in the same directory: refused with exit 1, table untouched.
rc=0
"$GP" "${CYCLE[@]}" --imax-down 1e-5 --out "$T/full" > /dev/null 2> "$T/refused.err" || rc=$?
[ "$rc" -eq 1 ] || fail "other parameters: exit $rc, expected 1"
grep -q "imax_down" "$T/refused.err" || fail "refusal does not name imax_down: $(cat "$T/refused.err")"
diff <(table "$T/full/cycle.csv") <(table "$T/cut/cycle.csv") > /dev/null || fail "table changed"
# --newton-log with auto: every level's Newton iterations on stderr, after its start line;
# the trace changes nothing (the same table as a run without it).
"$GP" cycle "$T/init.gps" --pmax 1e5 --solver auto --out "$T/auto" -q > /dev/null
"$GP" cycle "$T/init.gps" --pmax 1e5 --solver auto --newton-log --out "$T/auto-log" > /dev/null 2> "$T/auto-log.err"
[ "$(grep -c 'relaxing' "$T/auto-log.err")" -eq 5 ] || fail "--newton-log: not 5 level lines"
grep -q "^newton inc 1/1 it 0: |F| " "$T/auto-log.err" || fail "--newton-log: no Newton trace"
diff <(table "$T/auto/cycle.csv") <(table "$T/auto-log/cycle.csv") > /dev/null \
  || fail "--newton-log changed the table"
# Each level's cost columns: steps = dem_steps + iterations; auto runs Newton at every level.
awk -F, 'NR > 1 && !($15 == $17 + $18 && $18 >= 1 && $21 >= 1 && $19 >= 1) { bad = 1 }
         END { exit bad }' "$T/auto/cycle.csv" || fail "auto cost columns: $(cat "$T/auto/cycle.csv")"
# relax's Newton and auto options work on cycle too, are recorded in summary.json, and an
# auto directory resumed with another value is refused, the option named.
grep -q '"newton_tol": 1e-10' "$T/auto/summary.json" || fail "summary.json: newton_tol not recorded"
rc=0
"$GP" cycle "$T/init.gps" --pmax 1e5 --solver auto --newton-tol 1e-8 --out "$T/auto" -q \
  > /dev/null 2> "$T/auto-refused.err" || rc=$?
[ "$rc" -eq 1 ] || fail "other --newton-tol: exit $rc, expected 1"
grep -q "newton_tol" "$T/auto-refused.err" || fail "refusal does not name newton_tol: $(cat "$T/auto-refused.err")"
"$GP" cycle "$T/init.gps" --pmax 1e5 --solver auto --switch-tol 1e-3 --newton-tol 1e-8 \
  --out "$T/auto-tol" > /dev/null 2> "$T/auto-tol.err"
grep -q '"switch_tol": 0.001' "$T/auto-tol/summary.json" || fail "summary.json: switch_tol not recorded"
grep -q "auto: DEM [0-9]* steps to eps_F = 0.001 " "$T/auto-tol.err" \
  || fail "--switch-tol did not reach the first level: $(head -3 "$T/auto-tol.err")"
# A DEM directory resumes whatever the quasistatic options.
"$GP" "${CYCLE[@]}" --newton-tol 1e-8 --switch-tol 1e-3 --out "$T/full" > "$T/dem-again.out"
grep -q "(5 resumed)" "$T/dem-again.out" || fail "DEM resume with Newton options: $(cat "$T/dem-again.out")"
echo "cycle_resume: ok"
