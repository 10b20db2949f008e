#!/bin/bash
# D from 1 kPa (n = 1000, the three states of run_D.sh), unloading at I <= 1e-5 as the
# paper, but with the cell's contraction on the way down bounded at 1e-3 only (the
# paper's compression bound): do the collapses of the symmetric 1e-5 bound go away, and
# how much does D compact over the cycle then (paper: slightly)?
GP=/work/main/runs/bin/gp_ctr
cd /work/main/runs/idown
for k in 0 1 2; do
  $GP cycle D1k-i4/sample-$k/initial.gps --pmax 1e8 --imax-down 1e-5 --imax-down-contraction 1e-3 \
    -q -o D1k-i5c/sample-$k || echo "sample $k exit $?"
done
echo done
