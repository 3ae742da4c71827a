"""Writes run folders that look like a Janssen driver's output (<name>.csv with the columns the
analysis reads, and <name>.resolved.ini), with F_base from a model of known kappa plus relative
Gaussian noise, for the CLI and figure tests."""
import os

import numpy as np

import reference_models

HEADER = ("time,step,kinetic_energy,W,H_model,H_measured,F_base,F_side_vertical,F_base_over_weight,"
          "x0_normal,x1_normal,y0_normal,y1_normal,phase")


def write_run(folder, kind="moving-wall", model="classical", kappa=0.225, noise=0.02, seed=1, depth=0.025,
              width0=0.025, height0=0.6, model_height=0.75, weight=5.0, wall_friction=0.5, velocity=0.1,
              end_width=0.25, mass_ratio=0.25, rows=200, name=None):
    """One run; returns the CSV path. A static bed (kind 'static') sits at width0 all along."""
    name = name or {"static": "StaticBed", "moving-wall": "MovingWall", "free-wall": "FreeWall"}[kind]
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(seed)
    lines = [HEADER]
    # Two filling rows (phase 0 and a fractional one), as a real run has before its stroke.
    for k, phase in enumerate((0.0, 0.4)):
        f = reference_models.classical(width0, depth, width0, height0, weight, wall_friction, kappa)
        lines.append(_row(0.005 * (k + 1), width0, width0 * model_height / width0, height0, f, weight, phase))
    if kind == "static":
        widths = np.full(rows, width0)
    else:
        widths = np.linspace(width0, end_width, rows)
    for k, w in enumerate(widths):
        f = reference_models.force(model, w, depth, width0, height0, weight, wall_friction, kappa)
        f *= 1.0 + noise * rng.standard_normal()
        phase = 0.0 if kind == "static" else 1.0
        lines.append(_row(0.01 + 0.005 * (k + 1), w, model_height * width0 / w, height0 * width0 / w, f, weight,
                          phase))
    if kind == "static":
        lines[-1] = lines[-1].rsplit(",", 1)[0] + ",0.04"  # the last row reaches the Done phase
    if kind == "free-wall":
        # FreeWall's own column, by which the tools recognise its runs.
        lines = [lines[0] + ",wall_velocity"] + [line + ",0" for line in lines[1:]]
    with open(os.path.join(folder, name + ".csv"), "w") as stream:
        stream.write("\n".join(lines) + "\n")
    sections = {
        "time": {"max": 100},
        "output": {"name": name, "csv_interval": 0.005, "progress": "false"},
        "box": {"width": width0, "depth": depth, "model_height": model_height},
        "particles": {"count": 3183, "diameter": 0.005, "polydispersity": 0.05, "density": 2500},
        "species": {"contact_time": 1e-4, "restitution": 0.8, "friction": 0.5, "wall_friction": wall_friction},
        "fill": {"protocol": "drop", "rest_time": 0.05, "bed_file": ""},
    }
    # Every Janssen driver writes both stroke sections (they share their keys).
    sections["wall"] = {"velocity": velocity, "end_width": end_width}
    sections["free_wall"] = {"mass_ratio": mass_ratio, "base_friction": 0.5, "end_width": end_width}
    with open(os.path.join(folder, name + ".resolved.ini"), "w") as stream:
        stream.write("; synthetic run written by Tests/Analysis/synthetic_runs.py\n")
        for section, values in sections.items():
            stream.write(f"[{section}]\n" + "".join(f"{k}={v}\n" for k, v in values.items()))
    return os.path.join(folder, name + ".csv")


def _row(time, w, h_model, h_measured, f, weight, phase):
    return (f"{time:.6g},{int(time / 2e-6)},0,{w:.17g},{h_model:.17g},{h_measured:.17g},{f:.17g},"
            f"{weight - f:.17g},{f / weight:.17g},0,0,0,0,{phase:g}")
