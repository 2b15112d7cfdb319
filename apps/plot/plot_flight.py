#!/usr/bin/python3
"""Draws a proxima v1 flight log as the paper's panels, to PNG.

Panels: distance to the ceiling against the commanded one, commanded thrust,
the true (and, if present, estimated) vertical external force, and the
battery power. Usage: plot_flight.py LOG.csv -o FIGURE.png
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_log(path):
    """Returns (metadata dict, columns dict of float lists)."""
    metadata, rows, header = {}, [], None
    with open(path, newline="") as f:
        for line in f:
            text = line.strip()
            if not text:
                continue
            if text.startswith("#"):
                key, sep, value = text[1:].partition(":")
                if sep and " " not in key.strip():
                    metadata[key.strip()] = value.strip()
                continue
            cells = next(csv.reader([text]))
            if header is None:
                header = cells
            else:
                rows.append([float(c) if c else math.nan for c in cells])
    if header is None or not rows:
        sys.exit(f"{path}: no data rows")
    columns = {name: [r[i] for r in rows] for i, name in enumerate(header)}
    return metadata, columns


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    args = parser.parse_args()
    meta, c = read_log(args.log)
    t = c["t"]
    target = float(meta.get("target_distance_m", "nan"))
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    title = (f"{meta.get('controller', '?')} controller, "
             f"{100 * target:.0f} cm below the ceiling "
             f"(ceiling model {meta.get('ceiling_model', '?')})")
    fig.suptitle(title)

    ax = axes[0][0]
    if "ceiling_distance" in c:
        ax.plot(t, [100 * d for d in c["ceiling_distance"]], label="true")
    ax.axhline(100 * target, color="k", ls="--", lw=1, label="commanded (hold)")
    if "z_ref" in c and "ceiling_height_m" in meta:
        top = c["z_true"][0] + c["ceiling_distance"][0]  # ceiling - offset
        ax.plot(t, [100 * (top - z) for z in c["z_ref"]], color="gray", lw=1,
                label="reference")
    ax.set_ylabel("vehicle top to ceiling [cm]")
    ax.set_ylim(bottom=-0.5)
    ax.legend(loc="upper right")
    ax.set_title("(a) vertical position")

    ax = axes[0][1]
    ax.plot(t, c["thrust"], color="tab:orange")
    ax.set_ylabel("commanded thrust [N]")
    ax.set_title("(b) control effort")

    ax = axes[1][0]
    if "fz_true" in c:
        ax.plot(t, c["fz_true"], label="true $F_z$", color="k")
    estimate = c.get("fz_est") or c.get("fz")
    if estimate and not all(math.isnan(v) for v in estimate):
        ax.plot(t, estimate, label="estimated $F_z$ (MHE)", color="tab:green")
    ax.set_ylabel("external force [N]")
    ax.set_xlabel("time [s]")
    ax.legend(loc="upper left")
    ax.set_title("(c) force")

    ax = axes[1][1]
    if "power" in c:
        ax.plot(t, c["power"], color="tab:red", label="power")
        ax.set_ylabel("electrical power [W]")
    if "voltage" in c:
        twin = ax.twinx()
        twin.plot(t, c["voltage"], color="tab:blue", lw=1)
        twin.set_ylabel("battery voltage [V]", color="tab:blue")
    ax.set_xlabel("time [s]")
    ax.set_title("(d) battery state")

    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"  figure           {args.output}")


if __name__ == "__main__":
    main()
