#!/bin/bash
# C, n = 1000, samples 0-2 of idown_C.sh at the loading bound I_up 1e-4 instead of 1e-3: is
# C's compaction over a cycle made by the loading rate? (docs/bench/unloading_bound/C-up4-sample-K.csv)
# Usage: [GRANPACK=build/granpack] tools/bench/idown_C_iup.sh [OUTDIR=runs/idown]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/idown}
mkdir -p "$OUT" && cd "$OUT"
for k in 0 1 2; do
  "$GP" cycle C-i4/sample-$k/initial.gps --pmax 1e8 --imax-up 1e-4 --imax-down 1e-4 -q -o C-up4/sample-$k || echo "sample $k exit $?"
done
echo done
