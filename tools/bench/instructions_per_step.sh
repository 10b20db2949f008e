#!/usr/bin/env bash
# Instructions per particle-step of the DEM, counted by callgrind: a figure that does not
# depend on what else the machine runs (a shared box's wall time does), for comparing two
# binaries on the same state. Each binary runs STEPS steps and 0 steps (start-up, reading,
# writing), and the difference is divided by n * STEPS.
# CACHE=1 adds callgrind's cache simulation and the data misses per particle-step of a
# 48 KiB 12-way L1 and of a 1 MiB 16-way last level standing for one core's L2 (the
# memory locality that instruction counts do not see; this machine's L3 is shared).
# EXTRA="--opt value" is passed to `granpack relax` (e.g. EXTRA="--renumber-min-grains 0").
# Usage: tools/bench/instructions_per_step.sh STATE.gps PRESSURE STEPS BINARY...
set -euo pipefail
state=$1 pressure=$2 steps=$3
shift 3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
sim=()
if [ "${CACHE:-0}" = 1 ]; then sim=(--cache-sim=yes --D1=49152,12,64 --LL=1048576,16,64); fi
read -r -a extra <<< "${EXTRA:-}"
count() {  # binary steps -> "Ir D1 misses LL misses" (the last two 0 without CACHE=1)
  valgrind --tool=callgrind "${sim[@]}" --callgrind-out-file="$T/cg.out" "$1" relax "$state" \
    --pressure "$pressure" --tol-force 1e-30 --tol-energy 1e-30 --max-steps "$2" "${extra[@]}" \
    -o "$T/out.gps" --quiet > /dev/null 2> "$T/cg.err" || true
  awk '/^events:/ {for (i = 2; i <= NF; ++i) col[$i] = i}
       /^summary:/ {d1 = ("D1mr" in col) ? $col["D1mr"] + $col["D1mw"] : 0
                    ll = ("DLmr" in col) ? $col["DLmr"] + $col["DLmw"] : 0
                    print $col["Ir"], d1, ll; exit}' "$T/cg.out"
}
n=$(grep -m1 -o "^grains [0-9]*" "$state" | awk '{print $2}')
for bin in "$@"; do
  read -r full_ir full_d1 full_ll < <(count "$bin" "$steps")
  read -r start_ir start_d1 start_ll < <(count "$bin" 0)
  python3 - "$bin" "$n" "$steps" "$full_ir" "$start_ir" "$full_d1" "$start_d1" "$full_ll" "$start_ll" "${CACHE:-0}" <<'PY'
import sys
b, n, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
fi, si, fd, sd, fl, sl = map(int, sys.argv[4:10])
per = lambda full, start: round((full - start) / (n * steps), 2)
line = f"{b}: n={n} steps={steps} instructions/particle-step {per(fi, si):.1f}"
if sys.argv[10] == "1":
    line += f" L1d-misses/particle-step {per(fd, sd)} L2(1MiB)-misses/particle-step {per(fl, sl)}"
print(line)
PY
done
