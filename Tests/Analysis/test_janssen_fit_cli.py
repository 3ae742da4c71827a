"""Tools/janssen_fit.py as a program: it reads run folders, fits, writes the table and CSV, and
refuses bad input with one line 'error: ...' on stderr and exit code 2."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import janssen_fit as jf
from synthetic_runs import write_run

TOOL = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "Tools",
                    "janssen_fit.py")


def run_tool(*arguments):
    return subprocess.run([sys.executable, TOOL, *map(str, arguments)], capture_output=True, text=True, timeout=60)


def assert_one_line_error(result, *fragments):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def test_fits_a_sweep_folder_and_writes_the_csv(tmp_path):
    for k, velocity in enumerate((0.05, 0.1)):
        write_run(tmp_path / "sweep" / f"v{velocity}", model="dynamic-consistent", kappa=0.3, velocity=velocity, seed=k)
    write_run(tmp_path / "sweep" / "static-W0.1", kind="static", model="dynamic-consistent", kappa=0.3, width0=0.1,
              height0=0.15)
    table = tmp_path / "fits.csv"
    result = run_tool(tmp_path / "sweep", "--h0", "both", "--csv", table)
    assert result.returncode == 0, result.stderr
    assert "joint dynamic-consistent" in result.stdout and "H0 both ways" in result.stdout
    with open(table) as stream:
        rows = list(csv.DictReader(stream))
    assert tuple(rows[0]) == jf.CSV_COLUMNS
    # 3 data sets + 1 joint, for 3 models and 2 H0 choices
    assert len(rows) == 4 * 3 * 2
    joint = [r for r in rows if r["dataset"] == "joint (3 sets)" and r["model"] == "dynamic-consistent"
             and r["h0_mode"] == "measured"][0]
    assert float(joint["kappa"]) == pytest.approx(0.3, abs=4 * float(joint["kappa_err"]) + 0.005)
    assert float(joint["lambda_W0"]) == pytest.approx(0.025 * 0.025 / (2 * 0.05 * float(joint["kappa"]) * 0.5),
                                                      rel=1e-4)


def test_only_stroke_rows_are_fitted_and_bins_average_them(tmp_path):
    path = write_run(tmp_path / "run", rows=450, noise=0.0, kappa=0.2)
    data = jf.load_run(path)
    # 450 rows from 0.025 to 0.25 m in bins of one diameter (5 mm): 45 bins of 10 rows each
    assert data.kind == "moving-wall" and data.width.size == 45 and set(data.rows) == {10}
    assert data.beds["measured"].height0 == pytest.approx(0.6) and data.beds["measured"].width0 == pytest.approx(0.025)
    assert data.beds["model"].height0 == pytest.approx(0.75) and data.beds["model"].width0 == pytest.approx(0.025)
    unbinned = jf.load_run(path, bin_width=0)
    assert unbinned.width.size == 450
    fit = jf.fit_kappa("classical", [(unbinned.beds["measured"], unbinned.width, unbinned.force)])
    assert fit.kappa == pytest.approx(0.2, rel=1e-8)


def test_a_static_bed_contributes_its_settled_value(tmp_path):
    path = write_run(tmp_path / "static", kind="static", width0=0.1, height0=0.15, noise=0.0, kappa=0.25)
    data = jf.load_run(path)
    assert data.kind == "static" and data.width.tolist() == [pytest.approx(0.1)]
    assert data.rows[0] == 11  # the rows of the last fill.rest_time = 0.05 s (10 intervals of 5 ms, and the end)
    fit = jf.fit_kappa("classical", [(data.beds["measured"], data.width, data.force)])
    assert fit.kappa == pytest.approx(0.25, rel=1e-8)


def test_an_empty_file_is_refused(tmp_path):
    path = tmp_path / "run" / "MovingWall.csv"
    path.parent.mkdir()
    path.write_text("")
    assert_one_line_error(run_tool(path), "is empty")


def test_a_header_without_rows_is_refused(tmp_path):
    path = write_run(tmp_path / "run")
    with open(path) as stream:
        header = stream.readline()
    with open(path, "w") as stream:
        stream.write(header)
    assert_one_line_error(run_tool(path), "no rows")


def test_a_missing_column_is_refused(tmp_path):
    path = write_run(tmp_path / "run")
    with open(path) as stream:
        text = stream.read()
    with open(path, "w") as stream:
        stream.write(text.replace("F_base,", "F_bottom,", 1))
    assert_one_line_error(run_tool(path), "no column 'F_base'")


def test_negative_widths_are_refused(tmp_path):
    path = write_run(tmp_path / "run")
    lines = open(path).read().splitlines()
    fields = lines[5].split(",")
    fields[3] = "-0.1"
    lines[5] = ",".join(fields)
    with open(path, "w") as stream:
        stream.write("\n".join(lines) + "\n")
    assert_one_line_error(run_tool(path), "row 6", "W = -0.1 m is not positive")


def test_a_missing_file_a_missing_config_and_a_run_without_stroke_are_refused(tmp_path):
    assert_one_line_error(run_tool(tmp_path / "nothing.csv"), "no such file")
    path = write_run(tmp_path / "run")
    os.remove(path[: -len(".csv")] + ".resolved.ini")
    assert_one_line_error(run_tool(path), "resolved config")
    path = write_run(tmp_path / "filling")
    text = open(path).read().replace(",1\n", ",0\n")
    open(path, "w").write(text)
    assert_one_line_error(run_tool(path), "no stroke rows")
    assert_one_line_error(run_tool(tmp_path / "run", "--bin-width", "-1"), "negative")


def test_a_non_numeric_field_is_refused(tmp_path):
    path = write_run(tmp_path / "run")
    lines = open(path).read().splitlines()
    lines[4] = "x" + lines[4][1:]  # the time of the fourth data row
    open(path, "w").write("\n".join(lines) + "\n")
    assert_one_line_error(run_tool(path), "not a number")


def test_library_errors_are_exceptions_not_exits(tmp_path):
    with pytest.raises(jf.JanssenInputError, match="no such file"):
        jf.load_run(str(tmp_path / "missing.csv"))
    with pytest.raises(ValueError):
        jf.base_force("quadratic", np.array([0.1]), jf.Bed(0.025, 0.025, 0.75, 5.0, 0.5), 0.2)
