#!/usr/bin/python3
"""Speed against accuracy: reduces the runs of Tools/sweeps/trade-study.ini to what each knob costs
and what it buys.

    /usr/bin/python3 Tools/trade_study.py runs/trade-study -o Documentation/figures/trade-study

For every completed case of the sweep folder (a case folder with a 'done' file, see
Tools/janssen_sweep.py) it records the CPU and wall-clock time, the particle-timesteps and their
rate per CPU second, the largest and the mean relative overlap (max_relative_overlap column, over
the stroke or the final rest), and F_base / M g. The cases are grouped by the knob they turn, by
name, as the sweep file names them:

    contact time   tc<value>          parameter species.contact_time, reference: the smallest
    time step      dt<value> + tc1e-4 parameter time.step_fraction, reference: the smallest
    wall velocity  v<value>           parameter wall.velocity, reference: the smallest
    tc = 1e-6 window  window-tc<value>  parameter species.contact_time, reference: the smallest
    static beds    bed-tc<value>      F_base / M g of the re-settled beds, reference: the smallest tc
    static beds    pour-tc<value> + pour  the same for beds poured at each tc
    fill protocol  static-<protocol>-W<width>  drop against batches at each width

Within a group, each moving-wall run's F_base(W) is averaged in bins of W (the group's bin width:
fluctuations average out, the trend stays), interpolated onto the reference run's bin centres
inside the common W range, and compared: RMS and maximum of F / F_ref - 1. The reference itself
scores zero; its own noise is estimated from the scatter of its rows about a straight line in
each bin (a deviation below about twice that is not resolved). Because single bins are noisy, each
run's classical Janssen kappa (janssen_fit.py, H0 = box.model_height) is also fitted, and its
relative change from the reference's kappa reported: one number from the whole stroke. The
"systematic" deviation is the RMS with the two runs' expected bin noise taken out in quadrature.
A setting is "within X %" when both its systematic deviation and its kappa change are.

Output (PREFIX from -o): PREFIX.csv (one row per case and group), PREFIX.md (the same as a
Markdown table), PREFIX_pareto.png (CPU time against the systematic
deviation), PREFIX_overlays.png (F_base(W) of each group), and a summary on stdout: per group the
cheapest setting within 2 % and 5 % RMS of its reference, and the quasistatic criterion of the
paper's Sec. III D (tau_w = d / v_w against tau_g = sqrt(2 d / g)). Bad input (no such folder, no
completed case, a group without its reference) ends with one line 'error: ...' and exit code 2.
"""
import argparse
import configparser
import csv
import math
import os
import re
import sys
from dataclasses import dataclass, field

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import janssen_fit as jf  # noqa: E402  (the project's CSV reader and W binning)

GRAVITY = 9.81


@dataclass
class Group:
    """Cases that turn one knob: their names, the knob's config key, the W bin width of the
    comparison (m), and whether the reference is the case with the smallest knob value."""

    title: str
    pattern: str
    key: str
    bin_width: float
    extra: tuple = ()
    kind: str = "stroke"  # "stroke": compare F_base(W); "static": compare settled F_base / M g


GROUPS = (
    Group("contact time", r"tc[0-9.e+-]+", "species.contact_time", 2.5e-3),
    Group("time step", r"dt[0-9.e+-]+", "time.step_fraction", 2.5e-3, extra=("tc1e-4",)),
    Group("wall velocity", r"v[0-9.e+-]+", "wall.velocity", 2.5e-3),
    Group("tc window", r"window-tc[0-9.e+-]+", "species.contact_time", 2.5e-4),
    Group("re-settled static beds", r"bed-tc[0-9.e+-]+", "species.contact_time", 0.0, kind="static"),
    Group("poured static beds", r"pour-tc[0-9.e+-]+", "species.contact_time", 0.0, extra=("pour",), kind="static"),
)
PROTOCOL_PATTERN = re.compile(r"static-(?P<protocol>[a-z]+)-W(?P<width>[0-9.e+-]+)")


@dataclass
class Case:
    name: str
    folder: str
    csv_path: str
    config: configparser.ConfigParser
    done: dict
    table: dict
    particles: int
    steps: int
    results: dict = field(default_factory=dict)  # costs and overlaps of the run
    deviations: dict = field(default_factory=dict)  # group title -> deviation from that group's reference

    def setting(self, key, fallback=float("nan")):
        return jf.config_number(self.config, key, fallback)

    @property
    def cpu_time(self):
        return float(self.done.get("cpu_time_s", "nan"))

    @property
    def wall_time(self):
        return float(self.done.get("wall_time_s", "nan"))


def read_done(path):
    values = {}
    with open(path) as stream:
        for line in stream:
            key, _, value = line.rstrip("\n").partition(" ")
            values[key] = value
    return values


def load_cases(folder):
    """Every completed case below the sweep folder."""
    if not os.path.isdir(folder):
        raise jf.JanssenInputError(f"'{folder}' is not a folder")
    cases = {}
    for name in sorted(os.listdir(folder)):
        case_folder = os.path.join(folder, name)
        if not os.path.isfile(os.path.join(case_folder, "done")):
            continue
        csvs = [f for f in os.listdir(case_folder) if f.endswith(".csv") and not f.endswith("_profile.csv")]
        if len(csvs) != 1:
            continue
        csv_path = os.path.join(case_folder, csvs[0])
        table = jf._read_table(csv_path)
        config = jf._read_config(csv_path)
        particles = int(config.getfloat("particles", "count"))
        cases[name] = Case(name=name, folder=case_folder, csv_path=csv_path, config=config,
                           done=read_done(os.path.join(case_folder, "done")), table=table, particles=particles,
                           steps=int(table["step"][-1]))
    if not cases:
        raise jf.JanssenInputError(f"'{folder}' has no completed case (no case folder with a 'done' file)")
    return cases


def relevant_rows(case):
    """The stroke rows of a moving-wall run, or the final rest rows of a static bed."""
    stroke = case.table["phase"] == 1
    if stroke.any():
        return stroke
    return jf._static_rest_rows(case.table, case.config)


def describe_costs(case):
    rows = relevant_rows(case)
    overlap = case.table.get("max_relative_overlap")
    weight_ratio = case.table["F_base_over_weight"][rows]
    particle_steps = case.particles * case.steps
    case.results.update(
        particles=case.particles, steps=case.steps, particle_timesteps=particle_steps,
        wall_time_s=case.wall_time, cpu_time_s=case.cpu_time,
        particle_timesteps_per_cpu_s=particle_steps / case.cpu_time if case.cpu_time > 0 else float("nan"),
        max_overlap=float(np.max(overlap[rows])) if overlap is not None else float("nan"),
        mean_overlap=float(np.mean(overlap[rows])) if overlap is not None else float("nan"),
        F_base_over_weight=float(np.mean(weight_ratio)),
        contact_time=case.setting("species.contact_time"), step_fraction=case.setting("time.step_fraction"),
        wall_velocity=case.setting("wall.velocity"), protocol=case.config.get("fill", "protocol", fallback=""),
        width=float(case.table["W"][rows][0]))


def binned_curve(case, bin_width):
    """W-bin means of the stroke's F_base and their standard errors."""
    data = jf.load_run(case.csv_path, bin_width=bin_width, name=case.name)
    return data.width, data.force, data.force_sem


def bin_noise(case, bin_width):
    """The relative noise of a run's W-bin means: in each bin, the scatter of F_base about a straight
    line through the bin's rows (so that the trend inside a bin is not counted), divided by the
    square root of the rows and by the bin's mean; the RMS over the bins."""
    rows = relevant_rows(case)
    width, force = case.table["W"][rows], case.table["F_base"][rows]
    index = np.floor((width - width.min()) / bin_width).astype(int)
    noise = []
    for k in np.unique(index):
        chosen = index == k
        if chosen.sum() < 4:
            continue
        line = np.polyfit(width[chosen], force[chosen], 1)
        scatter = np.std(force[chosen] - np.polyval(line, width[chosen]), ddof=2)
        noise.append(scatter / math.sqrt(chosen.sum()) / abs(force[chosen].mean()))
    return float(np.sqrt(np.mean(np.square(noise)))) if noise else float("nan")


def classical_kappa(case):
    """The classical Janssen kappa of the run's whole stroke (H0 = box.model_height, bins of one
    diameter), with its uncertainty: one number that uses every row, so it resolves changes far
    smaller than the scatter of single W bins."""
    data = jf.load_run(case.csv_path, name=case.name)
    fit = jf.fit_kappa("classical", [(data.beds["model"], data.width, data.force)], "model", (case.name,))
    return fit.kappa, fit.kappa_err


def compare_to_reference(title, members, reference, bin_width):
    """RMS and maximum relative deviation of each member's F_base(W) from the reference's, and the
    relative change of its classical kappa."""
    w_ref, f_ref, _ = binned_curve(reference, bin_width)
    noise = bin_noise(reference, bin_width)
    kappa_ref, _ = classical_kappa(reference)
    for case in members:
        kappa, kappa_err = classical_kappa(case)
        own_noise = bin_noise(case, bin_width)
        w, f, _ = binned_curve(case, bin_width)
        inside = (w_ref >= w.min()) & (w_ref <= w.max())
        if inside.sum() < 2:
            raise jf.JanssenInputError(f"case '{case.name}' and its reference '{reference.name}' share less "
                                       "than two W bins")
        deviation = np.interp(w_ref[inside], w, f) / f_ref[inside] - 1.0
        rms = float(np.sqrt(np.mean(deviation ** 2)))
        # What the scatter of the two runs' bin means alone would give, taken out in quadrature.
        expected_from_noise = 0.0 if case is reference else math.hypot(noise, own_noise)
        systematic = math.sqrt(max(0.0, rms ** 2 - expected_from_noise ** 2)) if math.isfinite(expected_from_noise) else rms
        case.deviations[title] = dict(reference=reference.name, rms_deviation=rms, systematic_deviation=systematic,
                                      max_deviation=float(np.max(np.abs(deviation))), reference_noise=noise,
                                      compared_from=float(w_ref[inside].min()),
                                      compared_to=float(w_ref[inside].max()), kappa=kappa, kappa_err=kappa_err,
                                      kappa_deviation=kappa / kappa_ref - 1.0)


def group_members(group, cases):
    pattern = re.compile(group.pattern + r"$")
    return [c for name, c in cases.items() if pattern.fullmatch(name) or name in group.extra]


def analyse(cases):
    """Costs of every case, deviations within each group; returns {group title: (members, reference)}."""
    for case in cases.values():
        describe_costs(case)
    groups = {}
    for group in GROUPS:
        members = group_members(group, cases)
        if len(members) < 2 or all(c.name in group.extra for c in members):
            continue  # nothing to compare
        members.sort(key=lambda c: c.setting(group.key))
        reference = members[0]
        if group.kind == "stroke":
            compare_to_reference(group.title, members, reference, group.bin_width)
        else:
            ref_ratio = reference.results["F_base_over_weight"]
            for case in members:
                deviation = abs(case.results["F_base_over_weight"] / ref_ratio - 1.0)
                case.deviations[group.title] = dict(reference=reference.name, rms_deviation=deviation,
                                                    max_deviation=deviation)
        groups[group.title] = (group, members, reference)
    protocols = {}
    for name, case in cases.items():
        match = PROTOCOL_PATTERN.fullmatch(name)
        if match:
            protocols.setdefault(match["width"], {})[match["protocol"]] = case
    for by_protocol in protocols.values():
        if "drop" in by_protocol:
            drop = by_protocol["drop"].results["F_base_over_weight"]
            for case in by_protocol.values():
                deviation = abs(case.results["F_base_over_weight"] / drop - 1.0)
                case.deviations["fill protocol"] = dict(reference=by_protocol["drop"].name, rms_deviation=deviation,
                                                        max_deviation=deviation)
    return groups, protocols


CSV_COLUMNS = ("case", "group", "reference", "contact_time", "step_fraction", "wall_velocity", "protocol", "width",
               "particles", "steps", "particle_timesteps", "wall_time_s", "cpu_time_s",
               "particle_timesteps_per_cpu_s", "max_overlap", "mean_overlap", "F_base_over_weight",
               "rms_deviation", "systematic_deviation", "max_deviation", "reference_noise", "compared_from", "compared_to", "kappa",
               "kappa_err", "kappa_deviation")


def write_csv(cases, path):
    """One row per case and group it belongs to (a case of two groups has two rows; a case of none,
    such as the poured bed, one row without a deviation)."""
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(CSV_COLUMNS)
        for case in cases.values():
            for title, deviation in case.deviations.items() or [("", {})]:
                values = dict(case.results, **deviation, case=case.name, group=title)
                writer.writerow([_format(values.get(column, "")) for column in CSV_COLUMNS])


def _format(value):
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    return value


def cheapest_within(title, members, tolerance):
    """The cheapest (CPU time) member whose RMS deviation is within the tolerance, or None."""
    def within(case):
        d = case.deviations.get(title, {})
        kappa_change = abs(d.get("kappa_deviation", 0.0))
        return d.get("systematic_deviation", d.get("rms_deviation", math.inf)) <= tolerance and not kappa_change > tolerance

    good = [c for c in members if within(c)]
    return min(good, key=lambda c: c.results["cpu_time_s"]) if good else None


def print_summary(cases, groups, protocols, out=None):
    out = out or sys.stdout
    print(f"{'case':<22} {'group':<22} {'CPU s':>8} {'pts/CPU s':>10} {'max ovl':>8} {'F/Mg':>7} "
          f"{'RMS dev':>8} {'syst.':>7} {'max dev':>8} {'kappa':>14} {'dkappa':>7}", file=out)
    ungrouped = [("", c) for c in cases.values() if not c.deviations]
    for group_title, case in ordered_memberships(cases) + ungrouped:
        r, d = case.results, case.deviations.get(group_title, {})
        print(f"{case.name:<22} {group_title or '-':<22} {r['cpu_time_s']:8.1f} "
              f"{r['particle_timesteps_per_cpu_s']:10.3g} {100 * r['max_overlap']:7.3g}% {r['F_base_over_weight']:7.4f} "
              f"{d.get('rms_deviation', math.nan):8.2%} {d.get('systematic_deviation', math.nan):7.2%} "
              f"{d.get('max_deviation', math.nan):8.2%} "
              f"{d.get('kappa', math.nan):7.4f}+-{d.get('kappa_err', math.nan):.4f} "
              f"{d.get('kappa_deviation', math.nan):7.2%}", file=out)
    print(file=out)
    for title, (group, members, reference) in groups.items():
        noise = reference.deviations[title].get("reference_noise", math.nan)
        line = f"{title}: reference {reference.name}"
        if math.isfinite(noise):
            line += f" (its bin-mean noise {noise:.2%})"
        print(line, file=out)
        for tolerance in (0.02, 0.05):
            best = cheapest_within(title, members, tolerance)
            text = (f"{best.name} ({group.key} = {best.setting(group.key):g}, {best.results['cpu_time_s']:.0f} s CPU)"
                    if best else "none")
            print(f"  cheapest within {tolerance:.0%}: {text}", file=out)
    for width, by_protocol in sorted(protocols.items()):
        text = ", ".join(f"{p}: F/Mg = {c.results['F_base_over_weight']:.3f}" for p, c in sorted(by_protocol.items()))
        print(f"fill protocol at W = {width} m: {text}", file=out)
    velocity = groups.get("wall velocity")
    if velocity:
        _, members, _ = velocity
        diameter = members[0].setting("particles.diameter")
        tau_g = math.sqrt(2 * diameter / GRAVITY)
        print(f"quasistatic criterion (Sec. III D): tau_g = sqrt(2 d / g) = {tau_g * 1e3:.1f} ms, "
              f"tau_w = d / v_w equals it at v_w = {diameter / tau_g:.3f} m/s", file=out)
        for case in members:
            v = case.setting("wall.velocity")
            print(f"  v_w = {v:g} m/s: tau_w / tau_g = {diameter / v / tau_g:7.2f}, RMS deviation "
                  f"{case.deviations['wall velocity']['rms_deviation']:.2%}", file=out)


def ordered_memberships(cases):
    """(group title, case) for every case of every group, the groups in GROUPS order, each sorted
    by its knob (the fill protocol by width, then protocol)."""
    result = []
    for group in GROUPS:
        members = [c for c in cases.values() if group.title in c.deviations]
        result += [(group.title, c) for c in sorted(members, key=lambda c: c.setting(group.key))]
    protocol = [c for c in cases.values() if "fill protocol" in c.deviations]
    result += [("fill protocol", c) for c in sorted(protocol, key=lambda c: (c.results["width"], c.results["protocol"]))]
    return result


def write_markdown(cases, path):
    """The per-case table as Markdown, for Documentation/SpeedAccuracy.md."""
    lines = ["| case | knob | CPU s | particle-steps / CPU s | largest overlap / d | mean overlap / d | F_base / M g "
             "| RMS dev. | systematic | kappa | kappa change |", "|" + " --- |" * 11]
    for group_title, case in ordered_memberships(cases):
        r, d = case.results, case.deviations[group_title]
        reference = " (reference)" if d.get("reference") == case.name else ""
        kappa = (f"{d['kappa']:.4f} +- {d['kappa_err']:.4f}" if math.isfinite(d.get("kappa", math.nan)) else "-")
        change = f"{d['kappa_deviation']:+.1%}" if math.isfinite(d.get("kappa_deviation", math.nan)) else "-"
        lines.append(f"| {case.name}{reference} | {group_title} | {r['cpu_time_s']:.0f} | "
                     f"{r['particle_timesteps_per_cpu_s']:.3g} | {100 * r['max_overlap']:.3g} % | {100 * r['mean_overlap']:.3g} % | "
                     f"{r['F_base_over_weight']:.3f} | {d['rms_deviation']:.1%} | "
                     f"{d.get('systematic_deviation', d['rms_deviation']):.1%} | {kappa} | {change} |")
    with open(path, "w") as stream:
        stream.write("\n".join(lines) + "\n")


def plot(cases, groups, prefix):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    markers = {"contact time": "o", "time step": "s", "wall velocity": "^", "tc window": "D"}
    figure, axes = plt.subplots(figsize=(7.5, 5.2))
    for title, (group, members, reference) in groups.items():
        if group.kind != "stroke":
            continue
        chosen = [c for c in members if c is not reference]
        x = [c.results["cpu_time_s"] for c in chosen]
        y = [max(c.deviations[title]["systematic_deviation"], 1e-3) for c in chosen]
        axes.scatter(x, y, marker=markers.get(title, "o"), s=40, label=f"{title} (ref. {reference.name})")
        for case, xi, yi in zip(chosen, x, y):
            axes.annotate(case.name, (xi, yi), fontsize=6, xytext=(3, 3), textcoords="offset points")
    axes.axhline(0.02, color="0.5", lw=0.8, ls="--", label="2 %")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("CPU time of the run [s] (one core, 2-core shared machine)")
    axes.set_ylabel("systematic RMS deviation of F_base(W) from the reference\n(bin noise taken out; 0 drawn at 1e-3)")
    axes.set_title("Speed against accuracy: each knob against its most accurate setting", fontsize=10)
    axes.grid(alpha=0.3, which="both")
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(prefix + "_pareto.png", dpi=130)
    plt.close(figure)

    stroke_groups = [(t, g) for t, g in groups.items() if g[0].kind == "stroke"]
    figure, axes_list = plt.subplots(1, len(stroke_groups), figsize=(5.2 * len(stroke_groups), 4.4), squeeze=False)
    for axes, (title, (group, members, reference)) in zip(axes_list[0], stroke_groups):
        cmap = plt.get_cmap("viridis")
        for k, case in enumerate(members):
            w, f, _ = binned_curve(case, group.bin_width)
            axes.plot(w, f, "-", lw=2.4 if case is reference else 1.2, color=cmap(0.9 * k / max(1, len(members) - 1)),
                      label=f"{group.key.split('.')[-1]} = {case.setting(group.key):g}"
                            + (" (reference)" if case is reference else ""))
        axes.set_xlabel("box width W [m]")
        axes.set_ylabel("F_base [N] (bin means)")
        axes.set_title(title, fontsize=10)
        axes.grid(alpha=0.3)
        axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(prefix + "_overlays.png", dpi=130)
    plt.close(figure)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", help="the trade study's sweep output folder")
    parser.add_argument("-o", "--output", default=None,
                        help="prefix of the output files (default: FOLDER/trade-study)")
    parser.add_argument("--no-plots", action="store_true", help="write the CSV and the summary only")
    args = parser.parse_args(argv)
    try:
        cases = load_cases(args.folder)
        groups, protocols = analyse(cases)
        prefix = args.output or os.path.join(args.folder, "trade-study")
        if os.path.dirname(prefix):
            os.makedirs(os.path.dirname(prefix), exist_ok=True)
        write_csv(cases, prefix + ".csv")
        write_markdown(cases, prefix + ".md")
        print_summary(cases, groups, protocols)
        if not args.no_plots:
            plot(cases, groups, prefix)
        print(f"wrote {prefix}.csv, {prefix}.md" + ("" if args.no_plots else f", {prefix}_pareto.png, {prefix}_overlays.png"))
    except (jf.JanssenInputError, OSError, KeyError, configparser.Error) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
