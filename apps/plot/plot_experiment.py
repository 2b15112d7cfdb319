#!/usr/bin/python3
"""Draws the figures of `proxima experiment ceiling` from its output folder.

Writes into DIR/figures/: for each distance, the paper's panels (distance
to the ceiling with the reference and the switch instant, control effort,
force estimate against truth, battery state) for the first seed of the
baseline; the position error per distance and controller with standard
deviations (the paper's Fig. 6); the power per distance against the free-air
reference (Fig. 7); and, with sensitivity studies, the error per variant.
Usage: plot_experiment.py DIR
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_flight import read_log  # noqa: E402

CONTROLLERS = ["pid", "nmpc", "force-nmpc"]
LABELS = {"pid": "PID", "nmpc": "NMPC", "force-nmpc": "Force-NMPC",
          "force-nmpc proximity": "Force-NMPC, proximity", "reference": "free air"}
COLORS = {"pid": "tab:blue", "nmpc": "tab:orange", "force-nmpc": "tab:green",
          "force-nmpc proximity": "tab:red", "reference": "tab:gray"}
# The variants whose flights the per-distance panels draw.
SERIES_VARIANTS = ("baseline", "proximity")


def series_key(variant, controller):
    """A curve of the panels: the controller, or it with its variant."""
    return controller if variant == "baseline" else f"{controller} {variant}"


def read_table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def distance_label(d):
    """As the tables give it: centimetres from 1 cm up, millimetres below."""
    return f"{1000 * d:.0f} mm" if d < 0.0095 else f"{100 * d:.0f} cm"


def distance_stem(d):
    """As the file names give it (DistanceStem): 01cm, 05mm."""
    return f"{1000 * d:02.0f}mm" if d < 0.0095 else f"{100 * d:02.0f}cm"


def save(fig, directory, name):
    path = os.path.join(directory, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"  figure           {path}")


def flight_panels(out, runs, distance, figures):
    """The paper's Figs. 3-5 panels for one distance, every controller."""
    # The first seed of each paper controller, then the proximity variant's.
    first = {}
    for r in runs:
        if r["variant"] in SERIES_VARIANTS and float(r["distance_m"]) == distance:
            first.setdefault(series_key(r["variant"], r["controller"]), r)
    if not first:
        return
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    fig.suptitle(f"{distance_label(distance)} below the ceiling "
                 f"(seed {next(iter(first.values()))['seed']})")
    # The hold, zoomed: the climb spans tens of centimetres, the hold millimetres.
    zoom = axes[0][0].inset_axes([0.45, 0.35, 0.52, 0.5])
    switch = None
    for key in CONTROLLERS + ["force-nmpc proximity"]:
        if key not in first:
            continue
        meta, c = read_log(os.path.join(out, first[key]["log"]))
        t, color, label = c["t"], COLORS[key], LABELS[key]
        for ax in (axes[0][0], zoom):
            ax.plot(t, [100 * d for d in c["ceiling_distance"]], color=color,
                    label=label, lw=1.2)
        axes[0][1].plot(t, c["thrust"], color=color, label=label, lw=1)
        axes[1][0].plot(t, c["fz_true"], color=color, lw=1, ls=":",
                        label=f"{label} true")
        if not all(math.isnan(v) for v in c["fz_est"]):
            # The proximity variant's estimator estimates what the ceiling leaves.
            what = "MHE estimate of the rest" if key.endswith("proximity") else "MHE estimate"
            axes[1][0].plot(t, c["fz_est"], color=color, lw=1.2, label=f"{label} {what}")
        axes[1][1].plot(t, c["current"], color=color, lw=1, label=label)
        if "force_switch_time_s" in meta:
            switch = float(meta["force_switch_time_s"])
        reference = c
    top = reference["z_true"][0] + reference["ceiling_distance"][0]
    for ax in (axes[0][0], zoom):
        ax.plot(reference["t"], [100 * (top - z) for z in reference["z_ref"]],
                color="k", ls="--", lw=1, label="reference")
    zoom.set_xlim(float(meta.get("hold_start_s", 0.6 * reference["t"][-1])) - 2.0,
                  reference["t"][-1])
    zoom.set_ylim(max(-0.2, 100 * distance - 3.0), 100 * distance + 3.0)
    zoom.tick_params(labelsize=7)
    zoom.set_title("hold [cm]", fontsize=8)
    for ax in axes.flat:
        if switch is not None:
            ax.axvspan(switch, reference["t"][-1], color="tab:green", alpha=0.06)
    axes[0][0].set_ylabel("vehicle top to ceiling [cm]")
    axes[0][0].set_ylim(bottom=-0.5)
    axes[0][0].set_title("(a) vertical position (green: Force-NMPC active)")
    axes[0][1].set_ylabel("commanded thrust [N]")
    axes[0][1].set_title("(b) control effort")
    axes[1][0].set_ylabel("vertical external force $F_z$ [N]")
    axes[1][0].set_title("(c) force estimate against truth")
    axes[1][1].set_ylabel("battery current [A]")
    axes[1][1].set_title("(d) battery state")
    axes[0][0].legend(loc="lower left", fontsize=7)  # the inset takes the upper right
    for ax in list(axes.flat)[1:]:
        ax.legend(loc="best", fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    save(fig, figures, f"ceiling_{distance_stem(distance)}.png")


def grouped_bars(ax, groups, series, value, error=None):
    """Bars of value(group, series) per group, one colour per series."""
    width = 0.8 / max(1, len(series))
    for i, s in enumerate(series):
        xs, ys, es = [], [], []
        for g_index, g in enumerate(groups):
            v = value(g, s)
            if v is None:
                continue
            xs.append(g_index + (i - (len(series) - 1) / 2) * width)
            ys.append(v)
            es.append(error(g, s) if error else 0.0)
        ax.bar(xs, ys, width, yerr=es if error else None, capsize=3,
               color=COLORS.get(s), label=LABELS.get(s, s))
    ax.set_xticks(range(len(groups)))


def aggregate_lookup(aggregates, variant):
    return {(a["controller"], float(a["distance_m"])): a
            for a in aggregates if a["variant"] == variant}


def error_bars(aggregates, figures):
    table = aggregate_lookup(aggregates, "baseline")
    distances = sorted({d for _, d in table}, reverse=True)
    ratios = {float(a["distance_m"]): float(a["distance_ratio"]) for a in aggregates}
    controllers = [c for c in CONTROLLERS if any(k[0] == c for k in table)]
    fig, ax = plt.subplots(figsize=(8, 4.5))

    def get(d, c, key):
        a = table.get((c, d))
        return None if a is None else 1e3 * float(a[key])

    grouped_bars(ax, distances, controllers,
                 lambda d, c: get(d, c, "mean_position_error_m"),
                 lambda d, c: get(d, c, "std_position_error_m"))
    for i, d in enumerate(distances):
        for j, c in enumerate(controllers):
            a = table.get((c, d))
            if a and (int(a["stuck_runs"]) > 0 or int(a["lost_control_runs"]) > 0):
                x = i + (j - (len(controllers) - 1) / 2) * 0.8 / len(controllers)
                label = (f"stuck {a['stuck_runs']}/{a['runs']}" if int(a["stuck_runs"])
                         else f"lost {a['lost_control_runs']}/{a['runs']}")
                ax.annotate(label, (x, 0),
                            xytext=(0, 4), textcoords="offset points", ha="center",
                            va="bottom", fontsize=8, rotation=90, color="white")
    ax.set_xticklabels([f"{distance_label(d)}\nd/R {ratios[d]:.2f}" for d in distances])
    ax.set_ylabel("position error while holding [mm]")
    ax.set_title("position error per distance (mean ± std over seeds)")
    ax.legend()
    save(fig, figures, "error_per_distance.png")


def power_bars(aggregates, runs, figures):
    table = aggregate_lookup(aggregates, "baseline")
    distances = sorted({d for _, d in table}, reverse=True)
    reference = {}
    for r in runs:
        if r["variant"] == "reference":
            reference.setdefault(float(r["distance_m"]), []).append(float(r["hold_power_w"]))
    controllers = [c for c in CONTROLLERS if any(k[0] == c for k in table)]
    series = ["reference"] + controllers
    fig, ax = plt.subplots(figsize=(8, 4.5))

    def value(d, s):
        if s == "reference":
            p = reference.get(d)
            return sum(p) / len(p) if p else None
        a = table.get((s, d))
        return None if a is None else float(a["hold_power_w"])

    grouped_bars(ax, distances, series, value)
    width = 0.8 / len(series)
    for i, d in enumerate(distances):
        for j, c in enumerate(controllers, start=1):
            a = table.get((c, d))
            if a:
                x = i + (j - (len(series) - 1) / 2) * width
                ax.annotate(f"{100 * float(a['power_change']):+.1f}%",
                            (x, float(a["hold_power_w"])), ha="center",
                            va="bottom", fontsize=7)
    values = [v for d in distances for s in series if (v := value(d, s))]
    ax.set_ylim(0.8 * min(values), 1.05 * max(values))
    ax.set_xticklabels([distance_label(d) for d in distances])
    ax.set_ylabel("mean electrical power while holding [W]")
    ax.set_title("power per distance (free air: the same flight without the ceiling effect)")
    ax.legend(fontsize=8)
    save(fig, figures, "power_per_distance.png")


def sensitivity_bars(aggregates, figures):
    variants = []
    for a in aggregates:
        if a["variant"] not in variants:
            variants.append(a["variant"])
    if len(variants) < 2:
        return
    controllers = [c for c in CONTROLLERS if any(a["controller"] == c for a in aggregates)]
    fig, axes = plt.subplots(1, len(controllers), figsize=(5 * len(controllers), 4.5),
                             squeeze=False)
    cmap = plt.get_cmap("tab10")
    for ax, c in zip(axes[0], controllers):
        rows = [a for a in aggregates if a["controller"] == c]
        distances = sorted({float(a["distance_m"]) for a in rows}, reverse=True)
        present = [v for v in variants if any(a["variant"] == v for a in rows)]
        width = 0.8 / len(present)
        for i, v in enumerate(present):
            for g, d in enumerate(distances):
                a = next((a for a in rows if a["variant"] == v and float(a["distance_m"]) == d),
                         None)
                if a is None:
                    continue
                ax.bar(g + (i - (len(present) - 1) / 2) * width,
                       1e3 * float(a["mean_position_error_m"]), width,
                       yerr=1e3 * float(a["std_position_error_m"]), capsize=2,
                       color=cmap(variants.index(v)), label=v if g == 0 else None)
        ax.set_xticks(range(len(distances)))
        ax.set_xticklabels([distance_label(d) for d in distances])
        ax.set_title(LABELS[c])
        ax.set_yscale("log")  # a vehicle that tipped over is metres off
        ax.set_ylabel("position error [mm]")
        ax.legend(fontsize=7)
    fig.suptitle("sensitivity: position error per variant")
    save(fig, figures, "sensitivity.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="output folder of proxima experiment ceiling")
    args = parser.parse_args()
    runs = read_table(os.path.join(args.dir, "runs.csv"))
    aggregates = read_table(os.path.join(args.dir, "aggregates.csv"))
    figures = os.path.join(args.dir, "figures")
    os.makedirs(figures, exist_ok=True)
    for d in sorted({float(r["distance_m"]) for r in runs}, reverse=True):
        flight_panels(args.dir, runs, d, figures)
    error_bars(aggregates, figures)
    power_bars(aggregates, runs, figures)
    sensitivity_bars(aggregates, figures)


if __name__ == "__main__":
    main()
