#!/usr/bin/env python3
"""How the force-carrying threshold and the rattler rule move z*, x0, Z(2), M1 and M2.

Recomputes saved states with `granpack analyze` (no new simulation) under each rule:
  default   N > 1e-4 <N>, k_min = 2 with friction (4 without)
  1e-3      N > 1e-3 <N>, same k_min
  1e-2      N > 1e-2 <N>, same k_min
  kmin3     N > 1e-4 <N>, k_min = 3
and prints, per state and per group, each number under each rule and its move from the
default. A group is the part of a label before the first '/' (e.g. "A-1000/s1" -> "A-1000").

Usage: tools/bench/threshold_table.py [--csv OUT] LABEL=STATE.gps ...
Environment: GRANPACK, the binary (default build/granpack of this checkout).
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys

CHECKOUT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
GP = os.environ.get("GRANPACK", os.path.join(CHECKOUT, "build", "granpack"))
RULES = [("default", 1e-4, 0), ("1e-3", 1e-3, 0), ("1e-2", 1e-2, 0), ("kmin3", 1e-4, 3)]
KEYS = ["z_star", "x0", "Z2", "M1", "M2"]


def analyze(state, threshold, kmin):
    out = subprocess.run([GP, "analyze", state, "--json", "--force-threshold", repr(threshold),
                          "--min-contacts", str(kmin)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", help="write one row per state and rule")
    ap.add_argument("states", nargs="+", help="LABEL=path of a state file")
    a = ap.parse_args()
    rows = []
    for item in a.states:
        label, _, path = item.partition("=")
        if not path:
            label, path = os.path.splitext(os.path.basename(item))[0], item
        for rule, threshold, kmin in RULES:
            j = analyze(path, threshold, kmin)
            rows.append({"label": label, "group": label.split("/")[0], "rule": rule,
                         "threshold": threshold, "k_min": kmin, "n": j["n"],
                         "phi": j["phi"], "z": j["z"], **{k: j[k] for k in KEYS}})
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    groups = list(dict.fromkeys(r["group"] for r in rows))
    print("| states | rule | z* | x0 (%) | Z(2) | M1 | M2 | Δz* | Δx0 (points) | ΔZ(2) | ΔM1 | ΔM2 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for g in groups:
        members = [r for r in rows if r["group"] == g]
        count = len({r["label"] for r in members})
        base = {k: statistics.mean(r[k] for r in members if r["rule"] == "default") for k in KEYS}
        for rule, _, _ in RULES:
            sel = [r for r in members if r["rule"] == rule]
            mean = {k: statistics.mean(r[k] for r in sel) for k in KEYS}
            cells = [f"{mean['z_star']:.3f}", f"{100 * mean['x0']:.2f}", f"{mean['Z2']:.3f}",
                     f"{mean['M1']:.3f}", f"{mean['M2']:.3f}"]
            moves = [f"{mean['z_star'] - base['z_star']:+.3f}",
                     f"{100 * (mean['x0'] - base['x0']):+.2f}",
                     f"{mean['Z2'] - base['Z2']:+.3f}", f"{mean['M1'] - base['M1']:+.3f}",
                     f"{mean['M2'] - base['M2']:+.3f}"]
            print(f"| {g} ({count}) | {rule} | " + " | ".join(cells + moves) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
