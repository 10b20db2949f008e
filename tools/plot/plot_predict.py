#!/usr/bin/python3
"""The paper's prediction figures (paper II, Figs. 10-13) from `granpack predict --cycle`.

Usage:
  plot_predict.py --out docs/figures [--prefix predict] SERIES=CSV [SERIES=CSV ...]

Each CSV is the output of `granpack predict --cycle DIR --push -o CSV`; SERIES is the legend
label (A, C ...). Draws, measured as dots and predicted as dotted lines:
  PREFIX-z_up.png      z = z^I(0) (and z^II(0)) against P on compression, predicted by
                       homogeneous shrinking from the first level (Fig. 10)
  PREFIX-phi_up.png    Phi against P on compression, the same prediction (Fig. 11)
  PREFIX-z_phi_down.png  z against Phi on decompression, predicted by homogeneous
                       expansion from the top level (Fig. 12)
  PREFIX-z_down.png    z against decreasing P, the same prediction (Fig. 13)
Reads only our CSV files.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = ["tab:red", "black", "tab:green", "tab:blue", "tab:orange"]


def read(path):
    with open(path) as f:
        rows = [{k: (v if k == "branch" else float(v)) for k, v in r.items() if v != ""}
                for r in csv.DictReader(f)]
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return rows


def branch(rows, name):
    """Rows of one branch. The top level (last 'up') starts the down branch too, as the
    reference of its expansion: predicted there by itself."""
    up = [r for r in rows if r["branch"] == "up"]
    if name == "up":
        return up
    top = dict(up[-1])
    top["z_at_phi"] = top["z_at_pressure"] = top["zI0"]
    return [top] + [r for r in rows if r["branch"] == "down"]


def figure(xlabel, ylabel, logx):
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return fig, ax


def save(fig, ax, out, name):
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="folder for the PNG files")
    ap.add_argument("--prefix", default="predict", help="file name prefix")
    ap.add_argument("series", nargs="+", metavar="SERIES=CSV")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    series = []
    for s in a.series:
        label, _, path = s.partition("=")
        if not path:
            raise SystemExit(f"{s}: expected SERIES=CSV")
        series.append((label, read(path)))

    kpa = lambda rows: [r["pressure"] / 1e3 for r in rows]  # noqa: E731

    fig, ax = figure("P (kPa)", "coordination number", True)
    for (label, rows), c in zip(series, COLOURS):
        up = branch(rows, "up")
        ax.plot(kpa(up), [r["zI0"] for r in up], "o", color=c, label=f"{label}: z")
        ax.plot(kpa(up), [r["z_at_pressure"] for r in up], ":", color=c, label=f"{label}: z predicted")
        if "zII0" in up[0]:
            ax.plot(kpa(up), [r["zII0"] for r in up], "s", color=c, mfc="none", label=f"{label}: $z^{{II}}(0)$")
            ax.plot(kpa(up), [r["zII_at_pressure"] for r in up], "--", color=c, lw=0.8,
                    label=f"{label}: $z^{{II}}(0)$ predicted")
    save(fig, ax, a.out, f"{a.prefix}-z_up.png")

    fig, ax = figure("P (kPa)", r"$\Phi$", True)
    for (label, rows), c in zip(series, COLOURS):
        up = branch(rows, "up")
        ax.plot(kpa(up), [r["phi"] for r in up], "o", color=c, label=f"{label}: measured")
        ax.plot(kpa(up), [r["phi_at_pressure"] for r in up], ":", color=c, label=f"{label}: predicted")
    save(fig, ax, a.out, f"{a.prefix}-phi_up.png")

    fig, ax = figure(r"$\Phi$", "z", False)
    for (label, rows), c in zip(series, COLOURS):
        down = branch(rows, "down")
        ax.plot([r["phi"] for r in down], [r["zI0"] for r in down], "o", color=c, label=f"{label}: measured")
        ax.plot([r["phi"] for r in down], [r["z_at_phi"] for r in down], ":", color=c, label=f"{label}: predicted")
    save(fig, ax, a.out, f"{a.prefix}-z_phi_down.png")

    fig, ax = figure("P (kPa), decreasing", "z", True)
    for (label, rows), c in zip(series, COLOURS):
        down = branch(rows, "down")
        ax.plot(kpa(down), [r["zI0"] for r in down], "o", color=c, label=f"{label}: measured")
        ax.plot(kpa(down), [r["z_at_pressure"] for r in down], ":", color=c, label=f"{label}: predicted")
    ax.invert_xaxis()
    save(fig, ax, a.out, f"{a.prefix}-z_down.png")


if __name__ == "__main__":
    main()
