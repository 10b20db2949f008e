#!/bin/bash
# Does the gas density that gives the paper's D change A and B? Protocols A (10 kPa) and
# B (1 kPa), n = 1000, seeds 1-3, from gases at rest at Phi0 = 0.35 and 0.45
# (docs/validation.md, "The gas density and D's density"). On core 1. Resumes.
# Usage: [GRANPACK=build/granpack] tools/bench/densegas_AB.sh [OUTDIR=runs/densegas]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/densegas}
mkdir -p "$OUT" && cd "$OUT"
for prot in A B; do
  P=1e4; [ $prot = B ] && P=1e3
  for phi in 0.45 0.35; do
    for seed in 1 2 3; do
      f=$prot-1k-phi$phi-s$seed
      [ -f $f.json ] && grep -q '"phi"' $f.json && continue
      taskset -c 1 "$GP" prepare --protocol $prot --n 1000 --seed $seed --pressure $P --phi0 $phi -o $f.gps --json -q > $f.json 2> $f.log
    done
  done
done
echo done
