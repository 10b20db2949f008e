#!/usr/bin/env bash
# Table I and the paper's cycles at its size, from the default commands (docs/validation.md):
# five samples (seeds 1-5) of A, B, C and D at n = 4000 with the default gas, then each
# sample's sqrt(10) cycle to 100 MPa, and A0 (the A states cycled with mu = 0). P0 is the
# paper's: 10 kPa for A and C, 1 kPa for B and D; I_down 1e-5 for D as in the paper.
# Stage 1 (Table I) prepares every sample first; stage 2 runs the cycles from those states.
# Everything checkpoints: run the same command again after an interruption and it resumes.
# Usage: tools/bench/table1_runs.sh RUNDIR [STAGE: prepare|cycle|all] [PROTOCOLS...]
# Environment: GRANPACK (default build/granpack), CORE (taskset core, default 1),
#              SAMPLES (default 5), N (default 4000).
set -euo pipefail
checkout=$(cd "$(dirname "$0")/../.." && pwd)
GP=${GRANPACK:-$checkout/build/granpack}
RUN=${1:?usage: table1_runs.sh RUNDIR [prepare|cycle|all] [PROTOCOLS...]}
STAGE=${2:-all}
shift $(( $# >= 2 ? 2 : 1 ))
[ $# -gt 0 ] && PROTOCOLS=("$@") || PROTOCOLS=(D A B C)
CORE=${CORE:-1}
SAMPLES=${SAMPLES:-5}
N=${N:-4000}
mkdir -p "$RUN"
run() { nice -n 19 taskset -c "$CORE" "$GP" "$@"; }
p0() { case $1 in A|C) echo 1e4 ;; *) echo 1e3 ;; esac; }
idown() { case $1 in D) echo 1e-5 ;; *) echo 1e-4 ;; esac; }

prepare_all() {
  for k in $(seq 0 $((SAMPLES - 1))); do
    for p in "${PROTOCOLS[@]}"; do
      run ensemble --protocol "$p" --n "$N" --seed 1 --sample "$k" --pressure "$(p0 "$p")" \
        --pmax "$(p0 "$p")" -q -o "$RUN/$p-table1" || echo "table1_runs: $p sample $k: exit $?" >&2
    done
  done
  for p in "${PROTOCOLS[@]}"; do "$GP" aggregate "$RUN/$p-table1"; done
}

# The cycle directory of series S starts from the Table I states (same preparation
# parameters: the ensemble reuses a converged prepare.json instead of preparing again).
cycle_all() {
  for k in $(seq 0 $((SAMPLES - 1))); do
    for p in "${PROTOCOLS[@]}"; do
      for series in "$p" $([ "$p" = A ] && echo A0); do
        mu=$([ "$series" = A0 ] && echo 0 || echo 0.3)
        from="$RUN/$p-table1/sample-$k" to="$RUN/$series-cycle/sample-$k"
        [ -s "$from/initial.gps" ] || continue
        mkdir -p "$to"
        [ -s "$to/initial.gps" ] || cp "$from/initial.gps" "$from/prepare.json" "$to/"
        run ensemble --protocol "$p" --n "$N" --seed 1 --sample "$k" --pressure "$(p0 "$p")" \
          --pmax 1e8 --imax-down "$(idown "$p")" --mu "$mu" -q -o "$RUN/$series-cycle" \
          || echo "table1_runs: $series cycle sample $k: exit $?" >&2
      done
    done
  done
  for d in "$RUN"/*-cycle; do "$GP" aggregate "$d"; done
}

case $STAGE in
  prepare) prepare_all ;;
  cycle) cycle_all ;;
  all) prepare_all; cycle_all ;;
  *) echo "table1_runs: unknown stage $STAGE (prepare, cycle or all)" >&2; exit 2 ;;
esac
