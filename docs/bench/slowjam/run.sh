#!/bin/bash
# D jammed from below: the three D states at 1 kPa (n = 1000, runs/idown/D1k-i4/sample-K,
# the paper's D series, docs/validation.md) dilated by 0.5 % (every contact open) and
# recompressed at 1 kPa under I <= 1e-2 ... 1e-5, the grains at rest (part 1) or shaken
# (--agitate 1, part 2); then D prepared from the gas at I <= 1e-4 (part 3).
# Run again, it skips what is done (a relax stopped half way starts over).
set -u
GP=/work/main/runs/bin/gp_86ab
S=/work/main/runs/idown/D1k-i4
O=/work/main/runs/slowjam
cd $O
run() {  # sample imax dilation agitation
  local k=$1 i=$2 d=$3 g=$4 f=D1k-s$1-d$3-i$2
  [ "$g" != 0 ] && f=$f-a$g
  [ -s $f.json ] && return
  $GP relax $S/sample-$k/initial.gps -p 1e3 --dilate $d --agitate $g --imax $i --max-steps 50000000 \
    -o $f.gps --json > $f.json.part 2> $f.log && mv $f.json.part $f.json
}
# part 1 (done 2026-12-21; 1e-5 for sample 0 only)
for i in 1e-2 1e-3 1e-4; do for k in 0 1 2; do run $k $i 0.005 0; done; done
run 0 1e-5 0.005 0
# part 2
for i in 1e-3 1e-4; do for k in 0 1 2; do run $k $i 0.005 1; done; done
run 0 1e-5 0.005 1
# part 3: the gas compressed at I <= 1e-4 (the default 1e-2 never binds; 1e-3 gave 0.5825)
[ -s D1k-s1-prep-i1e-4.json ] || $GP prepare --protocol D --n 1000 --seed 1 --pressure 1e3 --imax 1e-4 \
  --max-steps 100000000 -o D1k-s1-prep-i1e-4.gps --json > D1k-s1-prep-i1e-4.json.part 2> D1k-s1-prep-i1e-4.log \
  && mv D1k-s1-prep-i1e-4.json.part D1k-s1-prep-i1e-4.json
for k in 1 2; do run $k 1e-5 0.005 1; done
echo done
