#!/usr/bin/env bash
# One packing relaxed by LAMMPS on 2 MPI ranks from `granpack export-lammps`, brought back
# with `granpack convert` and checked by granpack's own analysis.
#
# The D state (n = 200, mu = 0.3, 10 kPa) is relaxed at 12 kPa under LAMMPS's stress control
# until in.relax's four criteria hold (eps_F = 1e-3, eps_E = 1e-6). Checked here:
# - LAMMPS says the four criteria held, and final.dump reads back (convert);
# - granpack's analysis of the returned state, on the forces LAMMPS's state implies: a dump
#   carries no tangential history, so granpack sees the normal forces of the positions
#   alone (the same as LAMMPS's to 1e-13, docs/state-format.md) with T = 0. Its force and
#   moment balance cannot hold (the grains are held by T too), nor the single diagonal
#   stresses (T enters them), but the mean stress tr(sigma)/3 can: T is perpendicular to
#   the branch vector, so it adds nothing to the trace. So |tr(sigma)/3 - P| / P < eps_F,
#   and the kinetic energy per grain < eps_E P a^3 (the velocities are in the dump);
# - the packing is the same one, a little denser (Phi up by less than 1e-3, same n).
# Installs Debian's lammps and openmpi-bin when missing (tools/apt_install.sh: root or sudo,
# and apt-get); skips with the reason when they cannot be installed (exit 77).
# Usage: lammps_export.sh PATH/TO/granpack
set -euo pipefail
GP=$1
DATA=$(cd "$(dirname "$0")/../data" && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: lammps_export: $*" >&2; exit 77; }

if ! command -v lmp > /dev/null || ! command -v mpirun > /dev/null; then
  bash "$(dirname "$0")/../../tools/apt_install.sh" lammps openmpi-bin ||
    skip "lmp or mpirun missing and apt-get cannot install lammps openmpi-bin (tools/apt_install.sh says why above)"
fi
mpi=(mpirun -np 2)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root --oversubscribe)

T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
P=12000
"$GP" export-lammps "$DATA/D-n200-seed9-10kPa.gps" --pressure "$P" -o "$T/run" \
  --tol-force 1e-3 --tol-energy 1e-6 --max-steps 400000 > "$T/export.out"
grep -q "200 grains" "$T/export.out" || fail "export: $(cat "$T/export.out")"
for f in data in.relax; do [ -s "$T/run/$f" ] || fail "no $f"; done
grep -q "^pair_coeff \* \* hertz/material 7e+10 0 0.3 tangential mindlin_rescale/force NULL 0.0 0.3 damping tsuji$" \
  "$T/run/in.relax" || fail "law: $(grep pair_coeff "$T/run/in.relax")"

(cd "$T/run" && OMP_NUM_THREADS=1 "${mpi[@]}" lmp -in in.relax -log log.lammps -screen none) \
  > "$T/mpirun.out" 2>&1 || fail "mpirun lmp: $(tail -20 "$T/mpirun.out"; tail -20 "$T/run/log.lammps")"
grep -q "^Loop time of .* on 2 procs" "$T/run/log.lammps" || fail "LAMMPS did not run on 2 ranks"
grep -q "^granpack: equilibrium reached at step [0-9]" "$T/run/log.lammps" ||
  fail "LAMMPS: $(grep 'granpack:' "$T/run/log.lammps")"
[ -s "$T/run/final.dump" ] || fail "no final.dump"

"$GP" convert "$T/run/final.dump" "$T/out.gps" --pressure "$P" --mu 0.3 -q
"$GP" analyze "$T/out.gps" --json --tol-force 1e-3 --tol-energy 1e-6 > "$T/out.json"
"$GP" analyze "$DATA/D-n200-seed9-10kPa.gps" --json > "$T/in.json"
python3 - "$T/in.json" "$T/out.json" "$P" <<'PY' || fail "granpack's analysis of the LAMMPS state"
import json, sys
a, b, P = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), float(sys.argv[3])
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok &= cond
check(b["n"] == 200, f"n = {b['n']}")
check(abs(b["pressure"] - P) / P < 1e-3, f"|tr(sigma)/3 - P|/P = {abs(b['pressure'] - P) / P:.2e} < 1e-3")
check(b["kinetic_energy"] < 1e-6, f"kinetic energy {b['kinetic_energy']:.2e} P a^3 < 1e-6")
check(0 < b["phi"] - a["phi"] < 1e-3, f"Phi {a['phi']:.6f} -> {b['phi']:.6f}")
check(b["touching"] > 0.9 * a["touching"], f"touching pairs {a['touching']} -> {b['touching']}")
sys.exit(0 if ok else 1)
PY
echo "lammps_export: ok ($(grep '^granpack: equilibrium' "$T/run/log.lammps"))"
