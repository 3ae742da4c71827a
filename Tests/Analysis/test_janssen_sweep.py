"""Tools/janssen_sweep.py with a fake driver: commands, dependency order, skipping of complete
cases, failures that block their dependents, products, JSON files, and refused sweep files. Also
checks that every sweep file in Tools/sweeps parses and uses the drivers' fast.ini."""
import configparser
import json
import os
import signal
import stat
import subprocess
import sys
import textwrap
import time

import pytest

import janssen_sweep as js

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(REPOSITORY, "Tools", "janssen_sweep.py")

# The fake driver logs each start and end (case name, time, --set values) to $FAKE_DRIVER_LOG,
# fails with exit code 3 when told to (fake.fail=1), refuses a bed file that does not exist (as the
# real drivers do), sleeps fake.sleep seconds and writes a bed file when fake.bed=1.
FAKE_DRIVER = textwrap.dedent('''\
    #!/usr/bin/python3
    import json, os, sys, time
    args = sys.argv[1:]
    output = args[args.index("--output") + 1]
    sets = dict(args[i + 1].split("=", 1) for i, a in enumerate(args) if a == "--set")
    name = os.path.basename(output)
    def log(event):
        with open(os.environ["FAKE_DRIVER_LOG"], "a") as stream:
            stream.write(json.dumps({"name": name, "event": event, "time": time.time(), "sets": sets}) + "\\n")
    log("start")
    os.makedirs(output, exist_ok=True)
    print("fake driver running", name)
    time.sleep(float(sets.get("fake.sleep", "0")))
    if "fill.bed_file" in sets and not os.path.isfile(sets["fill.bed_file"]):
        print("error: no bed file " + sets["fill.bed_file"], file=sys.stderr)
        sys.exit(2)
    if sets.get("fake.fail") == "1":
        print("error: told to fail", file=sys.stderr)
        sys.exit(3)
    if sets.get("fake.bed") == "1":
        open(os.path.join(output, "bed.restart"), "w").write("bed")
    log("end")
''')


@pytest.fixture
def fake(tmp_path, monkeypatch):
    driver = tmp_path / "fake-driver"
    driver.write_text(FAKE_DRIVER)
    driver.chmod(driver.stat().st_mode | stat.S_IEXEC)
    log = tmp_path / "driver-log.jsonl"
    monkeypatch.setenv("FAKE_DRIVER_LOG", str(log))
    (tmp_path / "base.ini").write_text("[box]\nwidth = 0.025\n")

    def events():
        if not log.exists():
            return []
        return [json.loads(line) for line in log.read_text().splitlines()]

    return tmp_path, events


SWEEP = """\
[sweep]
driver = ./fake-driver
config = base.ini
particles.count = 600

[case bed]
fake.bed = 1
fake.sleep = 0.3

[cases v{wall.velocity}]
wall.velocity = 0.05, 0.1, 0.25
fill.bed_file = {case:bed}/bed.restart

[case alone]
box.width = 0.1
"""


def run_sweep(path, *arguments):
    return subprocess.run([sys.executable, TOOL, str(path), *map(str, arguments)], capture_output=True, text=True,
                          timeout=60)


def test_dry_run_prints_the_commands_in_dependency_order_and_runs_nothing(fake):
    folder, events = fake
    (folder / "sweep.ini").write_text(SWEEP)
    result = run_sweep(folder / "sweep.ini", "-o", folder / "out", "--dry-run")
    assert result.returncode == 0, result.stderr
    commands = [line for line in result.stdout.splitlines() if not line.startswith("#")]
    assert len(commands) == 5 and events() == []
    assert not (folder / "out").exists()
    assert "--set fill.bed_file=" + str(folder / "out" / "bed") + "/bed.restart" in commands[1]
    assert commands[0].startswith(str(folder / "fake-driver") + " --config " + str(folder / "base.ini"))
    # [sweep] overrides first, then the case's own, then its varied values
    assert "--set particles.count=600 --set fill.bed_file=" in commands[1]
    assert "--set wall.velocity=0.05 --output " + str(folder / "out" / "v0.05") in commands[1]
    assert "# v0.1 (after bed)" in result.stdout


def test_cases_run_after_their_dependencies_and_complete_cases_are_skipped(fake):
    folder, events = fake
    (folder / "sweep.ini").write_text(SWEEP)
    result = run_sweep(folder / "sweep.ini", "-o", folder / "out", "--jobs", "2")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "sweep: 5 of 5 cases complete" in result.stdout
    log = events()
    bed_end = next(e["time"] for e in log if e["name"] == "bed" and e["event"] == "end")
    for name in ("v0.05", "v0.1", "v0.25"):
        start = next(e["time"] for e in log if e["name"] == name and e["event"] == "start")
        assert start >= bed_end
    # 'alone' depends on nothing, so with two jobs it ran while the bed was still running
    alone = next(e["time"] for e in log if e["name"] == "alone" and e["event"] == "start")
    assert alone < bed_end
    done = (folder / "out" / "v0.1" / "done").read_text().splitlines()
    assert done[0] == "exit_code 0" and done[1].startswith("wall_time_s ")
    assert done[2].startswith("cpu_time_s ") and float(done[2].split()[1]) >= 0.0
    assert done[4].startswith("command ") and "wall.velocity=0.1" in done[4]
    assert "fake driver running v0.1" in (folder / "out" / "v0.1" / "run.log").read_text()
    # A second run finds every case complete and starts nothing.
    count = len(log)
    again = run_sweep(folder / "sweep.ini", "-o", folder / "out")
    assert again.returncode == 0 and again.stdout.count("skip ") == 5
    assert len(events()) == count
    dry = run_sweep(folder / "sweep.ini", "-o", folder / "out", "--dry-run")
    assert dry.stdout.count("complete, skipped") == 5


def test_a_failed_case_blocks_its_dependents_and_is_rerun_later(fake):
    folder, events = fake
    (folder / "sweep.ini").write_text(SWEEP.replace("fake.bed = 1", "fake.bed = 1\nfake.fail = 1"))
    result = run_sweep(folder / "sweep.ini", "-o", folder / "out")
    assert result.returncode == 1
    assert "FAIL  bed: exit code 3" in result.stdout
    assert result.stdout.count("not run v") == 3
    assert not (folder / "out" / "bed" / "done").exists()
    assert "error: told to fail" in (folder / "out" / "bed" / "run.log").read_text()
    assert {e["name"] for e in events()} == {"bed", "alone"}
    # Fixed, the sweep runs the failed case and its dependents, and skips the complete one.
    (folder / "sweep.ini").write_text(SWEEP)
    again = run_sweep(folder / "sweep.ini", "-o", folder / "out")
    assert again.returncode == 0, again.stdout
    assert "skip  alone (complete)" in again.stdout
    assert [e["name"] for e in events() if e["event"] == "start"].count("alone") == 1


def test_only_runs_the_chosen_cases_with_their_dependencies(fake):
    folder, events = fake
    (folder / "sweep.ini").write_text(SWEEP)
    result = run_sweep(folder / "sweep.ini", "-o", folder / "out", "--only", "v0.1")
    assert result.returncode == 0, result.stdout
    assert sorted({e["name"] for e in events()}) == ["bed", "v0.1"]


def test_force_reruns_and_a_changed_command_is_reported(fake):
    folder, events = fake
    (folder / "sweep.ini").write_text(SWEEP)
    assert run_sweep(folder / "sweep.ini", "-o", folder / "out", "--only", "alone").returncode == 0
    (folder / "sweep.ini").write_text(SWEEP.replace("box.width = 0.1", "box.width = 0.2"))
    changed = run_sweep(folder / "sweep.ini", "-o", folder / "out", "--only", "alone")
    assert "alone is complete but was run with another command" in changed.stdout
    forced = run_sweep(folder / "sweep.ini", "-o", folder / "out", "--only", "alone", "--force")
    assert forced.returncode == 0 and "start alone" in forced.stdout
    assert [e["sets"].get("box.width") for e in events() if e["event"] == "start"] == ["0.1", "0.2"]


def test_products_json_and_ini_describe_the_same_cases(fake):
    folder, _ = fake
    (folder / "sweep.ini").write_text(textwrap.dedent("""\
        [sweep]
        driver = ./fake-driver
        [cases bed-mu{species.wall_friction}]
        species.wall_friction = 0.25, 1.0
        [cases mu{species.wall_friction}-v{wall.velocity}]
        species.wall_friction = 0.25, 1.0
        wall.velocity = 0.05, 0.1
        fill.bed_file = {case:bed-mu{species.wall_friction}}/bed.restart
        """))
    (folder / "sweep.json").write_text(json.dumps({
        "driver": "./fake-driver",
        "cases": [
            {"name": "bed-mu{species.wall_friction}", "vary": {"species.wall_friction": ["0.25", "1.0"]}},
            {"name": "mu{species.wall_friction}-v{wall.velocity}",
             "set": {"fill.bed_file": "{case:bed-mu{species.wall_friction}}/bed.restart"},
             "vary": {"species.wall_friction": ["0.25", "1.0"], "wall.velocity": [0.05, 0.1]}},
        ]}))
    ini = js.read_sweep(str(folder / "sweep.ini"), str(folder / "out"))
    from_json = js.read_sweep(str(folder / "sweep.json"), str(folder / "out"))
    names = [c.name for c in ini.cases]
    assert names == ["bed-mu0.25", "bed-mu1.0", "mu0.25-v0.05", "mu0.25-v0.1", "mu1.0-v0.05", "mu1.0-v0.1"]
    assert names == [c.name for c in from_json.cases]
    case = ini.by_name()["mu1.0-v0.1"]
    assert case.after == ["bed-mu1.0"]
    assert dict(case.overrides) == {"fill.bed_file": str(folder / "out" / "bed-mu1.0") + "/bed.restart",
                                    "species.wall_friction": "1.0", "wall.velocity": "0.1"}
    assert [(c.name, sorted(c.overrides), c.after) for c in ini.cases] == \
        [(c.name, sorted(c.overrides), c.after) for c in from_json.cases]


@pytest.mark.parametrize("text, message", [
    ("[sweep]\ndriver = x\n[case a]\nafter = b\n", "unknown case 'b'"),
    ("[sweep]\ndriver = x\n[case a]\nafter = b\n[case b]\nafter = a\n", "cycle"),
    ("[sweep]\ndriver = x\n[case a]\n[case a]\n", "malformed"),
    ("[sweep]\ndriver = x\n[cases v{wall.velocity}]\nwall.velocity = 1, 1\n", "two cases named 'v1'"),
    ("[sweep]\ndriver = x\n[case a]\nvelocity = 1\n", "not section.key"),
    ("[sweep]\ndriver = x\n[cases v{wall.speed}]\nwall.velocity = 1, 2\n", "names no key"),
    ("[sweep]\ndriver = x\n[run a]\n", "neither"),
    ("[case a]\n", "no [sweep] section"),
])
def test_bad_sweep_files_are_refused_with_one_line(tmp_path, text, message):
    (tmp_path / "bad.ini").write_text(text)
    result = run_sweep(tmp_path / "bad.ini", "-o", tmp_path / "out", "--dry-run")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], result.stderr


def test_a_missing_driver_is_refused_before_anything_runs(tmp_path):
    (tmp_path / "sweep.ini").write_text("[sweep]\ndriver = no-such-driver\n[case a]\n")
    result = run_sweep(tmp_path / "sweep.ini", "-o", tmp_path / "out")
    assert result.returncode == 2 and "cannot be run" in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("name", sorted(f for f in os.listdir(os.path.join(REPOSITORY, "Tools", "sweeps"))
                                        if f.endswith("-sweep.ini")))
def test_the_projects_sweep_files_parse(name, tmp_path):
    sweep = js.read_sweep(os.path.join(REPOSITORY, "Tools", "sweeps", name), str(tmp_path))
    assert sweep.cases
    for case in sweep.cases:
        assert os.path.isfile(case.config), case.config
        driver = os.path.basename(case.driver)
        assert driver in ("StaticBed", "MovingWall", "FreeWall")
        # Every Janssen driver reads the same config files (the stroke keys are shared).
        assert os.path.basename(case.config) == "fast.ini"
        for dependency in case.after:
            assert dependency in sweep.by_name()


def test_a_signal_stops_the_running_drivers_and_leaves_them_incomplete(fake):
    folder, events = fake
    (folder / "sweep.ini").write_text("[sweep]\ndriver = ./fake-driver\n[case slow]\nfake.sleep = 20\n")
    sweep = subprocess.Popen([sys.executable, TOOL, str(folder / "sweep.ini"), "-o", str(folder / "out")],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert sweep.stdout.readline().startswith("start slow")
    deadline = time.monotonic() + 10
    while not events() and time.monotonic() < deadline:  # the driver has started
        time.sleep(0.05)
    sweep.send_signal(signal.SIGTERM)
    out, err = sweep.communicate(timeout=30)
    assert sweep.returncode == 130 and "stopped slow" in out and "running it again continues" in err
    assert not (folder / "out" / "slow" / "done").exists()
    assert [e["event"] for e in events()] == ["start"]
