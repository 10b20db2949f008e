#!/bin/bash
# C, n = 1000, five samples: the same prepared states cycled at I_down 1e-4 and 1e-5
# (docs/validation.md, "C's and D's compaction over a cycle"). Their cycle tables are kept as
# docs/bench/unloading_bound/C-i4-sample-K.csv and C-i5-sample-K.csv.
# The gas is the one of the documented runs, Phi0 = 0.35.
# Usage: [GRANPACK=build/granpack] tools/bench/idown_C.sh [OUTDIR=runs/idown]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/idown}
mkdir -p "$OUT" && cd "$OUT"
"$GP" ensemble --protocol C --n 1000 --samples 5 --jobs 1 --pressure 1e4 --pmax 1e8 --imax-down 1e-4 --phi0 0.35 -q -o C-i4
for k in 0 1 2 3 4; do
  "$GP" cycle C-i4/sample-$k/initial.gps --pmax 1e8 --imax-down 1e-5 -q -o C-i5/sample-$k || echo "sample $k exit $?"
done
echo done
