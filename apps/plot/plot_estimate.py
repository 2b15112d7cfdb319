#!/usr/bin/python3
"""Draws a proxima force estimate against the truth, as the paper's force
estimation panels, to PNG.

Usage: plot_estimate.py ESTIMATE.csv [MORE.csv ...] [--labels A,B,...]
                        [--log LOG.csv] [--start S] [--end S] -o FIGURE.png
Each estimate is what `proxima estimate` writes (several are drawn over
each other, the first with its 2-sigma band); with --log the flight log's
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
    parser.add_argument("estimates", nargs="+")
    parser.add_argument("--labels", help="comma-separated, one per estimate")
    parser.add_argument("--log", help="the flight log that was estimated")
    parser.add_argument("--start", type=float, help="first time drawn [s]")
    parser.add_argument("--end", type=float, help="last time drawn [s]")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    args = parser.parse_args()

    def window(columns):
        t = columns["t"]
        keep = [i for i, v in enumerate(t) if (args.start is None or v >= args.start) and
                (args.end is None or v <= args.end)]
        return {k: [v[i] for i in keep] for k, v in columns.items()}

    estimates = [window(read_log(path)[1]) for path in args.estimates]
    labels = args.labels.split(",") if args.labels else ["estimate"] * len(estimates)
    if len(labels) != len(estimates):
        parser.error("--labels needs one label per estimate")
    colours = ["tab:green", "tab:red", "tab:blue", "tab:purple"]
    log = window(read_log(args.log)[1]) if args.log else None
    panels = 3 + (1 if log else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(10, 2.6 * panels), sharex=True)
    for i, axis in enumerate("xyz"):
        ax = axes[i]
        first = estimates[0]
        if f"f{axis}_true" in first:
            ax.plot(first["t"], first[f"f{axis}_true"], color="k", lw=1.2, label="true")
        for n, (e, label) in enumerate(zip(estimates, labels)):
            colour = colours[n % len(colours)]
            f = e["f" + axis]
            ax.plot(e["t"], f, color=colour, lw=1, label=label)
            sigma = e.get("sigma_f" + axis)
            if n == 0 and sigma and not all(math.isnan(s) for s in sigma):
                ax.fill_between(e["t"], [a - 2 * s for a, s in zip(f, sigma)],
                                [a + 2 * s for a, s in zip(f, sigma)],
                                color=colour, alpha=0.2, lw=0, label="±2σ")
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
