#!/usr/bin/env python3
"""Replay the levels of a pressure cycle with several binaries, from the same start states.

Two cycles of the same input part within a few levels: the DEM's unloading paths are
chaotic, and a final residual of 1e-11 instead of 1e-13 P a^2 at one level is enough to
send the next level's DEM elsewhere (docs/performance.md, "Comparing two binaries on a
cycle"). Comparing two solvers by their whole cycles then compares two realisations of
that chaos. This script compares them level by level instead: level k of the reference
cycle DIR is relaxed again from DIR's own state of level k - 1 (level 0 from DIR's input),
with the cycle's parameters (pressure, inertia bound of the branch, criteria, solver, and
for auto the switch tolerance the cycle carried into the level), once per binary, the
binaries interleaved per level. Every run of a level starts from the same bits, so the
work counts (DEM steps, Newton iterations, GMRES iterations, factorisations) are a paired,
deterministic comparison, and the seconds a paired one on a noisy box.

  tools/bench/replay_levels.py --cycle runs/A4000-auto --bin old=runs/bin/gp_old \\
      --bin new=build/granpack --out runs/replay-A4000.csv [--levels 1-8] [--core 0] \\
      [--callgrind] [--bin probe=build/granpack --extra "probe=--newton-divergence 3"]

--callgrind runs every relax under valgrind's callgrind and records the instructions it
executed (reading and writing the state included): a count the load of the machine does
not change, where the seconds of a shared box scatter.

Writes one CSV row per (level, binary) and prints per-binary totals and ratios to the
first binary.
"""
import argparse
import csv
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
import time


def level_list(text, n):
    if not text:
        return list(range(n))
    out = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out += list(range(int(a), int(b or a) + 1))
    return [k for k in out if 0 <= k < n]


# Quasistatic parameters of summary.json and the relax option that sets each
# (cycle_run.cpp, cycle_parameters: the fields' keywords, which are the options' names). A key that an older
# cycle did not record is not passed: the binary's default applies (an older binary may not
# know the option).
VALUE_OPTIONS = [("linear_solver", "--linear-solver"), ("preconditioner", "--preconditioner"),
                 ("preconditioner_refresh", "--preconditioner-refresh"),
                 ("newton_divergence", "--newton-divergence"),
                 ("newton_backbone_threshold", "--newton-backbone-threshold"),
                 ("newton_rotation_bound", "--newton-rotation-bound"),
                 ("increments_per_decade", "--increments-per-decade"),
                 ("auto_attempt_iterations", "--auto-attempt-iterations"),
                 ("auto_minimizer_tol", "--auto-minimizer-tol")]
# (key, the value that needs the flag, flag)
# Schema 2 (summary.json "schema": 2) records a negated flag by its own keyword; schema 1
# by the struct member it clears.
FLAG_OPTIONS = [("newton_unsettled", True, "--newton-unsettled"),
                ("exact_linear_solves", True, "--exact-linear-solves"),
                ("fresh_factors", True, "--fresh-factors"),
                ("double_precision_preconditioner", True, "--double-precision-preconditioner"),
                ("auto_dem_first", True, "--auto-dem-first"),
                ("inexact", False, "--exact-linear-solves"),
                ("single_precision_preconditioner", False, "--double-precision-preconditioner"),
                ("auto_minimizer_first", False, "--auto-dem-first")]
# DEM parameters a cycle records that relax cannot set: a cycle run with other values than
# these defaults cannot be replayed.
FIXED = {"check_interval": 10, "quench_free_grains": True}


def as_word(v):
    return v if isinstance(v, str) else repr(v)


def level_pressures(par):
    """The up pressures of the cycle, exactly as cycle_levels (pressure_cycle.cpp) plans
    them from p0, pmax and factor (the table prints them to 12 digits only)."""
    p0, pmax, factor = par["p0"], par["pmax"], par["factor"]
    up = [p0]
    if abs(pmax - p0) > 1e-9 * pmax:
        k = 1
        while True:
            p = p0 * math.pow(factor, k)
            if abs(p - pmax) <= 1e-3 * pmax or p > pmax:
                up.append(pmax)
                break
            up.append(p)
            k += 1
    return up + up[-2::-1]


def carried_tolerances(summary, rows):
    """auto's switch tolerance carried from each finished level: the table's
    next_switch_tol column, or summary.json's switch_tol array (schema 1 and 2)."""
    if rows and rows[0].get("next_switch_tol"):
        return [float(r["next_switch_tol"]) for r in rows]
    return summary.get("switch_tol", [])


def relax_args(summary, rows, k, start):
    """The relax command line of level k of the cycle (pressure_cycle.cpp, run_level), as
    (option, value or None) pairs after the leading words; rows: cycle.csv's."""
    par = summary["parameters"]
    for key, value in FIXED.items():
        if key in par and par[key] != value:
            sys.exit(f"the cycle ran with {key} = {par[key]}; relax sets only {value}: "
                     "it cannot be replayed")
    branch = rows[k]["branch"]
    head = ["relax", start, "-p", repr(level_pressures(par)[k]), "--json", "-q"]
    opts = [("--mu", repr(par["mu"])), ("--solver", par["solver"]),
            ("--imax", repr(par["imax_up"] if branch == "up" else par["imax_down"])),
            ("--tol-force", repr(par["tol_force"])), ("--tol-energy", repr(par["tol_energy"])),
            ("--dt-fraction", repr(par["dt_fraction"])), ("--skin", repr(par["skin"])),
            ("--cell-mass", repr(par["cell_mass"])), ("--cell-damping", repr(par["cell_damping"]))]
    if par["solver"] != "dem":
        opts.append(("--newton-tol", repr(par["newton_tol"])))
        opts += [(o, as_word(par[key])) for key, o in VALUE_OPTIONS if key in par]
        opts += [(o, None) for key, value, o in FLAG_OPTIONS if key in par and par[key] == value]
    if par["solver"] == "auto":
        base, energy = par.get("switch_tol", par.get("switch_tol_force")), par["switch_tol_energy"]
        tol = base
        carried = carried_tolerances(summary, rows)
        # The level after the top starts a branch: the base tolerance (cycle_run.cpp).
        carry = not par.get("fixed_switch_tol", not par.get("carry_switch_tol", True))
        if carry and k > 0 and k - 1 < len(carried) and \
                rows[k - 1]["branch"] == branch:
            tol = carried[k - 1]
        opts += [("--switch-tol", repr(tol)), ("--switch-tol-energy", repr(energy * tol / base))]
    return head, opts


def command_words(head, opts, extra):
    """head + opts + extra; an option that extra gives again is dropped from opts (relax
    takes each option once)."""
    given = {w.split("=", 1)[0] for w in extra if w.startswith("--")}
    words = list(head)
    for name, value in opts:
        if name in given:
            continue
        words += [name] if value is None else [name, value]
    return words + extra


def callgrind_instructions(profile):
    """The instructions (event Ir) of callgrind's profile file, which is then removed."""
    with open(profile) as f:
        for line in f:
            if line.startswith(("summary:", "totals:")):
                os.unlink(profile)
                return int(line.split()[1])
    sys.exit(f"{profile}: no instruction count")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycle", required=True, help="reference cycle directory (cycle.csv, summary.json, states/)")
    ap.add_argument("--bin", action="append", required=True, metavar="NAME=PATH",
                    help="a granpack binary to compare (repeat; the first is the baseline)")
    ap.add_argument("--extra", action="append", default=[], metavar="NAME=ARGS",
                    help="more relax arguments for binary NAME, e.g. \"probe=--newton-divergence 3\" "
                         "(the same PATH may be given under two names)")
    ap.add_argument("--levels", default="", help="levels to replay, e.g. 1-8,12 (default all)")
    ap.add_argument("--core", type=int, default=-1, help="pin every run to this core (taskset)")
    ap.add_argument("--callgrind", action="store_true",
                    help="run each relax under valgrind --tool=callgrind and record its instruction count")
    ap.add_argument("--out", required=True, help="CSV file, one row per level and binary")
    a = ap.parse_args()

    summary = json.load(open(os.path.join(a.cycle, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(a.cycle, "cycle.csv"))))
    bins = [b.split("=", 1) for b in a.bin]
    if any(len(b) != 2 for b in bins):
        sys.exit("--bin takes NAME=PATH")
    extra = {}
    for e in a.extra:
        name, _, args = e.partition("=")
        extra[name] = shlex.split(args)
    n = len(rows)
    fields = ["level", "branch", "pressure", "binary", "steps", "dem_steps", "iterations",
              "factorizations", "krylov_iterations", "newton_attempts", "max_force_residual",
              "phi", "solver_seconds", "wall", "instructions", "termination"]
    totals = {name: dict(steps=0, iterations=0, krylov=0, factorizations=0, seconds=0.0, above=0,
                         instructions=0)
              for name, _ in bins}
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for k in level_list(a.levels, n):
            start = summary["input"] if k == 0 else os.path.join(a.cycle, "states", f"level-{k - 1:03d}.gps")
            for name, path in bins:
                out = tempfile.NamedTemporaryFile(suffix=".gps", delete=False).name
                profile = out + ".callgrind"
                head, opts = relax_args(summary, rows, k, start)
                cmd = ([] if a.core < 0 else ["taskset", "-c", str(a.core)]) + \
                    (["valgrind", "--tool=callgrind", "--callgrind-out-file=" + profile] if a.callgrind else []) + \
                    [path] + command_words(head, opts, extra.get(name, [])) + ["-o", out]
                t0 = time.time()
                p = subprocess.run(cmd, capture_output=True, text=True)
                wall = time.time() - t0
                os.unlink(out)
                instructions = callgrind_instructions(profile) if a.callgrind else 0
                try:
                    j = json.loads(p.stdout)
                except json.JSONDecodeError:
                    sys.exit(f"level {k}, {name}: {' '.join(cmd)}\n{p.stderr[-500:]}")
                row = dict(level=k, branch=rows[k]["branch"], pressure=rows[k]["pressure"],
                           binary=name, steps=j["dem_steps"] + j["iterations"], dem_steps=j["dem_steps"],
                           iterations=j["iterations"], factorizations=j["factorizations"],
                           krylov_iterations=j.get("krylov_iterations", 0),
                           newton_attempts=j.get("newton_attempts", 0),
                           max_force_residual=j["max_force_residual"], phi=j["phi"],
                           solver_seconds=j["solver_seconds"], wall=round(wall, 3),
                           instructions=instructions, termination=j["termination"])
                w.writerow(row)
                f.flush()
                t = totals[name]
                t["steps"] += row["steps"]
                t["iterations"] += row["iterations"]
                t["krylov"] += row["krylov_iterations"]
                t["factorizations"] += row["factorizations"]
                t["seconds"] += row["solver_seconds"]
                t["instructions"] += instructions
                t["above"] += row["max_force_residual"] > float(summary["parameters"].get("newton_tol", 1e-10))
                counted = f", {instructions / 1e6:.1f} M instructions" if a.callgrind else ""
                print(f"level {k:2d} {name:>8}: {row['steps']:7d} steps ({row['iterations']} its, "
                      f"{row['krylov_iterations']} GMRES, {row['factorizations']} fact.), "
                      f"{row['solver_seconds']:.2f} s, |F| {row['max_force_residual']:.2e}{counted}", flush=True)
    base = totals[bins[0][0]]
    for name, _ in bins:
        t = totals[name]
        counted = (f", {t['instructions'] / 1e6:.1f} M instructions "
                   f"({t['instructions'] / max(base['instructions'], 1):.4f}x)") if a.callgrind else ""
        print(f"{name}: steps {t['steps']}, Newton iterations {t['iterations']}, GMRES {t['krylov']}, "
              f"factorisations {t['factorizations']}, {t['seconds']:.1f} s "
              f"({t['seconds'] / max(base['seconds'], 1e-12):.3f}x){counted}, "
              f"levels above the Newton tolerance {t['above']}")


if __name__ == "__main__":
    main()
