#!/usr/bin/python3
"""Draws a proxima force estimate against the truth, as the paper's force
estimation panels, to PNG.

Usage: plot_estimate.py ESTIMATE.csv [--log LOG.csv] -o FIGURE.png
The estimate is what `proxima estimate` writes; with --log the flight log's
commanded thrust and measured height are drawn too.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_flight import read_log  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("estimate")
    parser.add_argument("--log", help="the flight log that was estimated")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    args = parser.parse_args()
    _, e = read_log(args.estimate)
    log = read_log(args.log)[1] if args.log else None
    panels = 3 + (1 if log else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(10, 2.6 * panels), sharex=True)
    for i, axis in enumerate("xyz"):
        ax = axes[i]
        f = e["f" + axis]
        sigma = e.get("sigma_f" + axis)
        if f"f{axis}_true" in e:
            ax.plot(e["t"], e[f"f{axis}_true"], color="k", lw=1.2, label="true")
        ax.plot(e["t"], f, color="tab:green", lw=1, label="estimate")
        if sigma and not all(math.isnan(s) for s in sigma):
            ax.fill_between(e["t"], [a - 2 * s for a, s in zip(f, sigma)],
                            [a + 2 * s for a, s in zip(f, sigma)],
                            color="tab:green", alpha=0.2, lw=0, label="±2σ")
        ax.set_ylabel(f"$F_{axis}$ [N]")
        ax.legend(loc="upper left", fontsize=8)
    axes[0].set_title("external force: estimate against truth")
    if log:
        ax = axes[3]
        ax.plot(log["t"], log["thrust"], color="tab:orange", label="thrust [N]")
        ax.set_ylabel("thrust [N]")
        twin = ax.twinx()
        twin.plot(log["t"], log["z"], color="tab:blue", lw=1)
        twin.set_ylabel("z [m]", color="tab:blue")
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"  figure           {args.output}")


if __name__ == "__main__":
    main()
