#!/usr/bin/env bash
# Instructions per particle-step of the DEM, counted by callgrind: a figure that does not
# depend on what else the machine runs (a shared box's wall time does), for comparing two
# binaries on the same state. Each binary runs STEPS steps and 0 steps (start-up, reading,
# writing), and the difference is divided by n * STEPS.
# Usage: tools/bench/instructions_per_step.sh STATE.gps PRESSURE STEPS BINARY...
set -euo pipefail
state=$1 pressure=$2 steps=$3
shift 3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
count() {  # binary steps -> instructions
  valgrind --tool=callgrind --callgrind-out-file="$T/cg.out" "$1" relax "$state" \
    --pressure "$pressure" --tol-force 1e-30 --tol-energy 1e-30 --max-steps "$2" \
    -o "$T/out.gps" --quiet > /dev/null 2> "$T/cg.err" || true
  grep -m1 "^summary:" "$T/cg.out" | awk '{print $2}'
}
n=$(grep -m1 -o "^grains [0-9]*" "$state" | awk '{print $2}')
for bin in "$@"; do
  full=$(count "$bin" "$steps")
  start=$(count "$bin" 0)
  python3 -c "print('$bin: n=$n steps=$steps instructions/particle-step', round(($full - $start) / ($n * $steps), 1))"
done
