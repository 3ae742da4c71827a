#!/usr/bin/python3
"""Fits the classical and the dynamic Janssen models to F_base(W) of JanssenDPM runs.

    /usr/bin/python3 Tools/janssen_fit.py runs/velocity-sweep            # every run below the folder
    /usr/bin/python3 Tools/janssen_fit.py a/MovingWall.csv b/StaticBed.csv --h0 both --csv fits.csv

The models (Windows-Yule et al., Phys. Rev. E 100, 022902 (2019); Documentation/Analysis.md
derives them and explains every choice made here):

  classical           Eqs. 1, 2, 12: F_base = D0 W rho eta g lambda (1 - exp(-H/lambda)),
                      lambda = W D0 / (2 (W + D0) kappa mu_w), H = H0 W0 / W, and rho eta g from the
                      bed's weight (Eq. 13: rho eta g W0 D0 H0 = M_p g).
  dynamic-literal     Eq. 17 as printed: kappa~(W, H) computed with the static lambda of Eq. 2, then
                      Eq. 12 with lambda~ = W D0 / (2 (W + D0) kappa~ mu_w) (Eq. 2 with kappa~).
  dynamic-consistent  the same, but without the extra factor mu that Eq. 8 puts into kappa~
                      (kappa~ of Eq. 17 is mu_w times a Janssen coefficient), i.e.
                      lambda~ = W D0 / (2 (W + D0) kappa~).

Each model has one fitting parameter, the static kappa. What is fitted: the stroke rows
(phase == 1) of moving-wall and free-wall runs, averaged in bins of W (default width: one particle
diameter), and for a static bed (StaticBed) one point, its F_base averaged over its final rest
period, at its width. The noise model is a constant, unknown relative error of every point:
kappa minimises sum (F_model / F_data - 1)^2, and its uncertainty is the square root of the
covariance s^2 (J^T J)^-1 with s^2 = sum r^2 / (n - 1) estimated from the residuals themselves.

H0 (and with it eta) is, by default, the bed height measured at the start of the stroke (the
H_measured column of the first stroke row; a static bed's own final H_measured); --h0 model uses
box.model_height (the paper's H0 = 0.75 m, the height of the box), --h0 both reports both. All
three models depend on kappa and H0 only through kappa H0 W0, so the choice rescales kappa and
changes nothing else; use --h0 model to compare kappa with the paper's 0.225.

Output: a table on stdout, one row per data set, model and H0 choice, and rows for the joint fit of
all data sets with one kappa (as the paper does), its distance from the paper's kappa = 0.225, and
the check of the paper's claim that, with kappa = 0.225 for every case, the dynamic model fits
better than the classical one; --csv writes the same rows as CSV. Bad input (a missing or empty
file, a missing column or config key, a non-positive width) ends the program with one line
'error: ...' on stderr and exit code 2.
"""
import argparse
import configparser
import csv
import math
import os
import sys
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

PAPER_KAPPA = 0.225
MODELS = ("classical", "dynamic-literal", "dynamic-consistent")
DYNAMIC_READINGS = {"dynamic-literal": "literal", "dynamic-consistent": "consistent"}
H0_MODES = ("measured", "model")
REQUIRED_COLUMNS = ("time", "W", "H_model", "H_measured", "F_base", "F_base_over_weight", "phase")
KAPPA_BOUNDS = (1e-4, 1e3)


class JanssenInputError(Exception):
    """Input that cannot be analysed; the CLI prints its message as one line and exits with 2."""


# ----------------------------------------------------------------------------------------------
# The models
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Bed:
    """What the models need to know about one bed: the box depth D0, the reference width W0 and
    height H0 (whose product W0 H0 = W H is the bed's constant cross-section, Eq. 10), the bed's
    weight M_p g, the wall friction mu_w, and the particle density (only to report eta)."""

    depth: float
    width0: float
    height0: float
    weight: float
    wall_friction: float
    density: float = float("nan")

    @property
    def rho_eta_g(self):
        """rho eta g from the bed's weight, Eq. 13: rho eta g W0 D0 H0 = M_p g [N/m^3]."""
        return self.weight / (self.width0 * self.depth * self.height0)

    @property
    def eta(self):
        """The packing fraction eta that Eq. 13 implies for this H0 (g = 9.81 m/s^2)."""
        return self.rho_eta_g / (self.density * 9.81)

    def height(self, width):
        """H(W) = H0 W0 / W: the bed keeps its volume while the box widens (Eq. 10)."""
        return self.height0 * self.width0 / np.asarray(width, dtype=float)


def decay_length(width, depth, kappa, wall_friction):
    """Eq. 2, lambda = W D / (2 (W + D) kappa mu_w): the cross-section over the perimeter, divided by
    the share kappa mu_w of the vertical stress that wall friction takes off per unit of height."""
    width = np.asarray(width, dtype=float)
    return width * depth / (2.0 * (width + depth) * kappa * wall_friction)


def janssen_base_force(width, bed, decay):
    """Eq. 12, F_base = D0 W rho eta g lambda (1 - exp(-H / lambda)), for a given decay length."""
    width = np.asarray(width, dtype=float)
    return bed.depth * width * bed.rho_eta_g * decay * -np.expm1(-bed.height(width) / decay)


def _excess(x):
    """x / (1 - exp(-x)) - 1, computed without cancellation for small x (series x/2 + x^2/12)."""
    x = np.asarray(x, dtype=float)
    small = np.abs(x) < 1e-4
    safe = np.where(small, 1.0, x)
    return np.where(small, x / 2.0 + x * x / 12.0, safe / -np.expm1(-safe) - 1.0)


def dynamic_kappa(width, bed, decay):
    """Eq. 17, kappa~ = W D0 / (2 (W + D0)) [1 / (lambda (1 - exp(-H/lambda))) - W / (W0 H0)].

    Since W / (W0 H0) = 1 / H, the bracket is (1/H) (x / (1 - exp(-x)) - 1) with x = H / lambda; it
    is evaluated in that form, which is the same number without the cancellation of two nearly
    equal terms in shallow beds. kappa~ is the wall's mean frictional stress (M_p g - F_base) /
    A_wall over the base stress, F_base / A_base, when F_base is the Janssen value for lambda."""
    width = np.asarray(width, dtype=float)
    height = bed.height(width)
    return width * bed.depth / (2.0 * (width + bed.depth)) * _excess(height / decay) / height


def dynamic_decay_length(width, bed, kappa, reading):
    """The decay length lambda~ that enters Eq. 12 in the dynamic model, for a static kappa.

    Both readings compute kappa~ from Eq. 17 with the static lambda of Eq. 2 (the paper: "lambda
    retains a dependence on a constant static kappa"). 'literal' then puts kappa~ into Eq. 2 in
    place of kappa, with its factor mu_w. 'consistent' takes into account that Eq. 8 defines kappa
    with a factor mu (kappa~ of Eq. 17 is a frictional-stress ratio, mu_w times a Janssen
    coefficient), so the Janssen coefficient is kappa~ / mu_w and lambda~ = W D0 / (2 (W + D0) kappa~).
    """
    static = decay_length(width, bed.depth, kappa, bed.wall_friction)
    kappa_tilde = dynamic_kappa(width, bed, static)
    if reading == "literal":
        return decay_length(width, bed.depth, kappa_tilde, bed.wall_friction)
    if reading == "consistent":
        return decay_length(width, bed.depth, kappa_tilde / bed.wall_friction, bed.wall_friction)
    raise ValueError(f"unknown reading of Eq. 17 '{reading}' (literal or consistent)")


def fixed_point_height_ratio(wall_factor):
    """The self-consistent reading of Eq. 17, where lambda~ is built from kappa~ itself, as a check.

    With lambda~ = W D0 / (2 (W + D0) c kappa~) (c = mu_w: Eq. 2 with kappa~; c = 1: Eq. 8 without
    its mu) and kappa~ from Eq. 17 with lambda~ in place of lambda, x = H / lambda~ must solve
    phi(x) = x / (1 - exp(-x)) - 1 = x / c. Since phi(0) = 0, phi'(0) = 1/2, phi is convex and
    phi(x) < x, a root x > 0 exists only for 1 < c < 2; it then depends on c alone, so that F_base =
    M_p g (1 - exp(-x)) / x is a fixed share of the weight, with no kappa left to fit. Returns that
    root, or None when there is none (c <= 1 or c >= 2: only x -> 0, no Janssen effect at all).
    Documentation/Analysis.md gives the derivation; it is why this reading is not a model."""
    if not 1.0 < wall_factor < 2.0:
        return None
    from scipy.optimize import brentq
    f = lambda x: float(_excess(x)) - x / wall_factor  # noqa: E731 - negative below the root, positive above
    upper = 1.0
    while f(upper) < 0:
        upper *= 2.0
    return brentq(f, 1e-6, upper, xtol=1e-14)


def model_decay_length(model, width, bed, kappa):
    """The lambda that model puts into Eq. 12 at width W (the static one for the classical model)."""
    if model == "classical":
        return decay_length(width, bed.depth, kappa, bed.wall_friction)
    if model in DYNAMIC_READINGS:
        return dynamic_decay_length(width, bed, kappa, DYNAMIC_READINGS[model])
    raise ValueError(f"unknown model '{model}' (one of {', '.join(MODELS)})")


def base_force(model, width, bed, kappa):
    """F_base(W) [N] of the named model for the static Janssen coefficient kappa."""
    return janssen_base_force(width, bed, model_decay_length(model, width, bed, kappa))


# ----------------------------------------------------------------------------------------------
# Reading runs
# ----------------------------------------------------------------------------------------------

@dataclass
class DataSet:
    """One run reduced to the points that are fitted: bin means of W and F_base (with each bin's
    standard error and row count), the bed for each H0 choice, and the run's resolved config."""

    name: str
    path: str
    kind: str  # "static", "moving-wall" or "free-wall"
    width: np.ndarray
    force: np.ndarray
    force_sem: np.ndarray
    rows: np.ndarray
    beds: dict
    config: configparser.ConfigParser = field(repr=False)

    def setting(self, key, fallback=float("nan")):
        """A number of the resolved config, 'section.key' (fallback when the run has no such key)."""
        return config_number(self.config, key, fallback)


def config_number(config, key, fallback=float("nan")):
    """A number of a resolved config, 'section.key' (fallback when there is no such number)."""
    section, option = key.split(".", 1)
    try:
        return config.getfloat(section, option)
    except (configparser.Error, ValueError):
        return fallback


def _read_table(path):
    """The CSV as a dict of float columns; JanssenInputError for anything that is not such a table."""
    if not os.path.isfile(path):
        raise JanssenInputError(f"cannot read '{path}': no such file")
    with open(path, newline="") as stream:
        lines = [row for row in csv.reader(stream) if row]
    if not lines:
        raise JanssenInputError(f"'{path}' is empty")
    header, body = [name.strip() for name in lines[0]], lines[1:]
    missing = [name for name in REQUIRED_COLUMNS if name not in header]
    if missing:
        raise JanssenInputError(f"'{path}' has no column '{missing[0]}' (is it a Janssen driver's CSV?)")
    if not body:
        raise JanssenInputError(f"'{path}' has a header but no rows")
    values = np.full((len(body), len(header)), np.nan)
    for i, row in enumerate(body):
        if len(row) != len(header):
            raise JanssenInputError(f"'{path}' row {i + 2} has {len(row)} fields, the header {len(header)}")
        try:
            values[i] = [float(v) for v in row]
        except ValueError:
            raise JanssenInputError(f"'{path}' row {i + 2} holds a field that is not a number") from None
    return {name: values[:, j] for j, name in enumerate(header)}


def _read_config(csv_path):
    """The run's <name>.resolved.ini beside its CSV, checked for the keys the models need."""
    ini_path = csv_path[: -len(".csv")] + ".resolved.ini"
    config = configparser.ConfigParser()
    try:
        found = config.read(ini_path)
    except configparser.Error as error:
        raise JanssenInputError(f"the resolved config '{ini_path}' is malformed: "
                                f"{str(error).splitlines()[0]}") from None
    if not found:
        raise JanssenInputError(f"cannot read the run's resolved config '{ini_path}'")
    for key in ("box.width", "box.depth", "box.model_height", "species.wall_friction", "particles.density",
                "particles.diameter"):
        section, option = key.split(".")
        try:
            value = config.getfloat(section, option)
        except (configparser.Error, ValueError):
            raise JanssenInputError(f"'{ini_path}' has no number for '{key}'") from None
        if not value > 0 and key != "species.wall_friction":
            raise JanssenInputError(f"'{ini_path}': {key} = {value} is not positive")
    if not config.getfloat("species", "wall_friction") > 0:
        raise JanssenInputError(f"'{ini_path}': species.wall_friction = 0, so the Janssen models do not apply")
    return config


def run_kind(table):
    """Which driver wrote the run, from its CSV: every Janssen driver reads the same config keys, so
    the config cannot tell. FreeWall writes its wall's velocity; a run with stroke rows (phase 1)
    moved its wall; anything else is a static bed."""
    if "wall_velocity" in table:
        return "free-wall"
    if np.any(table["phase"] == 1):
        return "moving-wall"
    return "static"


def bin_by_width(width, force, bin_width):
    """Means of W and F_base in bins of W of the given width (0: every row its own point).

    Why: consecutive rows of a stroke are strongly correlated and noisy; bins of about one particle
    diameter average the fluctuations without blurring the trend, and give every stretch of W the
    same weight whatever the wall's speed there (a free wall slows down before it stops)."""
    order = np.argsort(width, kind="stable")
    width, force = width[order], force[order]
    if bin_width <= 0:
        return width, force, np.full(width.size, np.nan), np.ones(width.size, dtype=int)
    # The last bin is closed on the right, so that the stroke's end point does not make a bin of its own.
    bins = max(1, math.ceil((width[-1] - width[0]) / bin_width - 1e-9))
    index = np.minimum(np.floor((width - width[0]) / bin_width).astype(int), bins - 1)
    result = []
    for k in np.unique(index):
        chosen = index == k
        n = int(chosen.sum())
        sem = float(np.std(force[chosen], ddof=1) / math.sqrt(n)) if n > 1 else float("nan")
        result.append((float(width[chosen].mean()), float(force[chosen].mean()), sem, n))
    w, f, s, n = (np.array(column) for column in zip(*result))
    return w, f, s, n.astype(int)


def _static_rest_rows(table, config):
    """The rows of a static bed's final rest period (the last fill.rest_time seconds, at least the
    last row): the bed is at rest there, so their mean is its settled F_base."""
    time = table["time"]
    try:
        rest_time = config.getfloat("fill", "rest_time")
    except (configparser.Error, ValueError):
        rest_time = 0.0
    chosen = time >= time[-1] - rest_time
    chosen[-1] = True
    return chosen


def dataset_name(csv_path):
    """A short label: the run's folder name, or the CSV's stem when it is not in a folder of its own."""
    folder = os.path.basename(os.path.dirname(os.path.abspath(csv_path)))
    return folder or os.path.splitext(os.path.basename(csv_path))[0]


def load_run(csv_path, bin_width=None, name=None):
    """Reads one run (CSV and resolved config) into a DataSet; bin_width None = one particle diameter."""
    table = _read_table(csv_path)
    config = _read_config(csv_path)
    width_column = table["W"]
    bad = np.flatnonzero(~(width_column > 0))
    if bad.size:
        raise JanssenInputError(f"'{csv_path}' row {bad[0] + 2}: box width W = {width_column[bad[0]]:g} m "
                                "is not positive")
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = table["F_base"] / table["F_base_over_weight"]
    ratios = ratios[np.isfinite(ratios) & (table["F_base_over_weight"] != 0)]
    if ratios.size == 0:
        raise JanssenInputError(f"'{csv_path}' never has a load on the base, so the bed's weight is unknown")
    weight = float(np.median(ratios))
    kind = run_kind(table)
    if kind == "static":
        if table["phase"][-1] == 0:
            raise JanssenInputError(f"'{csv_path}' has no stroke rows (phase == 1) and ends while still "
                                    "filling (phase 0): the run did not finish")
        chosen = _static_rest_rows(table, config)
        start = chosen  # the bed's own height defines H0 at its own width
    else:
        chosen = table["phase"] == 1
        if not chosen.any():
            raise JanssenInputError(f"'{csv_path}' has no stroke rows (phase == 1): the run did not reach its "
                                    "stroke")
        start = np.zeros_like(chosen)
        start[np.flatnonzero(chosen)[0]] = True
    if bin_width is None:
        bin_width = config.getfloat("particles", "diameter")
    if kind == "static":
        width = np.array([table["W"][chosen].mean()])
        force = np.array([table["F_base"][chosen].mean()])
        n = int(chosen.sum())
        sem = np.array([np.std(table["F_base"][chosen], ddof=1) / math.sqrt(n) if n > 1 else np.nan])
        rows = np.array([n])
    else:
        width, force, sem, rows = bin_by_width(table["W"][chosen], table["F_base"][chosen], bin_width)
    positive = force > 0
    if not positive.all():
        print(f"warning: '{csv_path}': {int((~positive).sum())} point(s) with F_base <= 0 left out of the fit",
              file=sys.stderr)
        width, force, sem, rows = width[positive], force[positive], sem[positive], rows[positive]
    if width.size == 0:
        raise JanssenInputError(f"'{csv_path}' has no point with a positive F_base to fit")

    common = dict(depth=config.getfloat("box", "depth"), weight=weight,
                  wall_friction=config.getfloat("species", "wall_friction"),
                  density=config.getfloat("particles", "density"))
    measured_height0 = float(table["H_measured"][start].mean())
    measured_width0 = float(table["W"][start].mean())
    # Literal H0: box.model_height, with W0 such that W0 H0 = W H_model, the driver's model height.
    model_height0 = config.getfloat("box", "model_height")
    model_cross_section = float(np.median(table["W"][chosen] * table["H_model"][chosen]))
    beds = {"measured": Bed(width0=measured_width0, height0=measured_height0, **common),
            "model": Bed(width0=model_cross_section / model_height0, height0=model_height0, **common)}
    return DataSet(name=name or dataset_name(csv_path), path=csv_path, kind=kind, width=width, force=force,
                   force_sem=sem, rows=rows, beds=beds, config=config)


def find_runs(paths):
    """The run CSVs named by paths: files as given, folders searched recursively for <name>.csv
    files that have a <name>.resolved.ini beside them (so .csv.part and blow-up dumps are skipped)."""
    found = []
    for path in paths:
        if os.path.isdir(path):
            hits = []
            for folder, subfolders, files in os.walk(path):
                subfolders.sort()
                for file in sorted(files):
                    if file.endswith(".csv") and os.path.isfile(os.path.join(folder, file[:-4] + ".resolved.ini")):
                        hits.append(os.path.join(folder, file))
            if not hits:
                raise JanssenInputError(f"no run (a <name>.csv with its <name>.resolved.ini) below '{path}'")
            found.extend(hits)
        elif os.path.exists(path):
            found.append(path)
        else:
            raise JanssenInputError(f"cannot read '{path}': no such file or folder")
    return found


def load_runs(paths, bin_width=None):
    """DataSets for every run named by paths, with labels made unique by their parent folders."""
    csv_paths = find_runs(paths)
    names = [dataset_name(p) for p in csv_paths]
    if len(set(names)) < len(names):
        names = [os.path.relpath(os.path.dirname(os.path.abspath(p))) for p in csv_paths]
    return [load_run(p, bin_width, name) for p, name in zip(csv_paths, names)]


# ----------------------------------------------------------------------------------------------
# Fitting
# ----------------------------------------------------------------------------------------------

@dataclass
class Fit:
    """The result of fitting one model to one or more data sets with one kappa."""

    model: str
    h0_mode: str
    names: tuple
    kappa: float
    kappa_err: float
    at_bound: bool
    n_points: int
    rms_rel: float
    max_rel: float
    lambda_w0: float
    lambda_dyn_w0: float
    rms_rel_paper: float
    max_rel_paper: float
    bed: Bed

    @property
    def label(self):
        return self.names[0] if len(self.names) == 1 else f"joint ({len(self.names)} sets)"


def relative_residuals(model, kappa, points):
    """F_model / F_data - 1 at every point of every (bed, widths, forces) triple."""
    return np.concatenate([base_force(model, w, bed, kappa) / f - 1.0 for bed, w, f in points])


def fit_kappa(model, points, h0_mode="measured", names=("data",), reference=0):
    """Fits one kappa to the points [(bed, widths, forces), ...] by relative least squares.

    The objective is monotonic in kappa for all three models, but flat for very small and very large
    kappa; a scan over a logarithmic grid finds the basin, least_squares polishes. The uncertainty is
    sqrt(s^2 / (J^T J)) with s^2 = sum r^2 / (n - 1): the relative noise level is estimated from the
    scatter of the residuals, so model misfit shows up as a larger uncertainty (NaN with one point,
    which the model passes through exactly, or when kappa ends on a bound of its range). lambda(W0)
    is reported for the bed of points[reference]."""
    grid = np.geomspace(KAPPA_BOUNDS[0] * 10, KAPPA_BOUNDS[1] / 10, 61)
    costs = [np.sum(relative_residuals(model, k, points) ** 2) for k in grid]
    start = float(grid[int(np.nanargmin(costs))])
    solution = least_squares(lambda p: relative_residuals(model, p[0], points), [start], bounds=KAPPA_BOUNDS,
                             x_scale=[start], xtol=1e-12, ftol=1e-12, gtol=1e-12)
    kappa = float(solution.x[0])
    residuals = relative_residuals(model, kappa, points)
    n = residuals.size
    at_bound = not (KAPPA_BOUNDS[0] * 1.001 < kappa < KAPPA_BOUNDS[1] / 1.001)
    jtj = float(solution.jac[:, 0] @ solution.jac[:, 0])
    if n > 1 and jtj > 0 and not at_bound:
        kappa_err = math.sqrt(float(residuals @ residuals) / (n - 1) / jtj)
    else:
        kappa_err = float("nan")
    paper = relative_residuals(model, PAPER_KAPPA, points)
    bed = points[reference][0]
    return Fit(model=model, h0_mode=h0_mode, names=tuple(names), kappa=kappa, kappa_err=kappa_err,
               at_bound=at_bound, n_points=n, rms_rel=float(np.sqrt(np.mean(residuals ** 2))),
               max_rel=float(np.max(np.abs(residuals))),
               lambda_w0=float(decay_length(bed.width0, bed.depth, kappa, bed.wall_friction)),
               lambda_dyn_w0=float(model_decay_length(model, bed.width0, bed, kappa)),
               rms_rel_paper=float(np.sqrt(np.mean(paper ** 2))), max_rel_paper=float(np.max(np.abs(paper))),
               bed=bed)


def fit_datasets(datasets, models=MODELS, h0_modes=("measured",), joint=True):
    """Every model fitted to every data set on its own and, with joint, to all of them at once."""
    fits = []
    for h0_mode in h0_modes:
        for model in models:
            for data in datasets:
                fits.append(fit_kappa(model, [(data.beds[h0_mode], data.width, data.force)], h0_mode,
                                      (data.name,)))
            if joint and len(datasets) > 1:
                points = [(d.beds[h0_mode], d.width, d.force) for d in datasets]
                # lambda(W0) of a joint fit: at the W0 of the first dynamic run (a stroke's start)
                reference = next((k for k, d in enumerate(datasets) if d.kind != "static"), 0)
                fits.append(fit_kappa(model, points, h0_mode, tuple(d.name for d in datasets), reference))
    return fits


# ----------------------------------------------------------------------------------------------
# Reporting
# ----------------------------------------------------------------------------------------------

CSV_COLUMNS = ("dataset", "h0_mode", "model", "n_points", "kappa", "kappa_err", "at_bound", "kappa_minus_paper",
               "lambda_W0", "lambda_dyn_W0", "rms_rel", "max_rel", "rms_rel_paper_kappa", "max_rel_paper_kappa",
               "W0", "H0", "D0", "mu_w", "weight", "eta")


def fit_row(fit):
    """One fit as a dict of CSV_COLUMNS."""
    bed = fit.bed
    return {"dataset": fit.label, "h0_mode": fit.h0_mode, "model": fit.model, "n_points": fit.n_points,
            "kappa": fit.kappa, "kappa_err": fit.kappa_err, "at_bound": int(fit.at_bound),
            "kappa_minus_paper": fit.kappa - PAPER_KAPPA, "lambda_W0": fit.lambda_w0,
            "lambda_dyn_W0": fit.lambda_dyn_w0, "rms_rel": fit.rms_rel, "max_rel": fit.max_rel,
            "rms_rel_paper_kappa": fit.rms_rel_paper, "max_rel_paper_kappa": fit.max_rel_paper,
            "W0": bed.width0, "H0": bed.height0, "D0": bed.depth, "mu_w": bed.wall_friction,
            "weight": bed.weight, "eta": bed.eta}


def write_csv(fits, path):
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=CSV_COLUMNS)
        writer.writeheader()
        for fit in fits:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in fit_row(fit).items()})


def describe_datasets(datasets, h0_modes, out):
    print("data sets (points: W bins of the stroke, or a static bed's settled value):", file=out)
    print(f"  {'name':<24} {'kind':<11} {'points':>6} {'W range [m]':>17} {'M g [N]':>8} {'D0 [m]':>7} "
          f"{'mu_w':>5} " + " ".join(f"{'H0 ' + m + ' [m]':>17} {'eta':>5}" for m in h0_modes), file=out)
    for d in datasets:
        cells = " ".join(f"{d.beds[m].height0:>17.4g} {d.beds[m].eta:>5.3f}" for m in h0_modes)
        print(f"  {d.name:<24} {d.kind:<11} {d.width.size:>6} {d.width.min():>8.4f}-{d.width.max():<8.4f} "
              f"{d.beds['measured'].weight:>8.4g} {d.beds['measured'].depth:>7.4g} "
              f"{d.beds['measured'].wall_friction:>5.3g} {cells}", file=out)


def print_table(fits, out):
    print(f"\n{'data set':<24} {'H0':<8} {'model':<18} {'n':>4} {'kappa':>8} {'+-':>7} {'lambda(W0)':>10} "
          f"{'lambda~(W0)':>11} {'RMS rel':>8} {'max rel':>8} {'RMS@0.225':>9} {'max@0.225':>9}", file=out)
    for fit in fits:
        bound = " (at bound)" if fit.at_bound else ""
        print(f"{fit.label:<24} {fit.h0_mode:<8} {fit.model:<18} {fit.n_points:>4} {fit.kappa:>8.4f} "
              f"{fit.kappa_err:>7.4f} {fit.lambda_w0:>10.4f} {fit.lambda_dyn_w0:>11.4f} {fit.rms_rel:>8.4f} "
              f"{fit.max_rel:>8.4f} {fit.rms_rel_paper:>9.4f} {fit.max_rel_paper:>9.4f}{bound}", file=out)


def print_claims(fits, out):
    """The paper's claims, checked on these data: the joint kappa against 0.225, and whether each
    reading of the dynamic model fits every data set better than the classical model, both with the
    paper's kappa = 0.225 and with each model's own best kappa."""
    print("\nkappa: the static Janssen coefficient; lambda(W0) [m]: Eq. 2 at W0 with it; lambda~(W0) [m]: the "
          "decay length the model puts into Eq. 12 at W0; RMS/max rel: relative residuals F_model/F_data - 1 "
          "at the best kappa and at the paper's kappa = 0.225.", file=out)
    for h0_mode in dict.fromkeys(f.h0_mode for f in fits):
        print(f"\nH0 = {h0_mode}:", file=out)
        chosen = [f for f in fits if f.h0_mode == h0_mode]
        for fit in (f for f in chosen if len(f.names) > 1):
            sigmas = (fit.kappa - PAPER_KAPPA) / fit.kappa_err if fit.kappa_err > 0 else float("nan")
            print(f"  joint {fit.model:<18}: kappa = {fit.kappa:.4f} +- {fit.kappa_err:.4f}, "
                  f"{fit.kappa - PAPER_KAPPA:+.4f} ({100 * (fit.kappa / PAPER_KAPPA - 1):+.1f} %, "
                  f"{sigmas:+.1f} sigma) from the paper's 0.225", file=out)
        singles = {(f.model, f.names[0]): f for f in chosen if len(f.names) == 1}
        names = list(dict.fromkeys(name for _, name in singles))
        for model in (m for m in DYNAMIC_READINGS if any(k[0] == m for k in singles)):
            if not all((("classical", n) in singles and (model, n) in singles) for n in names):
                continue
            at_paper = sum(singles[(model, n)].rms_rel_paper < singles[("classical", n)].rms_rel_paper
                           for n in names)
            # A one-point data set (a static bed) is matched exactly by every model at its own best kappa.
            several = [n for n in names if singles[("classical", n)].n_points > 1]
            at_best = sum(singles[(model, n)].rms_rel < singles[("classical", n)].rms_rel for n in several)
            print(f"  {model}: fits better than classical (smaller RMS) in {at_paper} of {len(names)} data sets "
                  f"with kappa = 0.225 for both; in {at_best} of the {len(several)} with more than one point with "
                  "each model's own best kappa", file=out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("inputs", nargs="+", help="run CSV files, or folders searched for them")
    parser.add_argument("--h0", choices=("measured", "model", "both"), default="measured",
                        help="H0: measured bed height at the start of the stroke (default), box.model_height, "
                             "or both")
    parser.add_argument("--models", nargs="+", choices=MODELS, default=list(MODELS), help="models to fit")
    parser.add_argument("--bin-width", type=float, default=None,
                        help="width of the W bins of a stroke [m] (default: one particle diameter; 0: no bins)")
    parser.add_argument("--no-joint", action="store_true", help="skip the joint fit of all data sets")
    parser.add_argument("--csv", help="also write the table as CSV to this file")
    args = parser.parse_args(argv)
    try:
        if args.bin_width is not None and args.bin_width < 0:
            raise JanssenInputError(f"--bin-width {args.bin_width} is negative")
        datasets = load_runs(args.inputs, args.bin_width)
        h0_modes = H0_MODES if args.h0 == "both" else (args.h0,)
        fits = fit_datasets(datasets, args.models, h0_modes, joint=not args.no_joint)
        if args.csv:
            write_csv(fits, args.csv)
    except (JanssenInputError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    h0_note = {"measured": "H0 = the bed height measured at the start of the stroke (default)",
               "model": "H0 = box.model_height (the paper's literal choice)",
               "both": "H0 both ways: 'measured' = bed height at the start of the stroke (the default), "
                       "'model' = box.model_height (the paper's literal choice)"}[args.h0]
    print(h0_note)
    print("noise model: every point (W bin mean) has the same unknown relative error; kappa minimises "
          "sum (F_model/F_data - 1)^2, +- is 1 sigma from the fit covariance scaled by the residual scatter")
    describe_datasets(datasets, h0_modes, sys.stdout)
    print_table(fits, sys.stdout)
    print_claims(fits, sys.stdout)
    if args.csv:
        print(f"\nwrote {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
