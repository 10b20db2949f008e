#!/bin/bash
# After part 2 of run.sh (agitated, 1e-3 and 1e-4): C's unloading with the contraction
# bounded apart (does C's compaction over a cycle change?), then the D preparation at
# I <= 1e-4, then the agitated 1e-5 run of sample 0.
set -u
O=/work/main/runs/slowjam
cd $O
while [ ! -s D1k-s2-d0.005-i1e-4-a1.json ]; do sleep 20; done
pkill -f docs/bench/slowjam/run.sh; sleep 1; pkill -f "D1k-s0-d0.005-i1e-5-a1"
GP=/work/main/runs/bin/gp_ctr
cd /work/main/runs/idown
[ -s C-i4c/sample-0/summary.json ] && grep -q '"complete": true' C-i4c/sample-0/summary.json || \
  $GP cycle C-i4/sample-0/initial.gps --pmax 1e8 --imax-down 1e-4 --imax-down-contraction 1e-3 -q -o C-i4c/sample-0
cd $O
[ -s D1k-s1-prep-i1e-4.json ] || $GP prepare --protocol D --n 1000 --seed 1 --pressure 1e3 --imax 1e-4 \
  --max-steps 100000000 -o D1k-s1-prep-i1e-4.gps --json > D1k-s1-prep-i1e-4.json.part 2> D1k-s1-prep-i1e-4.log \
  && mv D1k-s1-prep-i1e-4.json.part D1k-s1-prep-i1e-4.json
f=D1k-s0-d0.005-i1e-5-a1
[ -s $f.json ] || $GP relax /work/main/runs/idown/D1k-i4/sample-0/initial.gps -p 1e3 --dilate 0.005 --agitate 1 \
  --imax 1e-5 --max-steps 50000000 -o $f.gps --json > $f.json.part 2> $f.log && mv $f.json.part $f.json
echo done
