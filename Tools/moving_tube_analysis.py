#!/usr/bin/python3
"""Apparent mass of the MovingTube runs (Drivers/Tutorials/MovingTube), the Janssen prediction and a
fitted kappa per run, and the plot of apparent mass against time.

    /usr/bin/python3 Tools/moving_tube_analysis.py output/moving-tube -o moving-tube.png [--csv table.csv]

The folder holds the settled bed's run (a MovingTube run without tube.bed_file, the 'bed' below)
and any number of moving-wall runs (MovingTube.csv with its MovingTube.resolved.ini), each in a
folder of its own. Documentation/WritingADriver.md explains every step.

The model is the classical Janssen model of Tools/janssen_fit.py (Eqs. 1, 2, 12 of Windows-Yule et
al. 2019), used as it is, for a square box of side D (W = D0 = D):

    lambda = D D / (2 (D + D) kappa mu_w) = D / (4 kappa mu_w),
    M_app / M = (lambda / H) (1 - exp(-H / lambda)),

with H the bed height (the H_measured column at the start of the move). Walls moving up hold the
grains up with fully mobilised friction: that is the formula with kappa > 0. Walls moving down pull
the grains down: friction changes sign, which is the same formula with kappa < 0 (lambda < 0), i.e.
M_app / M = (|lambda| / H) (exp(H / |lambda|) - 1) > 1. For each run, kappa is the value for which
the model gives the measured plateau, the mean of M_app / M over the last quarter of the move; its
range comes from the row-to-row standard deviation there. Bad input ends the program with one
line 'error: ...' and exit code 2.
"""
import argparse
import configparser
import csv
import math
import os
import sys

import numpy as np
from scipy.optimize import brentq

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from janssen_fit import PAPER_KAPPA, Bed, base_force  # noqa: E402 - the model code lives there

REQUIRED = ("time", "stage", "wall_velocity", "wall_shift", "F_base", "apparent_mass_over_mass", "H_measured")


class MovingTubeInputError(Exception):
    """Input that cannot be analysed; printed as one line, exit code 2."""


def apparent_mass_ratio(kappa, height, width, wall_friction):
    """M_app / M of the classical Janssen model in a square tube of side `width` (janssen_fit's Eq. 12
    with W = D0 = width and H0 = height; kappa < 0 is friction pulling the grains down)."""
    bed = Bed(depth=width, width0=width, height0=height, weight=1.0, wall_friction=wall_friction)
    return float(base_force("classical", width, bed, kappa))


def fit_kappa(ratio, height, width, wall_friction):
    """The kappa for which the model gives M_app / M = ratio: positive for ratio < 1, negative for
    ratio > 1, None if the ratio is not one the model can give (<= 0, or exactly 1: kappa = 0)."""
    if not ratio > 0 or ratio == 1.0 or not math.isfinite(ratio):
        return None
    f = lambda k: apparent_mass_ratio(k, height, width, wall_friction) - ratio  # noqa: E731
    # M_app / M falls monotonically with kappa; bracket the root on the side the ratio says.
    sign = 1.0 if ratio < 1.0 else -1.0
    low, high = 1e-9, 1e-3
    while sign * f(sign * high) > 0:
        high *= 2.0
        if high > 1e6:
            return None
    return brentq(lambda x: f(sign * x), low, high, xtol=1e-12) * sign


def read_run(folder):
    """The run in `folder`: its CSV columns (as float arrays) and its resolved config."""
    csv_path = os.path.join(folder, "MovingTube.csv")
    ini_path = os.path.join(folder, "MovingTube.resolved.ini")
    if not os.path.isfile(csv_path) or not os.path.isfile(ini_path):
        raise MovingTubeInputError(f"'{folder}' has no MovingTube.csv with its MovingTube.resolved.ini")
    with open(csv_path, newline="") as stream:
        rows = [row for row in csv.reader(stream) if row]
    if len(rows) < 2:
        raise MovingTubeInputError(f"'{csv_path}' has no rows")
    header = [name.strip() for name in rows[0]]
    missing = [name for name in REQUIRED if name not in header]
    if missing:
        raise MovingTubeInputError(f"'{csv_path}' has no column '{missing[0]}' (is it a MovingTube CSV?)")
    try:
        values = np.array([[float(v) for v in row] for row in rows[1:]])
    except ValueError:
        raise MovingTubeInputError(f"'{csv_path}' holds a field that is not a number") from None
    table = {name: values[:, j] for j, name in enumerate(header)}
    config = configparser.ConfigParser()
    config.read(ini_path)
    return table, config


def summarise(folder):
    """One run reduced to what the table and the plot need."""
    table, config = read_run(folder)
    width = config.getfloat("tube", "width")
    wall_friction = config.getfloat("species", "wall_friction")
    moving = config.get("tube", "bed_file", fallback="").strip() != ""
    ratio = table["apparent_mass_over_mass"]
    summary = dict(folder=folder, name=os.path.basename(os.path.normpath(folder)), moving=moving,
                   width=width, wall_friction=wall_friction, table=table)
    if not moving:
        # The settled bed: its last rows, once it is at rest (pour.rest_time).
        rest = table["time"] >= table["time"][-1] - config.getfloat("pour", "rest_time")
        summary.update(velocity=0.0, plateau=float(ratio[rest].mean()), spread=float(ratio[rest].std()),
                       height=float(table["H_measured"][-1]))
        return summary
    # The time since the walls started: each row averages the wall shift v (t - t0) over its interval,
    # so shift / v is the row's mean time since t0 (the first row may be a short one).
    velocity = config.getfloat("tube", "wall_velocity")
    if velocity == 0.0:
        summary["t_move"] = table["time"] - table["time"][0]
    else:
        summary["t_move"] = table["wall_shift"] / velocity
    last_quarter = np.arange(ratio.size) >= ratio.size - max(1, ratio.size // 4)
    summary.update(velocity=velocity, plateau=float(ratio[last_quarter].mean()),
                   spread=float(ratio[last_quarter].std()), height=float(table["H_measured"][0]))
    return summary


def find_runs(root):
    folders = sorted(os.path.join(root, f) for f in os.listdir(root)
                     if os.path.isfile(os.path.join(root, f, "MovingTube.csv")))
    if not folders:
        raise MovingTubeInputError(f"no MovingTube run (a folder with MovingTube.csv) in '{root}'")
    return [summarise(f) for f in folders]


def table_rows(runs):
    rows = []
    for run in runs:
        kappa = fit_kappa(run["plateau"], run["height"], run["width"], run["wall_friction"])
        ends = [fit_kappa(run["plateau"] + s, run["height"], run["width"], run["wall_friction"])
                for s in (-run["spread"], run["spread"])]
        predicted = apparent_mass_ratio(math.copysign(PAPER_KAPPA, run["velocity"]) if run["velocity"] else
                                        PAPER_KAPPA, run["height"], run["width"], run["wall_friction"])
        rows.append(dict(run=run["name"], wall_velocity=run["velocity"], H=run["height"],
                         apparent_mass_over_mass=run["plateau"], row_std=run["spread"],
                         janssen_at_paper_kappa=predicted, kappa=kappa,
                         kappa_low=min((e for e in ends if e is not None), default=None),
                         kappa_high=max((e for e in ends if e is not None), default=None)))
    return rows


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    moving = sorted((r for r in runs if r["moving"]), key=lambda r: r["velocity"])
    colours = plt.cm.coolwarm(np.linspace(0.0, 1.0, max(2, len(moving))))
    for run, colour in zip(moving, colours):
        ax.plot(run["t_move"], run["table"]["apparent_mass_over_mass"], color=colour, lw=1.2,
                label=f"v = {run['velocity']:+.0e} m/s")
    reference = moving[0] if moving else runs[0]
    height, width, mu = reference["height"], reference["width"], reference["wall_friction"]
    for kappa, style, text in ((PAPER_KAPPA, "--", "Janssen, walls up"), (-PAPER_KAPPA, ":", "Janssen, walls down")):
        ax.axhline(apparent_mass_ratio(kappa, height, width, mu), color="k", ls=style, lw=1,
                   label=f"{text} (kappa = {PAPER_KAPPA})")
    for run in runs:
        if not run["moving"]:
            ax.axhline(run["plateau"], color="tab:green", lw=1, label="settled bed, walls at rest")
    ax.axhline(1.0, color="grey", lw=0.8)
    ax.set_yscale("log")
    ticks = [t for t in (0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50) if ax.get_ylim()[0] <= t <= ax.get_ylim()[1]]
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel("time since the walls started [s]")
    ax.set_ylabel("apparent mass / mass  (F_base / M g)")
    ax.set_title(f"Moving tube: D = {width * 1e3:.0f} mm, H = {height * 1e3:.0f} mm, mu_w = {mu}")
    ax.legend(fontsize=7, ncol=2, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="folder with the MovingTube runs, one per subfolder")
    parser.add_argument("-o", "--plot", help="write the plot of apparent mass against time here (PNG)")
    parser.add_argument("--csv", help="write the table as CSV here")
    args = parser.parse_args(argv)
    try:
        if not os.path.isdir(args.folder):
            raise MovingTubeInputError(f"'{args.folder}' is not a folder")
        runs = find_runs(args.folder)
        rows = table_rows(runs)
    except (MovingTubeInputError, configparser.Error, ValueError) as error:
        print(f"error: {str(error).splitlines()[0]}", file=sys.stderr)
        return 2
    fmt = lambda x: "-" if x is None else f"{x:.4g}"  # noqa: E731
    print(f"{'run':>12} {'v [m/s]':>9} {'H [m]':>7} {'M_app/M':>8} {'row std':>8} {'Janssen':>8} "
          f"{'kappa':>8} {'kappa range':>19}")
    for row in rows:
        print(f"{row['run']:>12} {row['wall_velocity']:>9.0e} {row['H']:>7.4f} "
              f"{row['apparent_mass_over_mass']:>8.4f} {row['row_std']:>8.4f} {row['janssen_at_paper_kappa']:>8.4f} "
              f"{fmt(row['kappa']):>8} {fmt(row['kappa_low']):>9} {fmt(row['kappa_high']):>9}")
    print("Janssen: the classical model at the paper's kappa = 0.225 (walls up: kappa; walls down and the "
          "settled bed: -kappa, +kappa); kappa: the value that gives the measured M_app/M (negative: friction "
          "pulls down)")
    if args.csv:
        with open(args.csv, "w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    if args.plot:
        plot(runs, args.plot)
        print(f"plot written to {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
