#!/usr/bin/env bash
# granpack beside LAMMPS on the same packing (docs/performance.md, docs/state-format.md).
#
#   tools/bench/lammps_side_by_side.sh STATE [STEPS] [OUTDIR] [GRANPACK]
#
# 1. The contact law: the state goes to LAMMPS as a data file (granpack convert); LAMMPS's
#    pressure of the same positions (pair_style granular hertz/material + mindlin, the
#    kinetic term included) and its contact count beside granpack's.
# 2. DEM throughput, one core each, STEPS steps (default 5000) from the same state, with
#    LAMMPS's time step set to granpack's mean one: granpack's DEM (stress-controlled
#    cell), LAMMPS fix nve/sphere in a fixed box, and LAMMPS with fix press/berendsen (its
#    nearest to a stress-controlled cell), all pinned to core BENCH_CORE (default 0) when
#    taskset is there. Loop times (wall, the box otherwise idle) and
#    particle-steps per second; the ratios are against LAMMPS measured in the same run.
#
# Needs LAMMPS (Debian: apt-get install lammps; the binary is lmp). The project's tests do
# not. The damping differs in form (LAMMPS: Tsuji's, restitution coefficient 0.1;
# granpack: 0.98 of the critical normal damping); the cost per step does not depend on it.
set -euo pipefail
state=$1
steps=${2:-5000}
out=${3:-$(mktemp -d)}
gp=${4:-build/granpack}
command -v lmp > /dev/null || { echo "lmp not found: apt-get install lammps" >&2; exit 1; }
# Both programs' timed runs on the same core (BENCH_CORE, default 0): the cores of a VM
# need not be equally fast (this project's box: core 1 ~28 % slower, 2026-12-18), and
# unpinned runs would compare whichever cores they landed on.
pin=()
if command -v taskset > /dev/null; then pin=(taskset -c "${BENCH_CORE:-0}"); fi
mkdir -p "$out"
export OMP_NUM_THREADS=1

"$gp" convert "$state" "$out/state.data" -q
"$gp" analyze "$state" --json > "$out/granpack-analyze.json"
read -r E NU MU P < <(python3 - "$out/state.data" <<'PY'
import re, sys
t = open(sys.argv[1]).readline()
kv = dict(re.findall(r"(\w+) = ([^,]+)", t))
print(kv["young"], kv["poisson"], kv["friction"], kv["pressure"])
PY
)
# mu = 0 (A states): no tangential force, and LAMMPS's cheapest tangential model (no
# history), as granpack skips the tangential law then. Damping: tsuji's form, from a
# restitution coefficient of 0.1 (the second hertz/material argument).
if python3 -c "import sys; sys.exit(0 if float('$MU') > 0 else 1)"; then
  tangential="tangential mindlin NULL 0.0 $MU"
else
  tangential="tangential linear_nohistory 0.0 0.0"
fi
law="hertz/material $E 0.1 $NU $tangential damping tsuji"
setup="units si
atom_style sphere
boundary p p p
comm_modify vel yes
newton off
read_data $out/state.data
pair_style granular"
common="$setup
pair_coeff * * $law"

# 1. Forces of the same positions.
# (No damping here: the state's grains move, at ~1e-5 m/s.)
cat > "$out/in.check" <<LMP
$setup
pair_coeff * * hertz/material $E 0.0 $NU $tangential damping viscoelastic
neighbor 1e-6 bin
compute tt all temp
compute pa all pressure tt
compute cn all contact/atom
compute zs all reduce sum c_cn
thermo_style custom step c_pa c_pa[1] c_pa[2] c_pa[3] c_zs
thermo_modify format float %.15g
run 0
LMP
lmp -in "$out/in.check" -log "$out/log.check" -screen none
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
lines = open(f"{d}/log.check").read().splitlines()
k = next(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "c_pa"])
vals = [float(x) for x in lines[k + 1].split()]
g = json.load(open(f"{d}/granpack-analyze.json"))
touching = vals[5] / 2
print(f"pressure of the same positions: LAMMPS {vals[1]:.15g} Pa, granpack {g['pressure']:.15g} Pa, "
      f"relative difference {abs(vals[1] - g['pressure']) / g['pressure']:.1e}")
print(f"touching pairs: LAMMPS {touching:.0f}, granpack {g['touching']}")
json.dump({"lammps_pressure": vals[1], "granpack_pressure": g["pressure"],
           "lammps_stress": vals[2:5], "granpack_stress": g["stress"],
           "lammps_touching": touching, "granpack_touching": g["touching"]},
          open(f"{d}/check.json", "w"), indent=1)
PY

# 2. Throughput. granpack first (its mean time step sets LAMMPS's).
"${pin[@]}" "$gp" relax "$state" --pressure "$P" --solver dem --tol-force 1e-30 --tol-energy 1e-30 \
  --max-steps "$steps" --threads 1 -o "$out/granpack-after.gps" --json -q > "$out/granpack-dem.json" || true
read -r DT SKIN < <(python3 - "$out/granpack-dem.json" "$state" "$gp" <<'PY'
import json, math, subprocess, sys
j = json.load(open(sys.argv[1]))
a = json.load(open(sys.argv[1].replace("granpack-dem.json", "granpack-analyze.json")))
# mean diameter and mass from the data file (equal spheres in the paper's packings)
rows = []
with open(sys.argv[1].replace("granpack-dem.json", "state.data")) as f:
    for line in f:
        t = line.split()
        if len(t) >= 7 and t[1] == "1" and len(rows) < 10**7:
            try: rows.append((float(t[2]), float(t[3])))
            except ValueError: pass
d = sum(r[0] for r in rows) / len(rows)
rho = rows[0][1]
m = rho * math.pi * d**3 / 6
P = j["pressure"]
tau = math.sqrt(m / (d * P))
print(j["dem_simulated_time"] * tau / j["dem_steps"], 0.05 * d)
PY
)
for variant in nve berendsen; do
  if [ "$variant" = nve ]; then fix="fix 1 all nve/sphere"; else
    fix="fix 1 all nve/sphere
fix 2 all press/berendsen iso $P $P $(python3 -c "print(1000 * $DT)") modulus 1e9 dilate all"; fi
  cat > "$out/in.$variant" <<LMP
$common
neighbor $SKIN bin
neigh_modify delay 0 every 1 check yes
timestep $DT
$fix
thermo $steps
run $steps
LMP
  "${pin[@]}" lmp -in "$out/in.$variant" -log "$out/log.$variant" -screen none
done
python3 - "$out" "$steps" <<'PY'
import json, re, sys
d, steps = sys.argv[1], int(sys.argv[2])
g = json.load(open(f"{d}/granpack-dem.json"))
n = g["n"]
rows = [("granpack DEM (stress-controlled cell)", g["seconds"]["dem"], g["dem_steps"])]
for v, label in (("nve", "LAMMPS nve/sphere, fixed box"), ("berendsen", "LAMMPS nve/sphere + press/berendsen")):
    log = open(f"{d}/log.{v}").read()
    t = float(re.search(r"Loop time of ([0-9.eE+-]+) on", log).group(1))
    rows.append((label, t, steps))
base = rows[1][1] / rows[1][2]
print(f"n = {n}, {steps} steps, dt = {g['dem_simulated_time']:.4g} sqrt(m/(aP)) in all")
for label, t, s in rows:
    print(f"{label:42s} {t:8.2f} s  {n * s / t:.3e} particle-steps/s  {base / (t / s):.2f}x LAMMPS nve's speed")
json.dump({"n": n, "steps": steps, "rows": [{"run": l, "seconds": t, "steps": s} for l, t, s in rows]},
          open(f"{d}/throughput.json", "w"), indent=1)
PY
echo "files in $out"
