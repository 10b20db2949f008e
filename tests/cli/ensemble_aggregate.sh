#!/usr/bin/env bash
# granpack ensemble / aggregate on tiny D samples: two samples in parallel workers, a third
# run alone with --sample (as a batch array job would), then aggregate over the three;
# mean.csv and prepare-mean.csv columns as documented (docs/cycle.md), means and standard
# deviations checked against the sample tables, a rerun resumes instead of recomputing.
# Usage: ensemble_aggregate.sh PATH/TO/granpack
set -euo pipefail
GP=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

ENS=(ensemble --protocol D --n 80 --seed 11 --pressure 1e4 --pmax 3.2e4 --factor 3.2 -q
     --out "$T/ens")
"$GP" "${ENS[@]}" --samples 2 --jobs 2 > "$T/run.out"
grep -q "2 samples with a cycle table (2 complete)" "$T/run.out" || fail "$(cat "$T/run.out")"
for k in 0 1; do
  for f in initial.gps prepare.json cycle.csv summary.json log.txt states/level-002.gps; do
    [ -e "$T/ens/sample-$k/$f" ] || fail "missing sample-$k/$f"
  done
done
grep -q '"seed": 11' "$T/ens/sample-0/prepare.json" || fail "sample 0 seed"
grep -q '"seed": 12' "$T/ens/sample-1/prepare.json" || fail "sample 1 seed"
[ "$(wc -l < "$T/ens/mean.csv")" -eq 4 ] || fail "mean.csv: expected 3 levels"

# The quasistatic options reach the worker processes' cycles (recorded in summary.json).
"$GP" ensemble --protocol D --n 80 --seed 11 --pressure 1e4 --pmax 3.2e4 --factor 3.2 -q \
  --out "$T/ens-auto" --samples 1 --jobs 1 --solver auto --newton-tol 1e-8 --switch-tol 3e-3 \
  > "$T/auto.out" || fail "ensemble --solver auto: $(cat "$T/auto.out")"
grep -q '"newton_tol": 1e-08' "$T/ens-auto/sample-0/summary.json" \
  || fail "worker did not get --newton-tol: $(grep newton_tol "$T/ens-auto/sample-0/summary.json")"
grep -q '"switch_tol": 0.003' "$T/ens-auto/sample-0/summary.json" \
  || fail "worker did not get --switch-tol"

# A third sample on its own, then aggregation over whatever exists.
"$GP" "${ENS[@]}" --sample 2 > /dev/null
"$GP" aggregate "$T/ens" > "$T/agg.out"
grep -q "3 samples with a cycle table (3 complete), 3 prepared; 3 levels" "$T/agg.out" \
  || fail "$(cat "$T/agg.out")"
head -1 "$T/ens/mean.csv" | grep -q \
  "^level,branch,pressure,samples,pressure_mean,pressure_sd,kappa_mean,kappa_sd,phi_mean,phi_sd,z_mean,z_sd,z_star_mean,z_star_sd,x0_mean,x0_sd,Z2_mean,Z2_sd,M1_mean,M1_sd,M2_mean,M2_sd,w_tilde_mean,w_tilde_sd,Z53_tilde_mean,Z53_tilde_sd,max_force_residual_mean,max_force_residual_sd,steps_mean,steps_sd,wall_seconds_mean,wall_seconds_sd,dem_steps_mean,dem_steps_sd,iterations_mean,iterations_sd,factorizations_mean,factorizations_sd,krylov_iterations_mean,krylov_iterations_sd,newton_attempts_mean,newton_attempts_sd,collapses$" \
  || fail "mean.csv header: $(head -1 "$T/ens/mean.csv")"
head -1 "$T/ens/prepare-mean.csv" | grep -q "^samples,pressure_mean,pressure_sd,kappa_mean,kappa_sd,phi_mean,phi_sd,z_mean,z_sd,z_star_mean,z_star_sd,x0_mean,x0_sd,Z2_mean,Z2_sd,M1_mean,M1_sd,M2_mean,M2_sd$" \
  || fail "prepare-mean.csv header: $(head -1 "$T/ens/prepare-mean.csv")"

# Level 1 (up, P = 3.2e4): samples = 3, phi mean and sd from the three tables.
expected=$(for k in 0 1 2; do sed -n 3p "$T/ens/sample-$k/cycle.csv" | cut -d, -f5; done |
  awk '{s += $1; q += $1 * $1; n++} END {m = s / n; printf "%.9f %.9f", m, sqrt((q - n * m * m) / (n - 1))}')
got=$(sed -n 3p "$T/ens/mean.csv" | awk -F, '{printf "%s %s %.9f %.9f", $3, $4, $9, $10}')
[ "$got" = "32000 3 $expected" ] || fail "level 1: got '$got', expected '32000 3 $expected'"

# Rerun: every sample is complete, nothing is recomputed, the tables stay.
cp "$T/ens/sample-0/cycle.csv" "$T/before.csv"
"$GP" "${ENS[@]}" --samples 3 --jobs 2 > "$T/rerun.out"
grep -q "(3 complete)" "$T/rerun.out" || fail "rerun: $(cat "$T/rerun.out")"
grep -q "cycle already complete" "$T/ens/sample-0/log.txt" || fail "sample 0 recomputed"
cmp -s "$T/before.csv" "$T/ens/sample-0/cycle.csv" || fail "sample 0 table changed"

# A sample folder of another series is refused by the aggregation.
mkdir -p "$T/ens/sample-9"
sed 's/^1,up,32000,/1,up,31622.7766017,/' "$T/ens/sample-0/cycle.csv" > "$T/ens/sample-9/cycle.csv"
rc=0
"$GP" aggregate "$T/ens" > /dev/null 2> "$T/bad.err" || rc=$?
[ "$rc" -eq 1 ] || fail "mixed series: exit $rc"
grep -q "disagree on level 1" "$T/bad.err" || fail "$(cat "$T/bad.err")"
echo "ensemble_aggregate: ok"
