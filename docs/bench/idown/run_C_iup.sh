#!/bin/bash
# C, n = 1000, samples 0-2 of run_C.sh: the loading bound I_up 1e-4 instead of 1e-3 (the
# unloading at 1e-4, the contraction at the default): is C's compaction over a cycle
# (+3.2e-4 against the paper's < 2e-4) made by the loading rate?
GP=/work/main/runs/bin/gp_44be
cd /work/main/runs/idown
for k in 0 1 2; do
  $GP cycle C-i4/sample-$k/initial.gps --pmax 1e8 --imax-up 1e-4 --imax-down 1e-4 -q -o C-up4/sample-$k || echo "sample $k exit $?"
done
echo done
