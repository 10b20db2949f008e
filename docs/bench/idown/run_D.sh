#!/bin/bash
# D from 1 kPa (the paper's D series), n = 1000, three samples: the same states at I_down 1e-4 and 1e-5
set -e
GP=/work/main/runs/bin/gp_6edf
D=/work/main/runs/idown
cd $D
/usr/bin/time -v $GP ensemble --protocol D --n 1000 --samples 3 --jobs 1 --pressure 1e3 --pmax 1e8 --imax-down 1e-4 -q -o D1k-i4 2> D1k-i4.time
for k in 0 1 2; do
  /usr/bin/time -v $GP cycle D1k-i4/sample-$k/initial.gps --pmax 1e8 --imax-down 1e-5 -q -o D1k-i5/sample-$k 2> D1k-i5-$k.time || echo "sample $k exit $?"
done
echo done
