#!/usr/bin/python3
"""Plots F_base against W for one or more Janssen runs (their CSV files), with the classical
Janssen curve (paper Eqs. 1, 2, 12) for a given kappa (default: the paper's 0.225).

    /usr/bin/python3 Tools/plot-janssen.py output/main-job/main-job.csv [more.csv ...] -o plot.png

Each CSV's run settings (D0, W0, mu_w) are read from the <name>.resolved.ini beside it, the bed's
weight M g from the CSV itself (F_base / F_base_over_weight), and the model's H0 is the bed height
measured at the start of the stroke (H_measured), or box.model_height with --config-height. Only the stroke (phase 1) is drawn for
moving-wall and free-wall runs; a static bed (no stroke) is drawn as one symbol at its last row.
"""
import argparse
import configparser
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_run(csv_path):
    if not os.path.isfile(csv_path):
        sys.exit(f"error: cannot read '{csv_path}'")
    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    if data.size == 0 or data.ndim == 0:
        sys.exit(f"error: '{csv_path}' holds no rows")
    for column in ("W", "F_base", "F_base_over_weight", "phase"):
        if column not in data.dtype.names:
            sys.exit(f"error: '{csv_path}' has no column '{column}' (is it a Janssen driver's CSV?)")
    ini_path = csv_path[: -len(".csv")] + ".resolved.ini"
    config = configparser.ConfigParser()
    if not config.read(ini_path):
        sys.exit(f"error: cannot read the run's resolved config '{ini_path}'")
    return data, config


def classical_janssen(width, depth, width0, height0, weight, kappa, wall_friction):
    """F_base(W) of Eq. 12 with lambda from Eq. 2, H = H0 W0 / W and rho eta g from the weight (Eq. 13)."""
    rho_eta_g = weight / (width0 * depth * height0)
    decay = width * depth / (2.0 * (width + depth) * kappa * wall_friction)
    height = height0 * width0 / width
    return depth * width * rho_eta_g * decay * (1.0 - np.exp(-height / decay))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", nargs="+", help="CSV files of Janssen driver runs")
    parser.add_argument("-o", "--output", help="PNG file to write (default: beside the first CSV)")
    parser.add_argument("--kappa", type=float, default=0.225, help="Janssen coefficient of the model curve")
    parser.add_argument("--config-height", action="store_true",
                        help="use box.model_height as H0 of the model (the paper's 0.75 m) instead of the "
                             "bed height measured at the start of the stroke")
    args = parser.parse_args()

    figure, axes = plt.subplots(figsize=(7, 5))
    model_drawn = False
    for path in args.csv:
        data, config = read_run(path)
        label = os.path.basename(os.path.dirname(os.path.abspath(path))) or os.path.basename(path)
        valid = data["F_base_over_weight"] != 0
        weight = float(np.mean(data["F_base"][valid] / data["F_base_over_weight"][valid]))
        stroke = data["phase"] == 1
        if stroke.any():
            axes.plot(data["W"][stroke], data["F_base"][stroke], lw=1.2, label=f"{label}")
        else:
            axes.plot(data["W"][-1:], data["F_base"][-1:], "o", label=f"{label} (static)")
        if not model_drawn:
            depth = config.getfloat("box", "depth")
            width0 = config.getfloat("box", "width")
            if args.config_height or not stroke.any():
                height0 = config.getfloat("box", "model_height")
            else:
                height0 = float(data["H_measured"][stroke][0])
            wall_friction = config.getfloat("species", "wall_friction")
            widths = np.linspace(width0, max(np.nanmax(data["W"]), width0 * 1.01), 200)
            axes.plot(widths, classical_janssen(widths, depth, width0, height0, weight, args.kappa, wall_friction),
                      "k--", lw=1, label=f"classical Janssen, kappa = {args.kappa:g}, H0 = {height0:.3g} m")
            axes.axhline(weight, color="0.6", lw=0.8, ls=":", label="bed weight M g")
            model_drawn = True
    axes.set_xlabel("box width W [m]")
    axes.set_ylabel("force on the base F_base [N]")
    axes.set_ylim(bottom=0)
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)
    figure.tight_layout()
    output = args.output or os.path.splitext(args.csv[0])[0] + "_F_base.png"
    figure.savefig(output, dpi=130)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
