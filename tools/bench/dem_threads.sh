#!/usr/bin/env bash
# DEM force-loop threads: wall time of a fixed number of DEM steps from STATE for 1, 2, ...
# threads, interleaved REPS times; prints the minimum per count and its ratio to 1 thread
# measured in the same run (docs/performance.md, "DEM threads").
# Usage: dem_threads.sh GRANPACK STATE [REPS=4] [STEPS=5000] [MAX_THREADS=nproc]
set -euo pipefail
GP=$1 STATE=$2 REPS=${3:-4} STEPS=${4:-5000} MAXT=${5:-$(nproc)}
P=$(awk '/^pressure/ {print $2; exit}' "$STATE")
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
for rep in $(seq 1 "$REPS"); do
  for th in $(seq 1 "$MAXT"); do
    s=$(date +%s.%N)
    "$GP" relax "$STATE" -p "$(python3 -c "print(float('${P:-1e4}') * 10 ** 0.5)")" --solver dem \
      --max-steps "$STEPS" --tol-force 1e-12 --threads "$th" -o "$T/out.gps" -q > /dev/null || true
    echo "$th $(python3 -c "print($(date +%s.%N) - $s)")"
  done
done | sort -n | awk '{if (!($1 in m) || $2 < m[$1]) m[$1] = $2} END {for (t in m) printf "threads %d  min wall %.3f s  speed-up %.2f\n", t, m[t], m[1] / m[t]}' | sort -k2 -n
