"""Tools/trade_study.py on synthetic sweep folders: deviations from the reference are what was put
in, costs are read from the done files, and bad input is one line and exit code 2."""
import configparser
import csv
import os

import numpy as np
import pytest

import synthetic_runs
import trade_study


def write_case(sweep, name, scale=1.0, cpu_time=10.0, kind="moving-wall", **settings):
    """A completed case: a noise-free synthetic run with F_base scaled by `scale`, its config keys
    changed as given ('section.key' with '.' written as '__'), and a done file."""
    folder = os.path.join(sweep, name)
    csv_path = synthetic_runs.write_run(folder, kind=kind, noise=0.0, end_width=0.075)
    with open(csv_path) as stream:
        header, *rows = stream.read().splitlines()
    columns = header.split(",")
    force, ratio = columns.index("F_base"), columns.index("F_base_over_weight")
    scaled = []
    for row in rows:
        values = row.split(",")
        values[force] = repr(float(values[force]) * scale)
        values[ratio] = repr(float(values[ratio]) * scale)
        scaled.append(",".join(values))
    with open(csv_path, "w") as stream:
        stream.write("\n".join([header] + scaled) + "\n")
    ini_path = csv_path[: -len(".csv")] + ".resolved.ini"
    config = configparser.ConfigParser()
    config.read(ini_path)
    for key, value in settings.items():
        section, option = key.split("__")
        config.set(section, option, str(value))
    with open(ini_path, "w") as stream:
        config.write(stream)
    with open(os.path.join(folder, "done"), "w") as stream:
        stream.write(f"exit_code 0\nwall_time_s {2 * cpu_time}\ncpu_time_s {cpu_time}\n")


def read_rows(path, group):
    """The CSV rows of one group, by case."""
    with open(path) as stream:
        return {row["case"]: row for row in csv.DictReader(stream) if row["group"] == group}


def test_deviation_from_the_smallest_contact_time_is_the_scale_put_in(tmp_path):
    sweep = str(tmp_path / "sweep")
    write_case(sweep, "tc1e-5", cpu_time=100.0, species__contact_time=1e-5)
    write_case(sweep, "tc1e-4", scale=1.03, cpu_time=10.0, species__contact_time=1e-4)
    write_case(sweep, "tc1e-3", scale=0.9, cpu_time=1.0, species__contact_time=1e-3)
    prefix = str(tmp_path / "out" / "study")
    assert trade_study.main([sweep, "-o", prefix, "--no-plots"]) == 0
    rows = read_rows(prefix + ".csv", "contact time")
    assert rows["tc1e-4"]["reference"] == "tc1e-5"
    assert float(rows["tc1e-5"]["rms_deviation"]) == pytest.approx(0.0, abs=1e-12)
    assert float(rows["tc1e-4"]["rms_deviation"]) == pytest.approx(0.03, rel=1e-6)
    assert float(rows["tc1e-3"]["max_deviation"]) == pytest.approx(0.10, rel=1e-6)
    # particle-timesteps per CPU second: N x the last step / cpu_time_s
    steps = int(rows["tc1e-4"]["steps"])
    assert float(rows["tc1e-4"]["particle_timesteps_per_cpu_s"]) == pytest.approx(3183 * steps / 10.0, rel=1e-5)


def test_cheapest_setting_within_tolerance(tmp_path, capsys):
    sweep = str(tmp_path / "sweep")
    write_case(sweep, "v0.01", cpu_time=100.0, wall__velocity=0.01)
    write_case(sweep, "v0.1", scale=1.015, cpu_time=10.0, wall__velocity=0.1)
    write_case(sweep, "v0.5", scale=1.2, cpu_time=2.0, wall__velocity=0.5)
    assert trade_study.main([sweep, "-o", str(tmp_path / "study"), "--no-plots"]) == 0
    out = capsys.readouterr().out
    assert "cheapest within 2%: v0.1" in out
    assert "tau_w = d / v_w equals it at v_w = 0.157 m/s" in out


def test_plots_are_written(tmp_path):
    sweep = str(tmp_path / "sweep")
    write_case(sweep, "dt0.01", time__step_fraction=0.01)
    write_case(sweep, "dt0.1", scale=1.01, time__step_fraction=0.1)
    prefix = str(tmp_path / "study")
    assert trade_study.main([sweep, "-o", prefix]) == 0
    for suffix in ("_pareto.png", "_overlays.png"):
        assert os.path.getsize(prefix + suffix) > 10_000


def test_static_protocols_are_compared_with_the_drop(tmp_path):
    sweep = str(tmp_path / "sweep")
    write_case(sweep, "static-drop-W0.05", kind="static")
    write_case(sweep, "static-batches-W0.05", kind="static", scale=0.6, fill__protocol="batches")
    assert trade_study.main([sweep, "-o", str(tmp_path / "study"), "--no-plots"]) == 0
    rows = read_rows(str(tmp_path / "study.csv"), "fill protocol")
    assert float(rows["static-batches-W0.05"]["rms_deviation"]) == pytest.approx(0.4, rel=1e-6)


def test_a_folder_without_completed_cases_is_one_line_and_exit_2(tmp_path, capsys):
    os.makedirs(tmp_path / "sweep" / "tc1e-4")  # no done file: not complete
    assert trade_study.main([str(tmp_path / "sweep"), "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "no completed case" in err
    assert trade_study.main([str(tmp_path / "missing")]) == 2


def test_values_are_finite(tmp_path):
    sweep = str(tmp_path / "sweep")
    write_case(sweep, "tc1e-5", species__contact_time=1e-5)
    write_case(sweep, "tc1e-4", species__contact_time=1e-4)
    assert trade_study.main([sweep, "-o", str(tmp_path / "s"), "--no-plots"]) == 0
    rows = read_rows(str(tmp_path / "s.csv"), "contact time")
    assert np.isfinite(float(rows["tc1e-4"]["F_base_over_weight"]))
