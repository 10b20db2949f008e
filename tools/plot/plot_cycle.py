#!/usr/bin/python3
"""The paper's cycle figures from granpack's CSV tables (docs/validation.md).

Usage:
  plot_cycle.py --out docs/figures SERIES=DIR [SERIES=DIR ...]

Each DIR is a `granpack cycle` output folder (DIR/cycle.csv) or an ensemble folder with
DIR/mean.csv (columns NAME_mean, NAME_sd per quantity); SERIES is the legend label (A, B,
C, D, A0 ...). Draws Phi(P), z*(P), x0(P), Z(2)/M1/M2(P) with kappa^-1 on the top axis
(glass: E~ = 70 GPa / (1 - 0.09)), and Delta Phi_irr(P). Reads only our CSV files.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

E_TILDE = 70e9 / (1 - 0.3**2)


def read_series(folder):
    """Rows of cycle.csv (or mean.csv) as dicts of floats; 'branch' kept as text."""
    for name, kind in (("mean.csv", "mean"), ("cycle.csv", "single")):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            rows = []
            with open(path) as f:
                for r in csv.DictReader(f):
                    rows.append({k: (v if k == "branch" else float(v)) for k, v in r.items() if v != ""})
            return rows, kind
    raise SystemExit(f"{folder}: neither mean.csv nor cycle.csv")


def column(rows, kind, name):
    if kind == "mean":
        return [r.get(f"{name}_mean", math.nan) for r in rows], [r.get(f"{name}_sd", 0.0) for r in rows]
    return [r.get(name, math.nan) for r in rows], [0.0 for _ in rows]


def kappa_axis(ax):
    """Top axis in kappa^-1 = (P/E~)^(2/3); the bottom axis is P in kPa."""
    top = ax.secondary_xaxis("top", functions=(lambda p: (1e3 * abs(p) / E_TILDE) ** (2 / 3),
                                               lambda k: E_TILDE * abs(k) ** 1.5 / 1e3))
    top.set_xlabel(r"$\kappa^{-1}$")


def plot_quantity(series, name, label, path, logy=False):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for tag, (rows, kind) in series.items():
        p = [r.get("pressure_mean", r.get("pressure")) / 1e3 for r in rows]
        y, sd = column(rows, kind, name)
        up = [i for i, r in enumerate(rows) if r.get("branch") == "up"]
        down = [i for i, r in enumerate(rows) if r.get("branch") == "down"]
        line = ax.errorbar([p[i] for i in up], [y[i] for i in up], yerr=[sd[i] for i in up],
                           marker="o", ms=4, capsize=2, label=f"{tag} up")
        if down:
            ax.errorbar([p[i] for i in down], [y[i] for i in down], yerr=[sd[i] for i in down],
                        marker="s", ms=4, mfc="none", ls="--", capsize=2,
                        color=line[0].get_color(), label=f"{tag} down")
    ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel("P (kPa)")
    ax.set_ylabel(label)
    kappa_axis(ax)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_irreversibility(series, path):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for tag, (rows, kind) in series.items():
        phi_key = "phi" if kind == "single" else "phi_mean"
        def level(r):
            return round(math.log10(r.get("pressure_mean", r.get("pressure"))), 6)
        up = {level(r): r[phi_key] for r in rows if r.get("branch") == "up"}
        down = {level(r): r[phi_key] for r in rows if r.get("branch") == "down"}
        common = sorted(set(up) & set(down))
        if not common:
            continue
        ax.plot([10**k / 1e3 for k in common], [down[k] - up[k] for k in common], marker="o", label=tag)
    ax.axhline(0, color="gray", lw=0.5)
    ax.set_xscale("log")
    ax.set_xlabel("P (kPa)")
    ax.set_ylabel(r"$\Delta\Phi_{irr} = \Phi_{down} - \Phi_{up}$")
    kappa_axis(ax)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="docs/figures", help="folder of the PNG files")
    parser.add_argument("--prefix", default="cycle", help="file name prefix")
    parser.add_argument("series", nargs="+", help="LABEL=DIR")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    series = {}
    for item in args.series:
        tag, _, folder = item.partition("=")
        series[tag] = read_series(folder)
    for name, label, logy in (("phi", r"$\Phi$", False), ("z_star", r"$z^*$", False),
                              ("x0", r"$x_0$", False), ("Z2", "Z(2)", False),
                              ("M1", r"$M_1$", False), ("M2", r"$M_2$", False),
                              ("w_tilde", r"$\tilde w$", True)):
        plot_quantity(series, name, label, os.path.join(args.out, f"{args.prefix}-{name}.png"), logy)
    plot_irreversibility(series, os.path.join(args.out, f"{args.prefix}-dphi_irr.png"))
    print(f"figures written to {args.out}/{args.prefix}-*.png")


if __name__ == "__main__":
    main()
