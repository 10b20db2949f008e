#!/usr/bin/env bash
# DEM throughput in particle-steps per second, one thread, on a dense equilibrium state
# at 10 kPa (docs/performance.md). The run is forced to continue (tolerances 1e-30) for a
# fixed number of steps. Usage: tools/bench/dem_throughput.sh STATE.gps [STEPS] [BINARY]
# (BINARY: default build/granpack; pin with taskset -c 1 and alternate two binaries to
# compare them).
set -euo pipefail
cd "$(dirname "$0")/../.."
state=$1
steps=${2:-20000}
binary=${3:-build/granpack}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/time -f "%U %S" -o "$tmp/time" \
  "$binary" relax "$state" --pressure 1e4 --tol-force 1e-30 --tol-energy 1e-30 \
  --max-steps "$steps" -o "$tmp/out.gps" --json --quiet > "$tmp/out.json" || true
python3 - "$tmp/out.json" "$tmp/time" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
cpu = sum(float(x) for x in open(sys.argv[2]).read().splitlines()[-1].split())
ps = j["n"] * j["steps"]
print(f"n={j['n']} steps={j['steps']} wall={j['wall_seconds']:.2f} s cpu={cpu:.2f} s "
      f"steps/s={j['steps'] / cpu:.1f} (cpu) "
      f"throughput={ps / j['wall_seconds']:.3e} particle-steps/s (wall), {ps / cpu:.3e} (cpu)")
PY
