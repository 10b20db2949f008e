#!/bin/bash
# D from 1 kPa (the paper's D series), n = 1000, three samples: the same states at I_down 1e-4
# and at 1e-5 on both directions of the cell's motion (the collapses of docs/validation.md).
# Tables: docs/bench/unloading_bound/D1k-i4-sample-K.csv, D1k-i5-sample-K.csv.
# The gas is the one of the documented runs, Phi0 = 0.35.
# Usage: [GRANPACK=build/granpack] tools/bench/idown_D.sh [OUTDIR=runs/idown]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/idown}
mkdir -p "$OUT" && cd "$OUT"
"$GP" ensemble --protocol D --n 1000 --samples 3 --jobs 1 --pressure 1e3 --pmax 1e8 --imax-down 1e-4 --phi0 0.35 -q -o D1k-i4
for k in 0 1 2; do
  "$GP" cycle D1k-i4/sample-$k/initial.gps --pmax 1e8 --imax-down 1e-5 --imax-down-contraction 1e-5 -q -o D1k-i5/sample-$k || echo "sample $k exit $?"
done
echo done
