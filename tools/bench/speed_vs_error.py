#!/usr/bin/env python3
"""Speed against error: max force residual (P a^2) against wall time, per solver.

For one start state and target pressure, each solver is run once per target tolerance
from the same start state; the point (wall seconds, reached max force residual) is
recorded. Solvers: dem (the paper's DEM, tolerance = eps_F), auto (DEM to --switch-tol,
then Newton to the tolerance), and, when mu = 0, fire and lbfgs (to the tolerance, with a
wall-time budget). Writes CSV (one row per run, with machine, commit and build context)
and a matplotlib PNG with one curve per solver.

  tools/bench/speed_vs_error.py --granpack build/granpack --state A4000_1e4.gps \
      --pressure 3.16e4 --label A-10kPa --out docs/figures/speed_vs_error_A_10kPa
"""
import argparse
import csv
import json
import os
import platform
import resource
import subprocess
import tempfile
import time


def run(granpack, state, pressure, solver, tol, mu, budget, dem_max_steps, extra):
    out = tempfile.NamedTemporaryFile(suffix=".gps", delete=False).name
    cmd = [granpack, "relax", state, "-p", str(pressure), "-o", out, "--json", "-q",
           "--solver", solver]
    if mu is not None:
        cmd += ["--mu", str(mu)]
    if solver == "dem":
        cmd += ["--tol-force", str(tol)]
    else:
        cmd += ["--newton-tol", str(tol), "--tol-force", str(max(tol, 1e-4))]
    if solver in ("fire", "lbfgs") and budget:
        cmd += ["--max-seconds", str(budget)]
    if solver == "dem" and dem_max_steps:
        cmd += ["--max-steps", str(dem_max_steps)]
    cmd += extra
    t0 = time.time()
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    # CPU time (user + system) of the run: steadier than wall time on a shared box.
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    os.unlink(out)
    try:
        j = json.loads(p.stdout)
    except json.JSONDecodeError:
        return {"solver": solver, "tol": tol, "wall": wall, "cpu": cpu, "residual": float("nan"),
                "stress_error": float("nan"), "termination": "error", "steps": 0,
                "iterations": 0, "factorizations": 0, "message": p.stderr[-200:]}
    return {"solver": solver, "tol": tol, "wall": j.get("solver_seconds", wall), "cpu": cpu,
            "residual": j["max_force_residual"], "stress_error": j["stress_error"],
            "termination": j["termination"], "steps": j["dem_steps"],
            "iterations": j["iterations"], "factorizations": j["factorizations"],
            "message": j["message"][:200]}


def context():
    def sh(*a):
        try:
            return subprocess.run(a, capture_output=True, text=True).stdout.strip()
        except OSError:
            return ""
    return {"machine": platform.node() + " " + platform.processor(),
            "cpus": os.cpu_count(), "commit": sh("git", "rev-parse", "--short", "HEAD"),
            "date": time.strftime("%Y-%m-%d %H:%M")}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--granpack", default="build/granpack")
    ap.add_argument("--state", required=True)
    ap.add_argument("--pressure", type=float, required=True)
    ap.add_argument("--label", required=True)
    ap.add_argument("--out", required=True, help="path without extension (.csv, .png)")
    ap.add_argument("--mu", type=float, default=None)
    ap.add_argument("--solvers", default="auto,dem,fire,lbfgs")
    ap.add_argument("--dem-tols", default="1e-2,1e-3,1e-4")
    ap.add_argument("--tols", default="1e-2,1e-4,1e-6,1e-8,1e-10")
    ap.add_argument("--budget", type=float, default=600.0,
                    help="wall-time budget of fire/lbfgs runs, s")
    ap.add_argument("--dem-max-steps", type=int, default=0,
                    help="step budget of dem runs (0: relax's default); a run out of "
                         "budget is plotted where it stopped")
    ap.add_argument("--from-csv", default=None,
                    help="only redraw the figure from an existing CSV of this script")
    a = ap.parse_args()
    rows = []
    ctx = context()
    if a.from_csv:
        with open(a.from_csv) as f:
            rows = [dict(r, wall=float(r["wall"]), residual=float(r["residual"]),
                         stress_error=float(r["stress_error"])) for r in csv.DictReader(f)]
        if rows:
            ctx = {"commit": rows[0].get("commit", "?"), "date": rows[0].get("date", "?")}
        plot(a, rows, ctx)
        return
    for solver in a.solvers.split(","):
        tols = a.dem_tols if solver == "dem" else a.tols
        for tol in [float(t) for t in tols.split(",")]:
            r = run(a.granpack, a.state, a.pressure, solver, tol, a.mu, a.budget, a.dem_max_steps, [])
            r.update(ctx)
            r["case"] = a.label
            rows.append(r)
            print(json.dumps(r), flush=True)
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    plot(a, rows, ctx)


def plot(a, rows, ctx):
    """Error = max(force residual in P a^2, relative stress error): a run whose forces are
    small but whose cell is far from P (L-BFGS failing) must not look accurate."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.2))
    names = {"dem": "DEM", "auto": "DEM+Newton", "fire": "FIRE 2.0", "lbfgs": "L-BFGS"}
    for solver in a.solvers.split(","):
        pts = sorted((r["wall"], max(r["residual"], r["stress_error"])) for r in rows
                     if r["solver"] == solver and r["residual"] == r["residual"])
        if pts:
            ax.loglog([p[0] for p in pts], [max(p[1], 1e-16) for p in pts], "o-",
                      label=names.get(solver, solver))
    ax.set_xlabel("wall time, s")
    ax.set_ylabel("max(force residual / P a$^2$, stress error)")
    ax.set_title(f"{a.label} ({ctx['commit']}, {ctx['date']})", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
