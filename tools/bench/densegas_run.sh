#!/bin/bash
# D's density against the density of the initial gas (docs/validation.md, "The gas density
# and D's density"): protocol D at 1 kPa, n = 1000, seeds 1-3, from gases at rest at
# Phi0 = 0.35, 0.40, 0.425, 0.45, 0.475 and 0.50. On core 1. Resumes: a finished state is skipped.
# Usage: [GRANPACK=build/granpack] tools/bench/densegas_run.sh [OUTDIR=runs/densegas]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/densegas}
mkdir -p "$OUT" && cd "$OUT"
for phi in 0.45 0.50 0.40 0.35 0.425 0.475; do
  for seed in 1 2 3; do
    f=D1k-phi$phi-s$seed
    [ -f $f.json ] && grep -q '"phi"' $f.json && continue
    taskset -c 1 "$GP" prepare --protocol D --n 1000 --seed $seed --pressure 1e3 --phi0 $phi -o $f.gps --json -q > $f.json 2> $f.log
  done
done
echo done
