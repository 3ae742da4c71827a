"""Tools/janssen_figures.py on synthetic sweep folders: every figure is written as a PNG with its
description file, the fits recover the synthetic kappa, and bad input is one line and exit 2."""
import os
import subprocess
import sys

import pytest

import janssen_figures
from synthetic_runs import write_run

TOOL = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "Tools",
                    "janssen_figures.py")


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweeps")
    for k, v in enumerate((0.05, 0.1, 0.5)):
        write_run(root / "velocity" / f"v{v}", model="dynamic-consistent", kappa=0.3, velocity=v, seed=k, rows=120)
    for w, h in ((0.05, 0.3), (0.1, 0.15)):
        write_run(root / "velocity" / f"static-W{w}", kind="static", model="dynamic-consistent", kappa=0.3,
                  width0=w, height0=h)
    for k, d in enumerate((0.025, 0.05, 0.1)):
        write_run(root / "depth" / f"D{d}", model="dynamic-consistent", kappa=0.3, depth=d, weight=5.0 * d / 0.025,
                  seed=10 + k, rows=120)
    for k, (mu, v) in enumerate(((0.25, 0.05), (0.25, 0.1), (1.0, 0.05), (1.0, 0.1))):
        write_run(root / "friction" / f"mu{mu}-v{v}", model="dynamic-consistent", kappa=0.3, wall_friction=mu,
                  velocity=v, seed=20 + k, rows=120)
    for k, m in enumerate((0.0625, 0.25, 1.0)):
        write_run(root / "free" / f"M{m}", kind="free-wall", model="dynamic-consistent", kappa=0.3, mass_ratio=m,
                  end_width=0.25 - 0.05 * k, seed=30 + k, rows=60)
    return root


@pytest.mark.parametrize("figure, folders", [("fig2", ["velocity"]), ("fig3", ["velocity", "depth"]),
                                             ("fig4", ["friction"]), ("fig5", ["free"])])
def test_every_figure_is_written_with_its_description(sweeps, tmp_path, capsys, figure, folders):
    output = tmp_path / "figures" / f"{figure}.png"
    code = janssen_figures.main([figure, *[str(sweeps / f) for f in folders], "-o", str(output)])
    assert code == 0
    assert output.stat().st_size > 10000 and output.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = (tmp_path / "figures" / f"{figure}.txt").read_text()
    assert "Tools/janssen_figures.py " + figure in text
    assert "Settings common to all runs:" in text and "particles.density = 2500" in text
    assert str(sweeps / folders[0]) in text
    printed = capsys.readouterr().out
    # the data were made with the consistent reading and kappa = 0.3: its fit finds it
    if figure != "fig2":
        line = next(l for l in printed.splitlines() if "dynamic-consistent" in l)
        assert float(line.split("kappa = ")[1].split()[0]) == pytest.approx(0.3, abs=0.01)


def test_the_description_lists_the_settings_that_differ(sweeps, tmp_path):
    output = tmp_path / "fig4.png"
    assert janssen_figures.main(["fig4", str(sweeps / "friction"), "-o", str(output), "--kappa", "0.225"]) == 0
    text = (tmp_path / "fig4.txt").read_text()
    assert "species.wall_friction=0.25" in text and "wall.velocity=0.1" in text
    assert "given by --kappa" in text and "kappa = 0.225" in text


def test_a_folder_without_runs_is_one_line_and_exit_2(tmp_path):
    (tmp_path / "empty").mkdir()
    result = subprocess.run([sys.executable, TOOL, "fig2", str(tmp_path / "empty"), "-o", str(tmp_path / "f.png")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: no run")
