#!/bin/bash
# Speed against error at n = 4000 (issue 4): A and D at 10 kPa and 10 MPa, mu = 0.3, one
# sqrt(10) compression step each, DEM against DEM + Newton. Tolerances: TOLS (auto, default
# 1e-4,1e-7,1e-10) and DEM_TOLS (default 1e-3,1e-4), e.g. TOLS=1e-10 DEM_TOLS=1e-4 for one
# point each.
# Needs the start states of tools/bench/prepare_timing.sh (runs/bench) and the A cycle of
# docs/validation.md (runs/val/A4000). Usage: tools/bench/speed_vs_error_n4000.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
R=${1:-runs/sve4000}
mkdir -p "$R"
cp build/granpack "$R/gp"   # a copy: rebuilding during the run does not disturb it
B="/usr/bin/python3 tools/bench/speed_vs_error.py --granpack $R/gp --solvers auto,dem --tols ${TOLS:-1e-4,1e-7,1e-10} --dem-tols ${DEM_TOLS:-1e-3,1e-4}"
$B --state runs/bench/prepare-D-4000.gps --pressure 31622.8 --label "D n=4000, 10 -> 31.6 kPa, mu=0.3" --out "$R/sve_D4000_10kPa"
$B --state runs/bench/prepare-A-4000.gps --mu 0.3 --pressure 31622.8 --label "A n=4000, 10 -> 31.6 kPa, mu=0.3" --out "$R/sve_A4000_10kPa"
$B --state runs/val/A4000/states/level-006.gps --mu 0.3 --pressure 3.16228e7 --label "A n=4000, 10 -> 31.6 MPa, mu=0.3" --out "$R/sve_A4000_10MPa"
"$R/gp" relax runs/bench/prepare-D-4000.gps -p 1e7 -o "$R/D4000_10MPa.gps" -q
$B --state "$R/D4000_10MPa.gps" --pressure 3.16228e7 --label "D n=4000, 10 -> 31.6 MPa, mu=0.3" --out "$R/sve_D4000_10MPa"
