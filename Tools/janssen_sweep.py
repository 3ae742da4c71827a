#!/usr/bin/python3
"""Runs a sweep of Janssen driver cases, each in its own output folder, two at a time by default.

    /usr/bin/python3 Tools/janssen_sweep.py Tools/sweeps/velocity-sweep.ini              # -> runs/velocity-sweep
    /usr/bin/python3 Tools/janssen_sweep.py Tools/sweeps/velocity-sweep.ini --dry-run    # print the commands
    /usr/bin/python3 Tools/janssen_sweep.py SWEEP -o /scratch/v --jobs 1 --only 'v0.1*'

A sweep file (INI or JSON, by extension) names a driver, a base config file and a list of cases,
each a set of --set overrides. Every case runs as

    DRIVER --config CONFIG --set key=value ... --output OUTPUT/CASE

with its stdout and stderr in OUTPUT/CASE/run.log. When the driver exits with 0, the tool writes
OUTPUT/CASE/done (exit code, wall time, command); a case whose done file exists is complete and is
skipped the next time, so an interrupted sweep continues where it stopped (--force reruns). A case
may depend on others (after = ..., or implicitly by naming a case's folder as {case:NAME} in a
value, e.g. fill.bed_file = {case:bed}/StaticBed_bed.restart): it starts only when they are
complete, and is not run if one of them failed.

INI format:

    [sweep]
    driver = MovingWall                                # a name in BUILD/Drivers/Janssen, or a path
    config = ../../Drivers/Janssen/configs/fast.ini    # relative to the sweep file
    wall.end_width = 0.25                              # overrides for every case

    [case bed]                                         # one case, named bed
    driver = StaticBed

    [cases v{wall.velocity}]                           # the cartesian product of the comma lists;
    wall.velocity = 0.025, 0.05, 0.1                   # the name is a template of the varied keys
    fill.bed_file = {case:bed}/StaticBed_bed.restart

JSON format: {"driver": ..., "config": ..., "set": {key: value}, "cases": [{"name": ..., "driver": ...,
"config": ..., "after": [...], "set": {key: value}, "vary": {key: [values]}}]}, where "vary" makes a
product like a [cases ...] section. Placeholders: {section.key} (a varied value, in names and values),
{case:NAME} (that case's folder, absolute), {output} (the sweep's output folder). Paths of drivers
and configs are relative to the sweep file. Exit code: 0 when every selected case is complete, 1
when one failed or was not run, 2 for a bad sweep file or command line (one line 'error: ...').
"""
import argparse
import configparser
import fnmatch
import itertools
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESERVED_KEYS = ("driver", "config", "after")
KEY_PLACEHOLDER = re.compile(r"\{([A-Za-z0-9_-]+\.[A-Za-z0-9_.-]+)\}")
CASE_PLACEHOLDER = re.compile(r"\{case:([^{}]+)\}")
DONE_FILE = "done"
LOG_FILE = "run.log"


class SweepError(Exception):
    """A sweep file or command line that cannot be run; printed as one line, exit code 2."""


@dataclass
class Case:
    """One driver run: its name (= folder), driver, base config, --set overrides (in order) and the
    cases it needs to be complete first."""

    name: str
    driver: str
    config: str
    overrides: list
    after: list = field(default_factory=list)


@dataclass
class Sweep:
    path: str
    cases: list  # in the order of the file

    def by_name(self):
        return {case.name: case for case in self.cases}


# ----------------------------------------------------------------------------------------------
# Reading sweep files
# ----------------------------------------------------------------------------------------------

def _resolve_file(value, base_directory):
    """A path from a sweep file: absolute as is, otherwise relative to the sweep file's folder."""
    return value if os.path.isabs(value) else os.path.normpath(os.path.join(base_directory, value))


def _resolve_driver(value, base_directory, build_directory):
    """A driver: a bare name is a program in BUILD/Drivers/Janssen, anything with a / is a path."""
    if "/" in value:
        return _resolve_file(value, base_directory)
    return os.path.join(build_directory, "Drivers", "Janssen", value)


def _value_text(value):
    """A JSON value as the text a --set takes (booleans as true/false)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _split_list(text):
    """A comma-separated INI value as a list of stripped items (an item without commas is one item)."""
    return [item.strip() for item in text.split(",") if item.strip()]


def _expand(template, common, fixed, vary, after, driver, config):
    """The cases of one product: one per combination of the varied values (a single case when
    nothing varies); placeholders {section.key} in the name, values and after are filled in."""
    keys = list(vary)
    # A placeholder may name a varied key or a key with one plain value (no placeholder of its own).
    plain = {k: v for k, v in {**common, **fixed}.items() if "{" not in v}
    cases = []
    for combination in itertools.product(*(vary[k] for k in keys)):
        values = {**plain, **dict(zip(keys, combination))}

        def fill(text, values=values):
            def replace(match):
                if match.group(1) not in values:
                    raise SweepError(f"'{template}': placeholder {{{match.group(1)}}} names no key of the case")
                return values[match.group(1)]
            return KEY_PLACEHOLDER.sub(replace, text)

        name = fill(template)
        if not name or "/" in name or name in (".", ".."):
            raise SweepError(f"case name '{name}' is not a folder name")
        overrides = dict(common)
        overrides.update({k: fill(v) for k, v in fixed.items()})
        overrides.update(dict(zip(keys, combination)))
        cases.append(Case(name=name, driver=driver, config=config,
                          overrides=list(overrides.items()), after=[fill(a) for a in after]))
    return cases


def _parse_ini(path, build_directory):
    parser = configparser.ConfigParser(interpolation=None, delimiters=("=",), comment_prefixes=("#", ";"),
                                       inline_comment_prefixes=("#", ";"))
    parser.optionxform = str  # config keys are case-sensitive
    try:
        with open(path) as stream:
            parser.read_file(stream)
    except configparser.Error as error:
        raise SweepError(f"sweep file '{path}' is malformed: {str(error).splitlines()[0]}") from None
    if not parser.has_section("sweep"):
        raise SweepError(f"sweep file '{path}' has no [sweep] section")
    base = os.path.dirname(os.path.abspath(path))
    top = parser["sweep"]
    common = {k: v for k, v in top.items() if k not in RESERVED_KEYS + ("description",)}
    _check_keys(path, "sweep", common)
    cases = []
    for section in parser.sections():
        if section == "sweep":
            continue
        kind, _, template = section.partition(" ")
        if kind not in ("case", "cases") or not template.strip():
            raise SweepError(f"sweep file '{path}': section [{section}] is neither [case NAME] nor [cases TEMPLATE]")
        body = parser[section]
        settings = {k: v for k, v in body.items() if k not in RESERVED_KEYS}
        _check_keys(path, section, settings)
        driver = _resolve_driver(body.get("driver", top.get("driver", "")), base, build_directory)
        config_value = body.get("config", top.get("config", ""))
        config = _resolve_file(config_value, base) if config_value else ""
        after = _split_list(body.get("after", "").replace(" ", ","))
        if kind == "case":
            vary, fixed = {}, settings
        else:
            vary = {k: _split_list(v) for k, v in settings.items() if len(_split_list(v)) > 1}
            fixed = {k: v for k, v in settings.items() if k not in vary}
        if not body.get("driver", top.get("driver")):
            raise SweepError(f"sweep file '{path}': [{section}] has no driver (nor has [sweep])")
        cases.extend(_expand(template.strip(), common, fixed, vary, after, driver, config))
    return cases


def _parse_json(path, build_directory):
    try:
        with open(path) as stream:
            document = json.load(stream)
    except json.JSONDecodeError as error:
        raise SweepError(f"sweep file '{path}' is malformed: {error}") from None
    if not isinstance(document, dict) or not isinstance(document.get("cases"), list):
        raise SweepError(f"sweep file '{path}' is not an object with a list \"cases\"")
    base = os.path.dirname(os.path.abspath(path))
    common = {k: _value_text(v) for k, v in document.get("set", {}).items()}
    _check_keys(path, "set", common)
    cases = []
    for index, entry in enumerate(document["cases"]):
        if not isinstance(entry, dict) or "name" not in entry:
            raise SweepError(f"sweep file '{path}': case {index + 1} is not an object with a \"name\"")
        driver_value = entry.get("driver", document.get("driver"))
        if not driver_value:
            raise SweepError(f"sweep file '{path}': case '{entry['name']}' has no driver")
        config_value = entry.get("config", document.get("config", ""))
        fixed = {k: _value_text(v) for k, v in entry.get("set", {}).items()}
        vary = {k: [_value_text(x) for x in (v if isinstance(v, list) else [v])]
                for k, v in entry.get("vary", {}).items()}
        _check_keys(path, entry["name"], {**fixed, **vary})
        after = entry.get("after", [])
        after = [after] if isinstance(after, str) else list(after)
        cases.extend(_expand(str(entry["name"]), common, fixed, vary, after,
                             _resolve_driver(driver_value, base, build_directory),
                             _resolve_file(config_value, base) if config_value else ""))
    return cases


def _check_keys(path, where, settings):
    for key in settings:
        if "." not in key:
            raise SweepError(f"sweep file '{path}': [{where}] key '{key}' is not section.key (nor driver, "
                             "config, after)")


def read_sweep(path, output_directory, build_directory=None):
    """Reads and checks a sweep file: unique names, known dependencies, no cycles, and every
    {case:NAME} replaced by that case's folder (and made a dependency) and {output} by the output."""
    build_directory = build_directory or os.path.join(REPOSITORY, "build", "release")
    if not os.path.isfile(path):
        raise SweepError(f"cannot read sweep file '{path}': no such file")
    if path.endswith(".json"):
        cases = _parse_json(path, build_directory)
    elif path.endswith(".ini"):
        cases = _parse_ini(path, build_directory)
    else:
        raise SweepError(f"sweep file '{path}' is neither .ini nor .json")
    if not cases:
        raise SweepError(f"sweep file '{path}' has no cases")
    names = [case.name for case in cases]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise SweepError(f"sweep file '{path}' has two cases named '{duplicates[0]}'")
    output_directory = os.path.abspath(output_directory)
    for case in cases:
        resolved = []
        for key, value in case.overrides:
            for dependency in CASE_PLACEHOLDER.findall(value):
                if dependency not in case.after:
                    case.after.append(dependency)
            value = CASE_PLACEHOLDER.sub(lambda m: os.path.join(output_directory, m.group(1)), value)
            resolved.append((key, value.replace("{output}", output_directory)))
        case.overrides = resolved
        for dependency in case.after:
            if dependency not in names:
                raise SweepError(f"sweep file '{path}': case '{case.name}' depends on an unknown case "
                                 f"'{dependency}'")
    sweep = Sweep(path=path, cases=cases)
    order(sweep.cases)  # raises on a cycle
    return sweep


def order(cases):
    """The cases in an order in which every case comes after its dependencies (file order otherwise)."""
    by_name = {case.name: case for case in cases}
    result, state = [], {}

    def visit(case, trail):
        if state.get(case.name) == "done":
            return
        if state.get(case.name) == "visiting":
            raise SweepError("cases depend on each other in a cycle: " + " -> ".join(trail + [case.name]))
        state[case.name] = "visiting"
        for dependency in case.after:
            if dependency in by_name:
                visit(by_name[dependency], trail + [case.name])
        state[case.name] = "done"
        result.append(case)

    for case in cases:
        visit(case, [])
    return result


def select(sweep, patterns):
    """The cases whose names match one of the patterns (fnmatch), with everything they depend on."""
    if not patterns:
        return order(sweep.cases)
    by_name = sweep.by_name()
    chosen = set()

    def add(name):
        if name not in chosen:
            chosen.add(name)
            for dependency in by_name[name].after:
                add(dependency)

    for pattern in patterns:
        matches = [name for name in by_name if fnmatch.fnmatchcase(name, pattern)]
        if not matches:
            raise SweepError(f"--only '{pattern}' matches no case (cases: {', '.join(by_name)})")
        for name in matches:
            add(name)
    return [case for case in order(sweep.cases) if case.name in chosen]


# ----------------------------------------------------------------------------------------------
# Running
# ----------------------------------------------------------------------------------------------

def command(case, output_directory):
    """The driver's command line for the case."""
    arguments = [case.driver]
    if case.config:
        arguments += ["--config", case.config]
    for key, value in case.overrides:
        arguments += ["--set", f"{key}={value}"]
    return arguments + ["--output", os.path.join(os.path.abspath(output_directory), case.name)]


def is_complete(folder):
    """A case is complete when its folder has a done file that records exit code 0."""
    try:
        with open(os.path.join(folder, DONE_FILE)) as stream:
            return any(line.split() == ["exit_code", "0"] for line in stream)
    except OSError:
        return False


def recorded_command(folder):
    try:
        with open(os.path.join(folder, DONE_FILE)) as stream:
            for line in stream:
                if line.startswith("command "):
                    return line[len("command "):].rstrip("\n")
    except OSError:
        pass
    return None


def write_done(folder, exit_code, wall_time, arguments, cpu_time=None):
    """The completion marker, written through a temporary file so that it is never half there.
    cpu_time (user + system seconds of the driver) is what a case cost on a busy machine, where
    the wall time also counts the other jobs sharing the cores."""
    cpu_line = f"cpu_time_s {cpu_time:.1f}\n" if cpu_time is not None else ""
    text = (f"exit_code {exit_code}\nwall_time_s {wall_time:.1f}\n{cpu_line}"
            f"finished {time.strftime('%Y-%m-%dT%H:%M:%S')}\ncommand {shlex.join(arguments)}\n")
    temporary = os.path.join(folder, DONE_FILE + ".tmp")
    with open(temporary, "w") as stream:
        stream.write(text)
    os.replace(temporary, os.path.join(folder, DONE_FILE))


class Runner:
    """Starts ready cases (dependencies complete) up to `jobs` at a time and records the outcome."""

    def __init__(self, cases, output_directory, jobs, force, out=sys.stdout):
        self.cases = cases
        self.output = os.path.abspath(output_directory)
        self.jobs = jobs
        self.force = force
        self.out = out
        self.state = {}  # name -> complete | failed | blocked | running
        self.running = {}  # name -> (process, start time, arguments, log stream)

    def folder(self, case):
        return os.path.join(self.output, case.name)

    def say(self, text):
        print(text, file=self.out, flush=True)

    def run(self):
        for case in self.cases:
            folder = self.folder(case)
            if not self.force and is_complete(folder):
                self.state[case.name] = "complete"
                stored = recorded_command(folder)
                if stored is not None and stored != shlex.join(command(case, self.output)):
                    self.say(f"warning: {case.name} is complete but was run with another command; "
                             "--force (or deleting its folder) reruns it")
                self.say(f"skip  {case.name} (complete)")
        try:
            while True:
                self._start_ready()
                if not self.running:
                    break
                self._wait_for_one()
        except KeyboardInterrupt:
            self._stop_all()
            raise
        for case in self.cases:
            if case.name not in self.state:  # never started: a dependency did not complete
                self.state[case.name] = "blocked"
        failed = [c.name for c in self.cases if self.state[c.name] != "complete"]
        done = len(self.cases) - len(failed)
        self.say(f"sweep: {done} of {len(self.cases)} cases complete" +
                 (f"; not complete: {', '.join(failed)}" if failed else ""))
        return 0 if not failed else 1

    def _start_ready(self):
        for case in self.cases:
            if case.name in self.state or len(self.running) >= self.jobs:
                continue
            dependency_states = [self.state.get(d) for d in case.after]
            if any(s in ("failed", "blocked") for s in dependency_states):
                self.state[case.name] = "blocked"
                self.say(f"not run {case.name}: a case it depends on did not complete")
                continue
            if all(s == "complete" for s in dependency_states):
                self._start(case)

    def _start(self, case):
        folder = self.folder(case)
        os.makedirs(folder, exist_ok=True)
        if os.path.exists(os.path.join(folder, DONE_FILE)):
            os.remove(os.path.join(folder, DONE_FILE))
        arguments = command(case, self.output)
        log = open(os.path.join(folder, LOG_FILE), "w")
        log.write(f"$ {shlex.join(arguments)}\n")
        log.flush()
        try:
            # A session of its own: Ctrl-C in the terminal reaches only this tool, which then sends each
            # driver one SIGTERM (a driver stops cleanly on the first signal and dies on a second).
            process = subprocess.Popen(arguments, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                       start_new_session=True)
        except OSError as error:
            log.write(f"error: cannot start the driver: {error}\n")
            log.close()
            self.state[case.name] = "failed"
            self.say(f"FAIL  {case.name}: cannot start '{case.driver}': {error.strerror}")
            return
        self.state[case.name] = "running"
        self.running[case.name] = (process, time.monotonic(), arguments, log)
        self.say(f"start {case.name}: {shlex.join(arguments)}")

    def _wait_for_one(self):
        while True:
            for name, (process, start, arguments, log) in list(self.running.items()):
                # wait4 rather than poll: it also returns the child's own CPU time.
                pid, status, usage = os.wait4(process.pid, os.WNOHANG)
                if pid == 0:
                    continue
                code = process.returncode = os.waitstatus_to_exitcode(status)
                cpu_time = usage.ru_utime + usage.ru_stime
                log.close()
                del self.running[name]
                wall_time = time.monotonic() - start
                folder = os.path.join(self.output, name)
                if code == 0:
                    write_done(folder, code, wall_time, arguments, cpu_time)
                    self.state[name] = "complete"
                    self.say(f"done  {name} in {wall_time:.1f} s ({cpu_time:.1f} s CPU)")
                else:
                    self.state[name] = "failed"
                    self.say(f"FAIL  {name}: exit code {code} after {wall_time:.1f} s, see "
                             f"{os.path.join(folder, LOG_FILE)}")
                return
            time.sleep(0.05)

    def _stop_all(self):
        """On Ctrl-C: SIGTERM every running driver (which then writes its restart file) and wait."""
        for name, (process, _, _, log) in self.running.items():
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
        for name, (process, _, _, log) in self.running.items():
            try:
                process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
            log.close()
            self.say(f"stopped {name}")


def dry_run(cases, output_directory, out=sys.stdout):
    """Prints, in the order they would run, every case's command (or that it is complete)."""
    for case in cases:
        folder = os.path.join(os.path.abspath(output_directory), case.name)
        after = f" (after {', '.join(case.after)})" if case.after else ""
        if is_complete(folder):
            print(f"# {case.name}: complete, skipped{after}", file=out)
        else:
            print(f"# {case.name}{after}", file=out)
            print(f"{shlex.join(command(case, output_directory))} > {shlex.quote(os.path.join(folder, LOG_FILE))} "
                  "2>&1", file=out)


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep", help="the sweep file (.ini or .json)")
    parser.add_argument("-o", "--output", help="output folder of the sweep (default: runs/<sweep file name>)")
    parser.add_argument("-j", "--jobs", type=int, default=2, help="cases run at the same time (default 2)")
    parser.add_argument("--dry-run", action="store_true", help="print the commands, run nothing")
    parser.add_argument("--only", nargs="+", metavar="PATTERN",
                        help="run only the cases matching these names (shell patterns), with their dependencies")
    parser.add_argument("--force", action="store_true", help="rerun cases that are already complete")
    parser.add_argument("--build-dir", help="build folder whose Drivers/Janssen holds the drivers "
                                            "(default: build/release of this repository)")
    args = parser.parse_args(argv)
    output = args.output or os.path.join("runs", os.path.splitext(os.path.basename(args.sweep))[0])
    try:
        if args.jobs < 1:
            raise SweepError(f"--jobs {args.jobs}: at least one job is needed")
        sweep = read_sweep(args.sweep, output, args.build_dir)
        cases = select(sweep, args.only)
        if args.dry_run:
            dry_run(cases, output)
            return 0
        missing = sorted({c.driver for c in cases if not os.access(c.driver, os.X_OK)} |
                         {c.config for c in cases if c.config and not os.path.isfile(c.config)})
        if missing:
            raise SweepError(f"'{missing[0]}' does not exist or cannot be run (build the drivers first?)")
        os.makedirs(output, exist_ok=True)
        # Ctrl-C (SIGINT, even where a shell started us with it ignored) and SIGTERM both stop the sweep.
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
        return Runner(cases, output, args.jobs, args.force).run()
    except SweepError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sweep stopped by a signal; running it again continues with the cases that are not complete",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
