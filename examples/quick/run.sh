#!/usr/bin/env bash
# The quick demo: 500 glass beads (E = 70 GPa, nu = 0.3, mu = 0.3, a = 1 mm).
#  1. prepare by protocol D at 10 kPa (kappa ~ 39000), about 15 s;
#  2. compress one paper step (x sqrt(10)) to 31.6 kPa under I <= 1e-3;
#  3. analyse the result as JSON.
# Outputs go to runs/quick/ (override with OUT=...).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-runs/quick}
mkdir -p "$out"
gp=build/granpack
$gp prepare --protocol D --n 500 --seed 1 --pressure 1e4 -o "$out/D-10kPa.gps"
$gp relax "$out/D-10kPa.gps" --pressure 31623 --imax 1e-3 -o "$out/D-31kPa.gps"
$gp analyze "$out/D-31kPa.gps" --json
echo "states written to $out/ (native .gps; use -o x.xyz for extended XYZ)"
