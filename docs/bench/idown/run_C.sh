#!/bin/bash
# C, n = 1000, five samples: the same prepared states cycled at I_down 1e-4 and 1e-5
set -e
GP=/work/main/runs/bin/gp_6edf
D=/work/main/runs/idown
cd $D
/usr/bin/time -v $GP ensemble --protocol C --n 1000 --samples 5 --jobs 1 --pressure 1e4 --pmax 1e8 --imax-down 1e-4 -q -o C-i4 2> C-i4.time
for k in 0 1 2 3 4; do
  /usr/bin/time -v $GP cycle C-i4/sample-$k/initial.gps --pmax 1e8 --imax-down 1e-5 -q -o C-i5/sample-$k 2> C-i5-$k.time || echo "sample $k exit $?"
done
echo done
