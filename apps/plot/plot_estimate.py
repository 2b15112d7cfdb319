#!/usr/bin/python3
"""Draws a proxima force estimate against the truth, as the paper's force
estimation panels, to PNG.

Usage: plot_estimate.py ESTIMATE.csv [MORE.csv ...] [--labels A,B,...]
                        [--log LOG.csv] [--start S] [--end S] -o FIGURE.png
Each estimate is what `proxima estimate` writes (several are drawn over
each other, the first with its 2-sigma band); with --log the flight log's
commanded thrust and measured height are drawn too. An estimate of a PX4
log (one with the body-frame force fbx..fbz) also gets the force in the
body frame, the thrust the estimator used (saturated-throttle samples
marked), the accelerometer bias when it ran, the flight phases (grey: on
the ground, from PX4's land detector) and the log's name and vehicle in
the title.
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

    read = [read_log(path) for path in args.estimates]
    metadata = read[0][0]
    estimates = [window(columns) for _, columns in read]
    labels = args.labels.split(",") if args.labels else ["estimate"] * len(estimates)
    if len(labels) != len(estimates):
        parser.error("--labels needs one label per estimate")
    colours = ["tab:green", "tab:red", "tab:blue", "tab:purple"]
    log = window(read_log(args.log)[1]) if args.log else None
    first = estimates[0]
    px4 = "fbx" in first
    if px4 and first["t"]:
        # PX4's clock counts from boot (or the epoch): time from the log's start.
        start = first["t"][0]
        for columns in estimates + ([log] if log else []):
            columns["t"] = [t - start for t in columns["t"]]
    panels = 3 + (1 if log else 0) + (2 if px4 else 0) + (1 if "bx" in first else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(10, 2.3 * panels), sharex=True)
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
    if px4:
        source = os.path.basename(metadata.get("source", args.estimates[0]))
        vehicle = " ".join(metadata[k] for k in ("px4_sys_name", "px4_ver_hw", "px4_ver_sw_release")
                           if k in metadata)
        axes[0].set_title(f"{source}: external force (world frame: x north, y west, z up)"
                          + (f"\n{vehicle}" if vehicle else ""), fontsize=10)
    else:
        axes[0].set_title("external force: estimate against truth")
    panel = 3
    if px4:
        ax = axes[panel]
        for axis, colour in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
            ax.plot(first["t"], first["fb" + axis], color=colour, lw=1, label=f"body {axis}")
        ax.set_ylabel("body force [N]")
        ax.legend(loc="upper left", fontsize=8, ncol=3)
        ax = axes[panel + 1]
        ax.plot(first["t"], first["thrust"], color="tab:orange", lw=1, label="thrust used")
        unreliable = [t for t, ok in zip(first["t"], first["thrust_reliable"]) if ok == 0]
        if unreliable:
            ax.plot(unreliable, [0.0] * len(unreliable), "|", color="tab:red",
                    label="saturated throttle: thrust left to the model")
        ax.set_ylabel("thrust [N]")
        ax.legend(loc="upper left", fontsize=8)
        panel += 2
    if "bx" in first:
        ax = axes[panel]
        for axis, colour in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
            ax.plot(first["t"], first["b" + axis], color=colour, lw=1, label=f"b{axis}")
        ax.set_ylabel("accel. bias [m/s²]")
        ax.legend(loc="upper left", fontsize=8, ncol=3)
        panel += 1
    if "airborne" in first:
        # Grey where PX4's land detector said the vehicle was on the ground.
        t, airborne = first["t"], first["airborne"]
        for ax in axes:
            start = None
            for k, (time, up) in enumerate(zip(t, airborne)):
                on_ground = up == 0
                if on_ground and start is None:
                    start = time
                if start is not None and (not on_ground or k == len(t) - 1):
                    ax.axvspan(start, time, color="0.85", lw=0, zorder=0)
                    start = None
    if log:
        ax = axes[panel]
        ax.plot(log["t"], log["thrust"], color="tab:orange", label="thrust [N]")
        ax.set_ylabel("thrust [N]")
        twin = ax.twinx()
        twin.plot(log["t"], log["z"], color="tab:blue", lw=1)
        twin.set_ylabel("z [m]", color="tab:blue")
    axes[-1].set_xlabel("time since the log's first sample [s]" if px4 else "time [s]")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"  figure           {args.output}")


if __name__ == "__main__":
    main()
