#!/bin/bash
# Speed against error at mu = 0, n = 4000 (issue 4's figure, all four solvers from the same
# start states): A and D at 10 kPa and 10 MPa, one sqrt(10) compression step each, DEM,
# DEM+Newton (auto: L-BFGS -> FIRE -> Newton at mu = 0), FIRE 2.0 and L-BFGS alone.
# The D states (assembled with mu = 0.3) are given mu = 0 for the step: their frictionless
# equilibrium is a large rearrangement, the hard case. Start states: runs/bench
# (tools/bench/prepare_timing.sh), runs/sve14/D4000_10MPa.gps (speed_vs_error_n4000.sh),
# and the A0 cycle's 10 MPa level, made here. Pinned to core 0 (core 1 of this VM is ~28 %
# slower). docs/performance.md cites its CSVs as docs/bench/speed_vs_error_*_mu0.csv.
# Usage: [GRANPACK=build/granpack] tools/bench/speed_vs_error_mu0.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
R=${1:-runs/sve0}
mkdir -p "$R"
[ -x "$R/gp" ] || cp "${GRANPACK:-build/granpack}" "$R/gp"   # a copy: a rebuild does not disturb the run
T="taskset -c 0"
if [ ! -f "$R/A0-10M/states/level-006.gps" ]; then
  # the A0 cycle up to 10 MPa; only its level 6 (10 MPa, loading) is used
  $T "$R/gp" cycle runs/bench/prepare-A-4000.gps --pmax 1e7 --mu 0 --solver auto -q -o "$R/A0-10M" &
  pid=$!
  while [ ! -f "$R/A0-10M/states/level-006.gps" ] && kill -0 $pid 2>/dev/null; do sleep 5; done
  sleep 2; kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true
fi
B="$T /usr/bin/python3 tools/bench/speed_vs_error.py --granpack $R/gp --mu 0 --solvers auto,lbfgs,fire,dem --tols 1e-4,1e-10 --dem-tols 1e-4 --budget 300 --dem-max-steps 600000"
[ -f "$R/sve_A0_4000_10MPa.csv" ] || $B --state "$R/A0-10M/states/level-006.gps" --pressure 3.16228e7 --label "A0 n=4000, 10 -> 31.6 MPa, mu=0" --out "$R/sve_A0_4000_10MPa"
[ -f "$R/sve_D0_4000_10MPa.csv" ] || $B --state runs/sve14/D4000_10MPa.gps --pressure 3.16228e7 --label "D n=4000 given mu=0, 10 -> 31.6 MPa" --out "$R/sve_D0_4000_10MPa"
[ -f "$R/sve_D0_4000_10kPa.csv" ] || $B --state runs/bench/prepare-D-4000.gps --pressure 31622.8 --label "D n=4000 given mu=0, 10 -> 31.6 kPa" --out "$R/sve_D0_4000_10kPa"
[ -f "$R/sve_A0_4000_10kPa.csv" ] || $B --state runs/bench/prepare-A-4000.gps --pressure 31622.8 --label "A0 n=4000, 10 -> 31.6 kPa, mu=0" --out "$R/sve_A0_4000_10kPa"
echo done
