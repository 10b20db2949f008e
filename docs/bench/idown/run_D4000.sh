#!/bin/bash
# D from 1 kPa at n = 4000 (the paper's size), one sample, unloading at I <= 1e-5 (the
# paper's bound, the contraction at 1e-3): the paper's D series. Resumes when run again.
GP=/work/main/runs/bin/gp_ctr
cd /work/main/runs/idown
$GP ensemble --protocol D --n 4000 --sample 0 --pressure 1e3 --pmax 1e8 --imax-down 1e-5 --imax-down-contraction 1e-3 -q -o D4k-i5c
echo "exit $?"
