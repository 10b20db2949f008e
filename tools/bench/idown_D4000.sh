#!/bin/bash
# D from 1 kPa at n = 4000, one sample, unloading at I <= 1e-5 (the paper's bound; the
# contraction at 1e-3). Table: docs/bench/unloading_bound/D4k-i5c-sample-0.csv. Resumes.
# The gas is the one of the documented runs, Phi0 = 0.35.
# Usage: [GRANPACK=build/granpack] tools/bench/idown_D4000.sh [OUTDIR=runs/idown]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/idown}
mkdir -p "$OUT" && cd "$OUT"
"$GP" ensemble --protocol D --n 4000 --sample 0 --pressure 1e3 --pmax 1e8 --imax-down 1e-5 --imax-down-contraction 1e-3 --phi0 0.35 -q -o D4k-i5c
echo done
