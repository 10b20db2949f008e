#!/usr/bin/python3
"""P(f), g(r) and z(h) figures from the CSV tables of `granpack analyze --pf/--gr/--zh`.

Usage:
  plot_tables.py pf  --out FIG.png LABEL=FILE.csv [...]     P(f), log density
  plot_tables.py gr  --out FIG.png [--rescaled] LABEL=FILE.csv [...]
  plot_tables.py zh  --out FIG.png LABEL=FILE.csv [...]     z^I(h) (solid), z^II(h) (dashed)
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("kind", choices=["pf", "gr", "zh"])
    parser.add_argument("--out", required=True)
    parser.add_argument("--rescaled", action="store_true", help="g(r*) instead of g(r)")
    parser.add_argument("tables", nargs="+", help="LABEL=FILE.csv")
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for item in args.tables:
        label, _, path = item.partition("=")
        rows = read(path)
        if args.kind == "pf":
            ax.semilogy([r["f_center"] for r in rows], [max(r["density"], 1e-6) for r in rows], marker=".", label=label)
            ax.set_xlabel(r"$f = N/\langle N\rangle$")
            ax.set_ylabel("P(f)")
        elif args.kind == "gr":
            x = "r_star" if args.rescaled else "r"
            ax.plot([r[x] for r in rows], [r["g"] for r in rows], lw=0.8, label=label)
            ax.set_xlabel("r* / a" if args.rescaled else "r / a")
            ax.set_ylabel("g(r)")
            ax.set_xlim(0.95, 2.2)
        else:
            line = ax.plot([r["h"] for r in rows], [r["zI"] for r in rows], label=f"{label} $z^I$")
            ax.plot([r["h"] for r in rows], [r["zII"] for r in rows], ls="--", color=line[0].get_color(),
                    label=f"{label} $z^{{II}}$")
            ax.set_xscale("symlog", linthresh=1e-3)
            ax.set_xlabel("h / a")
            ax.set_ylabel("z(h)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
