#!/usr/bin/python3
"""Estimate the external force on a flight and draw it with its thrust.

Usage: analyse_flight.py LOG [--mass KG] [--rate HZ] [-o FIGURE.png]

LOG is a PX4 ULog or a proxima v1 CSV. The script reads it, estimates the external force
as `proxima estimate` would (the noise model tuned to the log first), prints the report,
and draws the force (with its 2-sigma band, and the truth where a simulated log has it),
the thrust the estimator used and the height. It is the Python API in a page:
read_log, estimate, the result's table as pandas.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import proxima  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log", help="PX4 ULog or v1 CSV")
    parser.add_argument("--mass", type=float, help="vehicle mass [kg] (else the log's)")
    parser.add_argument("--rate", type=float, default=0.0,
                        help="estimator rate [Hz]; 0 (the default) = every sample")
    parser.add_argument("-o", "--output", default="force.png", help="figure to write (PNG)")
    args = parser.parse_args()

    log = proxima.read_log(args.log)
    for note in log.notes:
        print(f"  {note}")
    options = {"rate": args.rate}
    if args.mass is not None:
        options["mass"] = args.mass
    result = proxima.estimate(log, **options)
    print(result)

    table = result.table.to_pandas()
    t = table["t"] - table["t"].iloc[0]
    figure, axes = plt.subplots(5, 1, sharex=True, figsize=(9, 11))
    for axis, name in zip(axes[:3], "xyz"):
        force, sigma = table[f"f{name}"], table[f"sigma_f{name}"]
        axis.plot(t, force, color="tab:green", label="estimate")
        if np.isfinite(sigma).any():
            axis.fill_between(t, force - 2 * sigma, force + 2 * sigma, color="tab:green",
                              alpha=0.2, label="2 sigma")
        if f"f{name}_true" in table:
            axis.plot(t, table[f"f{name}_true"], color="black", lw=0.8, label="truth")
        axis.set_ylabel(f"F{name} [N]")
    axes[3].plot(t, table["thrust"], color="tab:blue")
    axes[3].set_ylabel("thrust [N]")
    axes[4].plot(t, table["z"], color="tab:purple")
    axes[4].set_ylabel("z [m]")
    axes[4].set_xlabel("time [s]")
    if "airborne" in table:  # PX4's land detector: on the ground, the force holds it up
        ground = (table["airborne"] == 0).to_numpy()
        for axis in axes:
            axis.fill_between(t, 0, 1, where=ground, color="grey", alpha=0.15,
                              transform=axis.get_xaxis_transform(), label="on the ground")
    axes[0].set_title(f"{args.log}: {result.estimator_options.force_model} force, "
                      f"mass {result.mass:.3f} kg")
    axes[0].legend(loc="upper right")
    figure.tight_layout()
    figure.savefig(args.output, dpi=100)
    print(f"  figure           {args.output}")


if __name__ == "__main__":
    main()
