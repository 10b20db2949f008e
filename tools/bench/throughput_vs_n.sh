#!/usr/bin/env bash
# DEM throughput against the number of grains, granpack beside LAMMPS (docs/performance.md,
# "DEM step against LAMMPS, by size").
#
#   tools/bench/throughput_vs_n.sh OUTDIR [TILES...]      (run from anywhere)
#
# 1. A base state of 4 000 grains at 100 kPa (protocol D, mu = 0.3: `granpack prepare`,
#    kept in OUTDIR/base.gps and reused) is tiled K x K x K (`granpack convert --tile K`):
#    K = 1 2 4 by default, i.e. n = 4 000, 32 000, 256 000. BASE=state.gps uses another.
# 2. For each n and mu = 0.3, 0: granpack's DEM (`relax --solver dem`, the cell free, forced
#    on with tolerances 1e-30 for STEPS = PARTICLE_STEPS / n steps, at least 200), then
#    LAMMPS on the same state with the same law (pair_style granular hertz/material,
#    mindlin_rescale/force, the tsuji damping of `granpack export-lammps`; at mu = 0 the
#    history-free linear_nohistory with zero stiffness, as granpack skips the tangential
#    law), the same time step (granpack's mean one over its run), the same skin (0.05 a,
#    checked every step), fix nve/sphere in the fixed box, the same number of steps.
#    Both on one thread, pinned to core BENCH_CORE (default 1) with taskset, under
#    /usr/bin/time -v for the peak resident memory and the CPU time; each run is repeated
#    with 0 steps, whose CPU time (reading, setting up, writing) is subtracted.
# 3. OUTDIR/throughput_vs_n.csv: n,code,mu,steps,loop_wall_s,particle_steps_per_s,
#    loop_cpu_s,particle_steps_per_cpu_s,peak_rss_mb,time_step_s,commit. loop_wall_s: the
#    DEM loop's wall time (granpack's `seconds.dem`, LAMMPS's "Loop time");
#    particle_steps_per_s = n steps / loop_wall_s. loop_cpu_s: the process's user + system
#    time less that of the 0-step run; particle_steps_per_cpu_s = n steps / loop_cpu_s, the
#    figure to read on a shared machine, where a run does not have its core to itself.
#    peak_rss_mb: the process's maximum resident set, files included.
#
# Needs LAMMPS (Debian: apt-get install lammps; the binary is lmp). GRANPACK names the
# binary (default build/granpack of this checkout).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$1
shift
tiles=("${@:-1 2 4}")
read -r -a tiles <<< "${tiles[*]}"
gp=${GRANPACK:-$root/build/granpack}
particle_steps=${PARTICLE_STEPS:-80000000}
core=${BENCH_CORE:-1}
command -v lmp > /dev/null || { echo "lmp not found: apt-get install lammps" >&2; exit 1; }
pin=()
if command -v taskset > /dev/null; then pin=(taskset -c "$core"); fi
export OMP_NUM_THREADS=1
mkdir -p "$out"
commit=$(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo unknown)
csv=$out/throughput_vs_n.csv
[ -s "$csv" ] || echo "n,code,mu,steps,loop_wall_s,particle_steps_per_s,loop_cpu_s,particle_steps_per_cpu_s,peak_rss_mb,time_step_s,commit" > "$csv"

if [ -n "${BASE:-}" ]; then
  cp "$BASE" "$out/base.gps"
elif [ ! -s "$out/base.gps" ]; then
  "$gp" prepare --protocol D --n 4000 --pressure 1e5 --phi0 0.5 --seed 1 --tol-force 1e-3 \
    -o "$out/base.gps" -q
fi

# cpu_s FILE, rss_mb FILE: user + system seconds and the peak resident set (MB) in the
# report of /usr/bin/time -v.
cpu_s() { awk -F': ' '/User time|System time/ {c += $2} END {printf "%.2f", c}' "$1"; }
rss_mb() { awk -F': ' '/Maximum resident set size/ {printf "%.1f", $2 / 1024}' "$1"; }
# row N CODE MU STEPS LOOP_WALL TIME_FILE ZERO_TIME_FILE DT: one CSV row.
row() {
  local cpu
  cpu=$(python3 -c "print(f'{$(cpu_s "$6") - $(cpu_s "$7"):.2f}')")
  echo "$1,$2,$3,$4,$5,$(python3 -c "print(f'{$1 * $4 / $5:.4g}')"),$cpu,$(python3 -c "print(f'{$1 * $4 / max($cpu, 1e-9):.4g}')"),$(rss_mb "$6"),$8,$commit" >> "$csv"
}
# granpack_relax TAG STEPS: the DEM run (0 steps: the setup and files alone).
granpack_relax() {
  /usr/bin/time -v -o "$out/$1.time" "${pin[@]}" "$gp" relax "$state" \
    --pressure "$P" --mu "$mu" --solver dem --tol-force 1e-30 --tol-energy 1e-30 \
    --max-steps "$2" --threads 1 -o "$out/$1.after.gps" --json -q > "$out/$1.json" || true
  rm -f "$out/$1.after.gps"
}

for k in "${tiles[@]}"; do
  state=$out/tile-$k.gps
  [ -s "$state" ] || "$gp" convert "$out/base.gps" "$state" --tile "$k" -q
  data=$out/tile-$k.data
  [ -s "$data" ] || "$gp" convert "$state" "$data" -q
  read -r n E NU P A M < <(python3 - "$data" <<'PY'
import math, re, sys
with open(sys.argv[1]) as f:
    title = f.readline()
    kv = dict(re.findall(r"(\w+) = ([^,]+)", title))
    d = rho = None; n = 0
    for line in f:
        t = line.split()
        if len(t) == 2 and t[1] == "atoms": n = int(t[0])
        if len(t) == 7 and d is None and t[1] == "1":
            try: d, rho = float(t[2]), float(t[3])
            except ValueError: pass
print(n, kv["young"], kv["poisson"], kv["pressure"], d, rho * math.pi * d**3 / 6)
PY
)
  steps=$(python3 -c "print(max(200, round($particle_steps / $n)))")
  # LAMMPS's tsuji restitution for granpack's zeta (0 above zeta = 0.5196: the closest).
  E_REST=$("$gp" export-lammps "$state" --pressure "$P" -o "$out/export-$k" > /dev/null &&
    awk '/^pair_coeff/ {print $6}' "$out/export-$k/in.relax")
  rm -f "$out/export-$k/data"
  for mu in 0.3 0; do
    tag=n$n-mu$mu
    granpack_relax "$tag.granpack" "$steps"
    granpack_relax "$tag.granpack0" 0
    read -r gsec gsteps dt < <(python3 - "$out/$tag.granpack.json" "$A" "$M" "$P" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
a, m, P = map(float, sys.argv[2:5])
tau = math.sqrt(m / (a * P))  # the reduced time unit sqrt(m/(aP))
print(j["seconds"]["dem"], j["dem_steps"], j["dem_simulated_time"] * tau / j["dem_steps"])
PY
)
    row "$n" granpack "$mu" "$gsteps" "$gsec" "$out/$tag.granpack.time" "$out/$tag.granpack0.time" "$dt"
    if python3 -c "import sys; sys.exit(0 if $mu > 0 else 1)"; then
      law="hertz/material $E $E_REST $NU tangential mindlin_rescale/force NULL 0.0 $mu damping tsuji"
    else
      law="hertz/material $E $E_REST $NU tangential linear_nohistory 0.0 0.0 damping tsuji"
    fi
    cat > "$out/$tag.in" <<LMP
units si
atom_style sphere
boundary p p p
newton off
comm_modify vel yes
read_data $data
pair_style granular
pair_coeff * * $law
neighbor $(python3 -c "print(0.05 * $A)") bin
neigh_modify delay 0 every 1 check yes
timestep $dt
fix 1 all nve/sphere
thermo $steps
run \${steps}
LMP
    for s in "$steps" 0; do
      /usr/bin/time -v -o "$out/$tag.lammps$s.time" "${pin[@]}" lmp -in "$out/$tag.in" \
        -var steps "$s" -log "$out/$tag.lammps$s.log" -screen none
    done
    lsec=$(awk '/^Loop time of/ {print $4}' "$out/$tag.lammps$steps.log")
    row "$n" lammps "$mu" "$steps" "$lsec" "$out/$tag.lammps$steps.time" "$out/$tag.lammps0.time" "$dt"
  done
done
cat "$csv"
