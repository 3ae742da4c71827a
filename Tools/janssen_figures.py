#!/usr/bin/python3
"""The paper's Figs. 2-5 (Windows-Yule et al., Phys. Rev. E 100, 022902 (2019)) from sweep outputs.

    /usr/bin/python3 Tools/janssen_figures.py fig2 runs/velocity-sweep -o Documentation/figures/fig2.png
    /usr/bin/python3 Tools/janssen_figures.py fig3 runs/velocity-sweep runs/depth-sweep -o Documentation/figures/fig3.png
    /usr/bin/python3 Tools/janssen_figures.py fig4 runs/wall-friction-sweep -o Documentation/figures/fig4.png
    /usr/bin/python3 Tools/janssen_figures.py fig5 runs/free-wall-sweep -o Documentation/figures/fig5.png

fig2  F_base(W) for every moving-wall run (lines, one per wall velocity) and static bed (symbols)
      of the folder, with the classical Janssen fit (dashed). Panel (a) leaves out the fastest wall
      (as the paper does), panel (b) shows every run.
fig3  (a) the runs of the first folder with the classical (dashed) and dynamic (dotted, dash-dot)
      fits; (b) the runs of the second folder, one line per box depth D0, each with both fits.
fig4  one panel per wall friction mu_w in the folder, lines per wall velocity, the dynamic fit.
fig5  free-wall runs, one line per wall mass M_w / M_p, the dynamic fit.

Every fit uses one kappa for all runs of the figure (the paper's practice), fitted jointly as
janssen_fit.py does (relative least squares on W-bin means), unless --kappa gives it (e.g. 0.225,
the paper's value, or the kappa of Fig. 3 for Fig. 5 as the paper does). Beside each PNG a .txt
file lists the command, the runs with the settings in which they differ, the settings they share,
the commands that made each run (from its 'done' file) and the fitted kappas, so that the figure
can be regenerated. Bad input ends the program with one line 'error: ...' and exit code 2.
"""
import argparse
import os
import shlex
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import janssen_fit as jf  # noqa: E402

MODEL_STYLE = {"classical": dict(ls="--", lw=1.4, label="classical Janssen"),
               "dynamic-consistent": dict(ls=":", lw=2.0, label="dynamic (consistent reading)"),
               "dynamic-literal": dict(ls="-.", lw=1.2, label="dynamic (literal reading)")}
MODEL_ORDER = ("classical", "dynamic-consistent", "dynamic-literal")


def dynamic_models(choice):
    """The dynamic models named by --dynamic."""
    return {"both": ["dynamic-consistent", "dynamic-literal"], "consistent": ["dynamic-consistent"],
            "literal": ["dynamic-literal"]}[choice]


def load_folder(folder, bin_width):
    runs = jf.load_runs([folder], bin_width)
    return sorted(runs, key=lambda r: (r.kind != "static", r.setting("wall.velocity", 0.0),
                                       r.setting("free_wall.mass_ratio", 0.0), r.width.min()))


def kappas_for(models, runs, h0_mode, fixed_kappa):
    """One kappa per model for all runs: fitted jointly, or the given --kappa (its error then NaN)."""
    result = {}
    for model in models:
        if fixed_kappa is not None:
            result[model] = (fixed_kappa, float("nan"))
        else:
            points = [(r.beds[h0_mode], r.width, r.force) for r in runs]
            fit = jf.fit_kappa(model, points, h0_mode, tuple(r.name for r in runs))
            result[model] = (fit.kappa, fit.kappa_err)
    return result


def kappa_text(kappa, error):
    return f"kappa = {kappa:.3f}" + (f" +- {error:.2g}" if np.isfinite(error) else "")


def reference_bed(runs, h0_mode):
    """The bed a model curve is drawn for: that of the slowest dynamic run (all strokes of a sweep
    start from the same settled bed), or of the narrowest static bed if there is no dynamic run."""
    dynamic = [r for r in runs if r.kind != "static"]
    if dynamic:
        return min(dynamic, key=lambda r: r.setting("wall.velocity", 0.0)).beds[h0_mode]
    return min(runs, key=lambda r: r.width.min()).beds[h0_mode]


def draw_models(axes, models, kappas, bed, w_max, color="k", labels="full"):
    """The model curves for one bed from its W0 to w_max; labels 'full' (with kappa), 'style' or None."""
    widths = np.linspace(bed.width0, w_max, 300)
    for model in MODEL_ORDER:
        if model not in models:
            continue
        style = dict(MODEL_STYLE[model])
        name = style.pop("label")
        label = {"full": f"{name}, {kappa_text(*kappas[model])}", "style": name, None: None}[labels]
        axes.plot(widths, jf.base_force(model, widths, bed, kappas[model][0]), color=color, label=label, **style)


def velocity_label(run):
    return f"v_w = {run.setting('wall.velocity'):g} m/s"


def draw_runs(axes, runs, label, colors=None):
    """Dynamic runs as lines of their W-bin means, static beds as symbols."""
    dynamic = [r for r in runs if r.kind != "static"]
    cmap = plt.get_cmap("viridis")
    colors = colors or {r.name: cmap(0.9 * k / max(1, len(dynamic) - 1)) for k, r in enumerate(dynamic)}
    for run in dynamic:
        axes.plot(run.width, run.force, "-", lw=1.6, color=colors[run.name], label=label(run),
                  marker="o" if run.width.size < 4 else None)
    static = [r for r in runs if r.kind == "static"]
    if static:
        axes.plot([r.width[0] for r in static], [r.force[0] for r in static], "s", ms=7, mfc="none", mew=1.5,
                  color="tab:red", label="static beds", zorder=5)


def finish(axes, title, weight=None):
    if weight is not None:
        axes.axhline(weight, color="0.6", lw=0.8, ls=(0, (1, 3)), label="bed weight M_p g")
    axes.set_xlabel("box width W [m]")
    axes.set_ylabel("force on the base F_base [N]")
    axes.set_ylim(bottom=0)
    axes.set_title(title, fontsize=10)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7, loc="best")


# ----------------------------------------------------------------------------------------------
# The figures
# ----------------------------------------------------------------------------------------------

def fig2(args):
    runs = load_folder(args.folders[0], args.bin_width)
    fitted = [r for r in runs if not (r.setting("wall.velocity", 0.0) > args.fit_max_velocity)]
    kappas = kappas_for(["classical"], fitted, args.h0, args.kappa)
    velocities = sorted({r.setting("wall.velocity") for r in runs if r.kind == "moving-wall"})
    panels = [("(b) all runs", runs)]
    if len(velocities) > 1:
        fastest = velocities[-1]
        panels.insert(0, (f"(a) without v_w = {fastest:g} m/s",
                          [r for r in runs if r.setting("wall.velocity", 0.0) != fastest]))
    figure, axes_list = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 4.8), squeeze=False)
    bed = reference_bed(runs, args.h0)
    colors = _velocity_colors(runs)
    for axes, (title, chosen) in zip(axes_list[0], panels):
        draw_runs(axes, chosen, velocity_label, colors)
        draw_models(axes, ["classical"], kappas, bed, max(r.width.max() for r in runs))
        finish(axes, title, bed.weight)
    figure.suptitle("Fig. 2: F_base(W) for moving walls and static beds, classical Janssen fit", fontsize=11)
    return figure, runs, {"classical": kappas["classical"]}, fitted


def _velocity_colors(runs):
    cmap = plt.get_cmap("viridis")
    velocities = sorted({r.setting("wall.velocity") for r in runs if r.kind != "static"})
    index = {v: k for k, v in enumerate(velocities)}
    return {r.name: cmap(0.9 * index[r.setting("wall.velocity")] / max(1, len(velocities) - 1))
            for r in runs if r.kind != "static"}


def fig3(args):
    if len(args.folders) != 2:
        raise jf.JanssenInputError("fig3 needs two folders: the velocity sweep (a) and the depth sweep (b)")
    velocity_runs = load_folder(args.folders[0], args.bin_width)
    depth_runs = [r for r in load_folder(args.folders[1], args.bin_width) if r.kind != "static"]
    if not depth_runs:
        raise jf.JanssenInputError(f"'{args.folders[1]}' has no moving-wall run")
    depth_runs += _runs_at_missing_depths(velocity_runs, depth_runs, args.h0)
    models = ["classical"] + dynamic_models(args.dynamic)
    fitted = [r for r in velocity_runs + depth_runs if not (r.setting("wall.velocity", 0.0) > args.fit_max_velocity)]
    kappas = kappas_for(models, fitted, args.h0, args.kappa)
    figure, (left, right) = plt.subplots(1, 2, figsize=(12.4, 4.8))
    draw_runs(left, velocity_runs, velocity_label, _velocity_colors(velocity_runs))
    bed = reference_bed(velocity_runs, args.h0)
    draw_models(left, models, kappas, bed, max(r.width.max() for r in velocity_runs))
    finish(left, "(a) wall velocities", bed.weight)
    cmap = plt.get_cmap("plasma")
    depth_runs.sort(key=lambda r: r.beds[args.h0].depth)
    for k, run in enumerate(depth_runs):
        color = cmap(0.85 * k / max(1, len(depth_runs) - 1))
        run_bed = run.beds[args.h0]
        right.plot(run.width, run.force, "-", lw=1.6, color=color,
                   label=f"D0 = {run_bed.depth:g} m (M_p g = {run_bed.weight:.3g} N)")
        draw_models(right, models, kappas, run_bed, run.width.max(), color=color, labels="style" if k == 0 else None)
    right.set_xlabel("box width W [m]")
    finish(right, f"(b) box depths, v_w = {depth_runs[0].setting('wall.velocity'):g} m/s")
    figure.suptitle("Fig. 3: classical (dashed) and dynamic (dotted, dash-dot) Janssen fits, one kappa each",
                    fontsize=11)
    return figure, velocity_runs + depth_runs, kappas, fitted


def _runs_at_missing_depths(velocity_runs, depth_runs, h0_mode):
    """The velocity sweep's stroke at the depth sweep's wall velocity, if the depth sweep has no run
    at that depth: the depth sweep need not repeat the velocity sweep's bed (D0 = W0 = 0.025 m)."""
    velocity = depth_runs[0].setting("wall.velocity")
    depths = {round(r.beds[h0_mode].depth, 9) for r in depth_runs}
    return [r for r in velocity_runs if r.kind == "moving-wall" and r.setting("wall.velocity", 0.0) == velocity
            and round(r.beds[h0_mode].depth, 9) not in depths]


def fig4(args):
    runs = [r for r in load_folder(args.folders[0], args.bin_width) if r.kind != "static"]
    if not runs:
        raise jf.JanssenInputError(f"'{args.folders[0]}' has no moving-wall run")
    models = dynamic_models(args.dynamic)
    fitted = [r for r in runs if not (r.setting("wall.velocity", 0.0) > args.fit_max_velocity)]
    kappas = kappas_for(models, fitted, args.h0, args.kappa)
    frictions = sorted({r.setting("species.wall_friction") for r in runs})
    figure, axes_list = plt.subplots(1, len(frictions), figsize=(6.2 * len(frictions), 4.8), squeeze=False)
    colors = _velocity_colors(runs)
    for k, (axes, friction) in enumerate(zip(axes_list[0], frictions)):
        chosen = [r for r in runs if r.setting("species.wall_friction") == friction]
        draw_runs(axes, chosen, velocity_label, colors)
        bed = reference_bed(chosen, args.h0)
        draw_models(axes, models, kappas, bed, max(r.width.max() for r in chosen))
        finish(axes, f"({chr(ord('a') + k)}) mu_w = {friction:g}, mu_p = {chosen[0].setting('species.friction'):g}",
               bed.weight)
    figure.suptitle("Fig. 4: wall friction, with the dynamic Janssen fit (one kappa for all)", fontsize=11)
    return figure, runs, kappas, fitted


def fig5(args):
    runs = [r for r in load_folder(args.folders[0], args.bin_width) if r.kind == "free-wall"]
    if not runs:
        raise jf.JanssenInputError(f"'{args.folders[0]}' has no free-wall run")
    models = dynamic_models(args.dynamic)
    kappas = kappas_for(models, runs, args.h0, args.kappa)
    figure, axes = plt.subplots(figsize=(7, 4.8))
    cmap = plt.get_cmap("cividis")
    runs.sort(key=lambda r: r.setting("free_wall.mass_ratio"))
    for k, run in enumerate(runs):
        # A heavy wall may barely move: its few points get symbols so that they stay visible.
        axes.plot(run.width, run.force, "-", lw=1.6, color=cmap(0.9 * k / max(1, len(runs) - 1)),
                  label=f"M_w = {run.setting('free_wall.mass_ratio'):g} M_p",
                  marker="o" if run.width.size < 4 else None)
    bed = runs[0].beds[args.h0]
    draw_models(axes, models, kappas, bed, max(r.width.max() for r in runs))
    finish(axes, "Fig. 5: free walls of several masses, with the dynamic Janssen model", bed.weight)
    return figure, runs, kappas, runs


# ----------------------------------------------------------------------------------------------
# The description file beside the figure
# ----------------------------------------------------------------------------------------------

def flat_config(run):
    """Every key of a run's resolved config as 'section.key' -> value (without output.progress)."""
    return {f"{section}.{key}": value for section in run.config.sections()
            for key, value in run.config.items(section) if f"{section}.{key}" != "output.progress"}


def describe(args, argv, runs, kappas, fitted, png_path):
    """The text that lets a reader regenerate the figure: command, runs and their settings, fits."""
    configs = {run.name: flat_config(run) for run in runs}
    keys = sorted(set().union(*configs.values()))
    common = {k: configs[runs[0].name].get(k) for k in keys
              if all(configs[r.name].get(k) == configs[runs[0].name].get(k) for r in runs)}
    h0_text = "bed height measured at the start of the stroke" if args.h0 == "measured" else "box.model_height"
    bins = f"bin width {args.bin_width} m" if args.bin_width is not None else "bins of one particle diameter"
    how = (", given by --kappa)" if args.kappa is not None
           else f", fitted jointly to {len(fitted)} of the {len(runs)} runs)")
    lines = [f"{os.path.basename(png_path)}: {args.figure} of Windows-Yule et al., Phys. Rev. E 100, 022902 (2019)",
             f"made on {time.strftime('%Y-%m-%d %H:%M')} by",
             "    /usr/bin/python3 Tools/janssen_figures.py " + shlex.join(argv),
             "",
             f"H0 = {args.h0} ({h0_text}); points are W-bin means ({bins}).",
             "Fits (one kappa for all runs of the figure" + how + ":"]
    for model, (kappa, error) in kappas.items():
        lines.append(f"    {model}: {kappa_text(kappa, error)}")
    lines += ["", "Runs (folder: kind, the settings in which the runs differ):"]
    for run in runs:
        differing = " ".join(f"{k}={configs[run.name].get(k, '-')}" for k in keys if k not in common)
        lines.append(f"    {os.path.dirname(run.path)}: {run.kind}, {differing}")
    lines += ["", "Settings common to all runs:"]
    lines += [f"    {k} = {v}" for k, v in common.items()]
    lines += ["", "The commands that made the runs (from their 'done' files; janssen_sweep.py writes them):"]
    for run in runs:
        done = os.path.join(os.path.dirname(run.path), "done")
        command = None
        if os.path.isfile(done):
            with open(done) as stream:
                command = next((line[len("command "):].strip() for line in stream if line.startswith("command ")),
                               None)
        lines.append(f"    {command or '(no done file: ' + os.path.dirname(run.path) + ')'}")
    return "\n".join(lines) + "\n"


FIGURES = {"fig2": fig2, "fig3": fig3, "fig4": fig4, "fig5": fig5}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("figure", choices=sorted(FIGURES), help="which figure")
    parser.add_argument("folders", nargs="+", help="sweep output folders (fig3: velocity sweep, depth sweep)")
    parser.add_argument("-o", "--output", help="PNG file to write (default: <figure>.png); the .txt goes beside it")
    parser.add_argument("--h0", choices=jf.H0_MODES, default="measured",
                        help="H0 of the models: measured bed height at the start of the stroke (default) or "
                             "box.model_height")
    parser.add_argument("--kappa", type=float, help="draw the models with this kappa instead of fitting it")
    parser.add_argument("--dynamic", choices=("both", "consistent", "literal"), default="both",
                        help="which reading(s) of Eq. 17 to draw (default both)")
    parser.add_argument("--bin-width", type=float, help="W bin width [m] (default: one particle diameter)")
    parser.add_argument("--fit-max-velocity", type=float, default=float("inf"),
                        help="fit only runs with wall velocities up to this [m/s] (default: all runs)")
    args = parser.parse_args(argv)
    output = args.output or f"{args.figure}.png"
    try:
        if args.kappa is not None and not args.kappa > 0:
            raise jf.JanssenInputError(f"--kappa {args.kappa} is not positive")
        figure, runs, kappas, fitted = FIGURES[args.figure](args)
        if os.path.dirname(output):
            os.makedirs(os.path.dirname(output), exist_ok=True)
        figure.tight_layout()
        figure.savefig(output, dpi=130)
        text_path = os.path.splitext(output)[0] + ".txt"
        with open(text_path, "w") as stream:
            stream.write(describe(args, argv, runs, kappas, fitted, output))
    except (jf.JanssenInputError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {output} and {text_path}")
    for model, (kappa, error) in kappas.items():
        print(f"  {model}: {kappa_text(kappa, error)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
