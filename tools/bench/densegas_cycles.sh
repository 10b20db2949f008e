#!/bin/bash
# The D cycle from the paper-like D states (docs/validation.md, "C's and D's compaction over
# a cycle"): the three n = 1000 states of densegas_run.sh at Phi0 = 0.45, cycled
# 1 kPa -> 100 MPa -> 1 kPa with DEM (I <= 1e-3 up, 1e-4 down). On core 0. Resumes.
# Usage: [GRANPACK=build/granpack] tools/bench/densegas_cycles.sh [OUTDIR=runs/densegas]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/densegas}
mkdir -p "$OUT" && cd "$OUT"
for s in 1 2 3; do
  taskset -c 0 "$GP" cycle D1k-phi0.45-s$s.gps --pmax 1e8 --imax-down 1e-4 -q -o D1k-phi0.45-cycle/sample-$((s - 1))
done
echo done
