#!/usr/bin/python3
"""Draws a proxima Monte Carlo's hold rate against each factor, to PNG.

Usage: plot_monte_carlo.py DIR
Reads DIR/bins.csv (what `proxima experiment monte-carlo` writes) and writes
DIR/outcomes.png: per factor, the share of flights that held their distance
without contact in each bin of the factor's range, one line per controller.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    directory = sys.argv[1]
    with open(os.path.join(directory, "bins.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{directory}/bins.csv: no rows")
    factors = list(dict.fromkeys(r["factor"] for r in rows))
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    columns = 4
    lines = (len(factors) + columns - 1) // columns
    fig, axes = plt.subplots(lines, columns, figsize=(3.2 * columns, 2.8 * lines), sharey=True)
    axes = axes.flatten() if hasattr(axes, "flatten") else [axes]
    for ax, factor in zip(axes, factors):
        for controller in controllers:
            mine = [r for r in rows if r["factor"] == factor and r["controller"] == controller]
            centres = [(float(r["low"]) + float(r["high"])) / 2 for r in mine]
            rates = [int(r["holds"]) / int(r["flights"]) if int(r["flights"]) else float("nan")
                     for r in mine]
            ax.plot(centres, rates, "o-", label=controller)
        ax.set_title(factor, fontsize=9)
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    for ax in axes[len(factors):]:
        ax.axis("off")
    axes[0].set_ylabel("hold rate")
    axes[0].legend(fontsize=8)
    fig.suptitle("held without contact, per factor bin", fontsize=10)
    fig.tight_layout()
    output = os.path.join(directory, "outcomes.png")
    fig.savefig(output, dpi=110)
    print(f"  figure           {output}")


if __name__ == "__main__":
    main()
