#!/usr/bin/python3
"""K and G against P along cycles, log-log, from `granpack cycle --moduli` (docs/validation.md).

Usage:
  plot_moduli.py --out docs/figures SERIES=DIR [SERIES=DIR ...]
  plot_moduli.py --table SERIES=DIR [SERIES=DIR ...]
  plot_moduli.py --csv docs/bench/moduli_cycle_C4000.csv SERIES=DIR

Each DIR is a `granpack cycle --moduli` output folder (DIR/moduli.csv and DIR/cycle.csv),
or a CSV that --csv wrote from one (the per-level files in docs/bench); SERIES is the
legend label (A, C, D ...). Draws K and G (filled: relaxed; open: affine Voigt K_V, G_V)
against P with a line of slope 1/3 (Hertz: moduli ~ P^(1/3) at fixed structure).
Writes OUT/moduli_vs_pressure.png. --table prints instead, per series, a markdown table of
K/K_V, G/G_V, G/K, z*, x0, the force indeterminacy h per grain and the ratio r = (G/K_V) /
(1.5 - 6/z*) (joined with DIR/cycle.csv on level), then the log-log slopes of K and G against
P on the way up. Paper III: in poorly coordinated packings G, in units of the mean contact
stiffness, is proportional to h per unit volume; with K_V = N_c <K_N> a^2 / (9V) and
N_c = N z* (1 - x0) / 2 that reads G/K_V proportional to h / (z* (1 - x0)) = 1.5 - 6/z*,
so r is constant where the claim holds.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


JOINED = ("level", "branch", "pressure", "phi", "z_star", "x0", "bulk_modulus", "shear_modulus",
          "bulk_modulus_voigt", "shear_modulus_voigt", "rigid")


def read_joined(path):
    """Every level of a series, DIR/moduli.csv joined with DIR/cycle.csv on level, or the
    same columns (JOINED) from a CSV that --csv wrote (docs/bench/moduli_cycle_*.csv)."""
    if os.path.isfile(path):
        with open(path) as f:
            return list(csv.DictReader(f))
    with open(os.path.join(path, "cycle.csv")) as f:
        cycle = {r["level"]: r for r in csv.DictReader(f)}
    with open(os.path.join(path, "moduli.csv")) as f:
        return [{k: (m[k] if k in m else cycle[m["level"]][k]) for k in JOINED}
                for m in csv.DictReader(f)]


def read_moduli(path):
    """The rigid levels (every modulus present), numbers as floats, the branch as read."""
    return [{k: (v if k == "branch" else float(v)) for k, v in r.items()}
            for r in read_joined(path) if r["rigid"] == "1"]


def indeterminacy_per_grain(z_star, x0):
    """h = H / N, H = 3 N_c - 6 N_backbone (frictional spheres: three force components per
    contact, six equations per grain that is not a rattler): h = (1 - x0) (3 z*/2 - 6)."""
    return (1.0 - x0) * (1.5 * z_star - 6.0)


def print_table(series):
    """Markdown rows of every rigid level of each series, then the up-branch slopes."""
    print("| series | branch | P, Pa | K/K_V | G/G_V | G/K | z* | x0 | h | r |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    slopes = []
    for spec in series:
        label, folder = spec.split("=", 1)
        up = []
        for r in read_moduli(folder):
            z, x0 = r["z_star"], r["x0"]
            K, G = r["bulk_modulus"], r["shear_modulus"]
            print(f"| {label} | {r['branch']} | {r['pressure']:.3g} | {K / r['bulk_modulus_voigt']:.3f} "
                  f"| {G / r['shear_modulus_voigt']:.3f} | {G / K:.3f} | {z:.3f} | {x0:.4f} "
                  f"| {indeterminacy_per_grain(z, x0):.3f} "
                  f"| {G / r['bulk_modulus_voigt'] / (1.5 - 6.0 / z):.2f} |")
            if r["branch"] == "up":
                up.append(r)
        if len(up) >= 2:
            lp = math.log(up[-1]["pressure"] / up[0]["pressure"])
            slopes.append((label, *(math.log(up[-1][k] / up[0][k]) / lp for k in ("bulk_modulus", "shear_modulus"))))
    for label, sk, sg in slopes:
        print(f"{label}: slope of K against P on the way up {sk:.3f}, of G {sg:.3f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", help="folder of moduli_vs_pressure.png")
    ap.add_argument("--table", action="store_true", help="print the markdown table instead of drawing")
    ap.add_argument("--csv", help="write the one series' levels (JOINED columns) to this CSV instead")
    ap.add_argument("series", nargs="+", help="LABEL=DIR or LABEL=CSV (a file --csv wrote)")
    args = ap.parse_args()
    if args.csv:
        if len(args.series) != 1:
            ap.error("--csv takes one series")
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=JOINED, lineterminator="\n")
            w.writeheader()
            w.writerows(read_joined(args.series[0].split("=", 1)[1]))
        return
    if args.table:
        print_table(args.series)
        return
    if not args.out:
        ap.error("--out is required unless --table")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    pressures = []
    for spec in args.series:
        label, folder = spec.split("=", 1)
        rows = read_moduli(folder)
        P = [r["pressure"] for r in rows]
        pressures += P
        for ax, key in ((axes[0], "bulk_modulus"), (axes[1], "shear_modulus")):
            line, = ax.loglog(P, [r[key] for r in rows], "o-", label=label)
            ax.loglog(P, [r[key + "_voigt"] for r in rows], "o--", mfc="none", color=line.get_color(),
                      label=label + " (Voigt)")
    if pressures:
        p0, p1 = min(pressures), max(pressures)
        for ax in axes:
            y0 = ax.get_ylim()[0] * 2
            ax.loglog([p0, p1], [y0, y0 * (p1 / p0) ** (1 / 3)], "k:", label="slope 1/3")
    for ax, name in ((axes[0], "K"), (axes[1], "G")):
        ax.set_xlabel("P, Pa")
        ax.set_ylabel(name + ", Pa")
        ax.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, "moduli_vs_pressure.png"), dpi=120)


if __name__ == "__main__":
    main()
