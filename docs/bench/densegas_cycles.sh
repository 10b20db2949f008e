#!/bin/bash
# The D cycle from the paper-like D states (docs/validation.md, "D from a dense gas"): the
# three n = 1000 states prepared from a gas at Phi0 = 0.45 (docs/bench/densegas_run.sh),
# cycled 1 kPa -> 100 MPa -> 1 kPa with DEM at the default bounds (I <= 1e-3 up, 1e-4
# down), as the D series of "The unloading bound" was. On core 0. Resumes.
GP=${GP:-/work/main/runs/bin/gp_mc3}
cd /work/main/runs/densegas
for s in 1 2 3; do
  taskset -c 0 $GP cycle D1k-phi0.45-s$s.gps --pmax 1e8 --imax-down 1e-4 -q -o D1k-phi0.45-cycle/sample-$((s - 1))
done
echo done
