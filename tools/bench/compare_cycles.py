#!/usr/bin/env python3
"""Level-by-level comparison of two cycle.csv tables (e.g. DEM against --solver auto) as a
Markdown table. Usage: compare_cycles.py A/cycle.csv B/cycle.csv"""
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
print("| level | branch | P (kPa) | Φ dem | Φ auto | z* dem | z* auto | x0 dem | x0 auto | Z(2) dem | Z(2) auto | residual dem | residual auto | s dem | s auto |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
td = ta = 0
for r, s in zip(a, b):
    td += float(r["wall_seconds"]); ta += float(s["wall_seconds"])
    print(f"| {r['level']} | {r['branch']} | {float(r['pressure'])/1e3:.4g} | {float(r['phi']):.5f} | {float(s['phi']):.5f} | {float(r['z_star']):.3f} | {float(s['z_star']):.3f} | {100*float(r['x0']):.1f} | {100*float(s['x0']):.1f} | {float(r['Z2']):.3f} | {float(s['Z2']):.3f} | {float(r['max_force_residual']):.1e} | {float(s['max_force_residual']):.1e} | {float(r['wall_seconds']):.1f} | {float(s['wall_seconds']):.1f} |")
print(f"\ntotal wall: dem {td:.0f} s, auto {ta:.0f} s; levels {len(a)} / {len(b)}")
