#!/usr/bin/python3
"""K and G against P along cycles, log-log, from `granpack cycle --moduli` (docs/validation.md).

Usage:
  plot_moduli.py --out docs/figures SERIES=DIR [SERIES=DIR ...]

Each DIR is a `granpack cycle --moduli` output folder (DIR/moduli.csv); SERIES is the
legend label (A, C, D ...). Draws K and G (filled: relaxed; open: affine Voigt K_V, G_V)
against P with a line of slope 1/3 (Hertz: moduli ~ P^(1/3) at fixed structure).
Writes OUT/moduli_vs_pressure.png.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_moduli(folder):
    """Rows of DIR/moduli.csv with every modulus present (rigid levels), as float dicts."""
    rows = []
    with open(os.path.join(folder, "moduli.csv")) as f:
        for r in csv.DictReader(f):
            if r["rigid"] == "1":
                rows.append({k: float(v) for k, v in r.items()})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("series", nargs="+", help="LABEL=DIR")
    args = ap.parse_args()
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
