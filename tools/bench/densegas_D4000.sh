#!/bin/bash
# Table I's D row (docs/validation.md): protocol D, n = 4000, 1 kPa, five samples (seeds 1-5)
# from the gas at Phi0 = 0.45. On core 1. Resumes (ensemble keeps finished samples and resumes
# an interrupted one). Usage: [GRANPACK=build/granpack] tools/bench/densegas_D4000.sh [OUTDIR=runs/densegas]
set -euo pipefail
cd "$(dirname "$0")/../.."
GP=$(realpath "${GRANPACK:-build/granpack}")
OUT=${1:-runs/densegas}
mkdir -p "$OUT" && cd "$OUT"
for k in 0 1 2 3 4; do
  taskset -c 1 "$GP" ensemble --protocol D --n 4000 --sample $k --pressure 1e3 --pmax 1e3 --phi0 0.45 -q -o D4k-phi0.45
done
"$GP" aggregate D4k-phi0.45
echo done
