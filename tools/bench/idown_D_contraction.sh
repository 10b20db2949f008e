#!/bin/bash
# D from 1 kPa (n = 1000, the three states of idown_D.sh), unloading at I <= 1e-5 as the
# paper, the cell's contraction on the way down bounded at 1e-3 (the default): no collapse,
# and D's compaction over the cycle. Tables: docs/bench/unloading_bound/D1k-i5c-sample-K.csv.
# Usage: [GRANPACK=build/granpack] tools/bench/idown_D_contraction.sh [OUTDIR=runs/idown]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/idown}
mkdir -p "$OUT" && cd "$OUT"
for k in 0 1 2; do
  "$GP" cycle D1k-i4/sample-$k/initial.gps --pmax 1e8 --imax-down 1e-5 --imax-down-contraction 1e-3 \
    -q -o D1k-i5c/sample-$k || echo "sample $k exit $?"
done
echo done
