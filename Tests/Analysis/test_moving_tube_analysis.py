"""Tools/moving_tube_analysis.py: the square-tube Janssen formula it takes from janssen_fit.py, the
inversion for kappa, and its command line on a small synthetic run folder."""
import math
import os
import subprocess
import sys

import pytest

TOOLS = os.path.join(os.path.dirname(__file__), "..", "..", "Tools")
sys.path.insert(0, TOOLS)
import moving_tube_analysis as tube  # noqa: E402


def test_square_tube_formula_by_hand():
    # D = 0.025 m, mu_w = 0.5, kappa = 0.25: lambda = D / (4 kappa mu_w) = 0.05 m; with H = lambda,
    # walls up give 1 - 1/e, walls down (kappa < 0) give e - 1.
    assert tube.apparent_mass_ratio(0.25, 0.05, 0.025, 0.5) == pytest.approx(1 - math.exp(-1), rel=1e-12)
    assert tube.apparent_mass_ratio(-0.25, 0.05, 0.025, 0.5) == pytest.approx(math.e - 1, rel=1e-12)


@pytest.mark.parametrize("kappa", [0.05, 0.225, 1.3, -0.05, -0.225, -1.3])
def test_fit_kappa_inverts_the_model(kappa):
    ratio = tube.apparent_mass_ratio(kappa, 0.2, 0.025, 0.5)
    assert tube.fit_kappa(ratio, 0.2, 0.025, 0.5) == pytest.approx(kappa, rel=1e-8)


def test_no_kappa_for_impossible_ratios():
    assert tube.fit_kappa(0.0, 0.2, 0.025, 0.5) is None
    assert tube.fit_kappa(1.0, 0.2, 0.025, 0.5) is None


def write_run(folder, velocity, ratio, rows=20):
    os.makedirs(folder)
    with open(os.path.join(folder, "MovingTube.csv"), "w") as out:
        out.write("time,stage,wall_velocity,wall_shift,F_base,apparent_mass_over_mass,H_measured\n")
        for k in range(rows):
            out.write(f"{1.0 + 0.005 * (k + 0.5)},1,{velocity},{velocity * 0.005 * (k + 0.5)},{ratio * 1.9},{ratio},0.2\n")
    with open(os.path.join(folder, "MovingTube.resolved.ini"), "w") as out:
        out.write("[output]\ncsv_interval = 0.005\n[pour]\nrest_time = 0.05\n"
                  "[species]\nwall_friction = 0.5\n"
                  f"[tube]\nwidth = 0.025\nbed_file = bed.restart\nwall_velocity = {velocity}\n")


def test_command_line_table_and_plot(tmp_path):
    ratio = tube.apparent_mass_ratio(0.3, 0.2, 0.025, 0.5)
    write_run(tmp_path / "up", 1e-3, ratio)
    result = subprocess.run([sys.executable, os.path.join(TOOLS, "moving_tube_analysis.py"), str(tmp_path),
                             "-o", str(tmp_path / "plot.png"), "--csv", str(tmp_path / "table.csv")],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert " 0.3 " in result.stdout  # the fitted kappa
    assert (tmp_path / "plot.png").stat().st_size > 1000


def test_bad_folder_is_one_line_error(tmp_path):
    result = subprocess.run([sys.executable, os.path.join(TOOLS, "moving_tube_analysis.py"), str(tmp_path)],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("error: ")
