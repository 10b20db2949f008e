#!/bin/bash
# The paper's D at its size from a gas at Phi0 = 0.45 (docs/validation.md, "D from a dense
# gas"): protocol D, n = 4000, 1 kPa, five samples (seeds 1-5), as Table I. On core 1.
# Resumes (ensemble keeps finished samples and resumes an interrupted one).
GP=${GP:-/work/main/runs/bin/gp_mc3}
cd /work/main/runs/densegas
for k in 0 1 2 3 4; do
  taskset -c 1 $GP ensemble --protocol D --n 4000 --sample $k --pressure 1e3 --pmax 1e3 --phi0 0.45 -q -o D4k-phi0.45
done
$GP aggregate D4k-phi0.45
echo done
