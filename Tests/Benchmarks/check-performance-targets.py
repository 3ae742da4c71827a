#!/usr/bin/env python3
"""Measures the Performance issue's targets in one sitting and prints one table.

    python3 Tests/Benchmarks/check-performance-targets.py [--rounds 4] [--lammps] [--scaling]

Needs the release build (`cmake --preset release && cmake --build --preset release`). Runs in
build/performance-targets (WORK=... for another folder), where the first run pours and settles the
paper's bed (about 150 s) and later runs read it. Each target is measured in rounds that alternate
the variants compared, so that the machine's drift falls on both; the table gives the median and
the range over the rounds, and a target counts as met in a round when that round's figure meets
it. Everything the benchmarks print goes to a log next to the table.

Default (about 5 minutes on the 2-core machine): one thread (core 0), two threads against one,
the moving wall against the settled bed (core 0), and the thread-independence tests. Before the
first round and after the last, host-gaps-benchmark measures for 2 s how much of the cores the
machine takes away, and core-to-core-benchmark how long a cache line takes to go from one core to
the other and back (lines below the table, no target: the two-thread figures depend on both). Each
round's two-thread comparison also times two copies of the bed at once, each on one thread pinned
to a core of its own (settled-bed-benchmark's `separate` variant, repeat by repeat in turn with the
others), and reports below the table (no target) what they give against one thread, and what two
threads give against them: what two cores give with no split and no synchronisation, for telling
a sitting whose cores slow each other down from a kernel that waits.
--lammps adds the LAMMPS comparison (Tests/Benchmarks/lammps; installs Debian's lammps if missing;
about 3 minutes); --scaling adds the scaling benchmark from 1e3 to 1e6 grains on one and two
threads (flat cost and memory; about 3 minutes, 1.2 GB). Its wide beds are copies of the paper's
bed side by side, which lose the removed side walls' friction at the seams and slump for some
0.1 s of simulated time before they come to rest again; so they are timed --settle seconds (0.1)
after the tiling. The first run settles them (about 45 minutes on two threads; the restart
files, 0.3 GB, stay in the work folder for later runs); --settle 0 times them as tiled, in their
slump. Exit code 1 if a target is missed in the median of its rounds, 2 on bad usage or a failed
benchmark.
"""

import argparse
import datetime
import os
import re
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BENCHMARKS = os.path.join(ROOT, "build", "release", "Tests", "Benchmarks")
SETTLED = os.path.join(BENCHMARKS, "settled-bed-benchmark")
SCALING = os.path.join(BENCHMARKS, "scaling-benchmark")
HOST_GAPS = os.path.join(BENCHMARKS, "host-gaps-benchmark")
CORE_TO_CORE = os.path.join(BENCHMARKS, "core-to-core-benchmark")
LAMMPS_SCRIPT = os.path.join(ROOT, "Tests", "Benchmarks", "lammps", "run-lammps-comparison.sh")
SCALING_SIZES = "0,1,3,10,32,100,316"  # bed copies: 1000 to 1.0e6 grains


class Sitting:
    """Runs the benchmarks in the work folder and keeps everything they print in a log."""

    def __init__(self, work, log_path):
        self.work = work
        self.log = open(log_path, "w", encoding="utf-8")

    def run(self, command, pin_core=None, env=None):
        if pin_core is not None and shutil.which("taskset"):
            command = ["taskset", "-c", str(pin_core)] + command
        stamp = datetime.datetime.now().strftime("%H:%M:%S")
        self.log.write(f"### {stamp} {' '.join(command)}\n")
        self.log.flush()
        result = subprocess.run(command, cwd=self.work, capture_output=True, text=True,
                                env=dict(os.environ, **(env or {})))
        self.log.write(result.stdout + result.stderr)
        self.log.flush()
        if result.returncode != 0:
            sys.exit(f"error: {' '.join(command)} failed (exit code {result.returncode}); see {self.log.name}")
        return result.stdout


class Figure:
    """A figure per round with no bound: reported below the targets, for reading them."""

    def __init__(self, name):
        self.name, self.values = name, []

    def row(self):
        figures = ", ".join(f"{v:.4g}" for v in self.values)
        return (f"| {self.name} | {statistics.median(self.values):.4g} | "
                f"{min(self.values):.4g}-{max(self.values):.4g} ({figures}) |")


def variant_medians(output):
    """The median of each --compare variant of a settled-bed-benchmark run."""
    return {m.group(1): float(m.group(2)) for m in re.finditer(r"^(\S+): median (\S+) \(", output, re.M)}


def variant_repeats(output):
    """Each --compare variant's rates, repeat by repeat (the repeats of one round run in turn)."""
    rates = {}
    for m in re.finditer(r"^repeat \d+ (\S+): (\S+) particle-timesteps/s", output, re.M):
        rates.setdefault(m.group(1), []).append(float(m.group(2)))
    return rates


def scaling_figures(output):
    """The flatness (largest / smallest relative cost) of an interleaved scaling-benchmark run, and
    its largest memory per particle over the sizes: per size the larger of the peak resident
    set's growth (column 6) and the heap's (the last column), which the peak misses for beds
    smaller than an earlier peak."""
    flatness = float(re.search(r"largest / smallest (\S+)\)", output).group(1))
    rows = [line.split() for line in output.splitlines() if re.match(r"^\s+\d+\s+\S+\s", line)]
    rows = [fields for fields in rows if len(fields) == 13]
    return flatness, max(max(float(f[5]), float(f[12])) for f in rows)


def host_gaps_line(output):
    """host-gaps-benchmark's per-core and either-core losses in one phrase."""
    cores = re.findall(r"^core (\d+): lost (\S+) %", output, re.M)
    either = re.search(r"^lost on either core: (\S+) %", output, re.M)
    per_core = ", ".join(f"core {core} {lost} %" for core, lost in cores)
    return f"{per_core}, either core {either.group(1) if either else '?'} %"


def round_trip(output):
    """core-to-core-benchmark's median round trip, e.g. '151.2 ns'."""
    found = re.search(r"round trip median (\S+ ns)", output)
    return found.group(1) if found else "?"


def last_rate(output):
    """The final `particle-timesteps/s: X` line of a settled-bed-benchmark run."""
    return float(re.findall(r"^particle-timesteps/s: (\S+)", output, re.M)[-1])


class Target:
    """One line of the table: a figure per round and the bound it must meet."""

    def __init__(self, name, bound, at_least=True, unit=""):
        self.name, self.bound, self.at_least, self.unit = name, bound, at_least, unit
        self.values = []

    def meets(self, value):
        return value >= self.bound if self.at_least else value < self.bound

    def row(self):
        if not self.values:
            return f"| {self.name} | not measured | | |"
        median = statistics.median(self.values)
        met = sum(self.meets(v) for v in self.values)
        rounds = len(self.values)
        if met == rounds:
            status = "met"
        elif self.meets(median):
            status = f"met in the median ({met} of {rounds} rounds)"
        else:
            status = f"**missed** ({met} of {rounds} rounds)"
        relation = ">=" if self.at_least else "<"
        figures = ", ".join(f"{v:.4g}" for v in self.values)
        return (f"| {self.name} ({relation} {self.bound:g}{self.unit}) | {median:.4g}{self.unit} | "
                f"{min(self.values):.4g}-{max(self.values):.4g} ({figures}) | {status} |")

    def missed(self):
        return bool(self.values) and not self.meets(statistics.median(self.values))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=4, help="rounds per target (default 4)")
    parser.add_argument("--lammps", action="store_true", help="also compare with LAMMPS")
    parser.add_argument("--scaling", action="store_true", help="also run the scaling benchmark (1e3-1e6 grains)")
    parser.add_argument("--settle", type=float, default=0.1,
                        help="simulated seconds the scaling benchmark's tiled beds settle before they are timed "
                        "(made once, kept in the work folder; 0: timed as tiled)")
    args = parser.parse_args()
    if args.rounds < 1:
        parser.error("--rounds must be at least 1")
    if not args.settle >= 0:
        parser.error("--settle must be a number of seconds >= 0")
    for binary in (SETTLED, SCALING, HOST_GAPS, CORE_TO_CORE):
        if not os.access(binary, os.X_OK):
            sys.exit(f"error: {binary} not found; build first: cmake --preset release && cmake --build --preset release")

    work = os.environ.get("WORK", os.path.join(ROOT, "build", "performance-targets"))
    os.makedirs(work, exist_ok=True)
    started = datetime.datetime.now()
    stamp = started.strftime("%Y-%m-%d-%H%M%S")
    sitting = Sitting(work, os.path.join(work, f"targets-{stamp}.log"))
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"

    one_thread = Target("one thread, single steps [particle-timesteps/s]", 2e7)
    one_thread_quiet = Target("one thread, quiet steps [particle-timesteps/s]", 2e7)
    two_threads = Target("two threads / one, single steps", 1.7)
    two_threads_quiet = Target("two threads / one, quiet steps", 1.7)
    moving_wall = Target("moving wall / settled bed (within 20 %)", 0.8)
    lammps = Target("JanssenDPM / LAMMPS, one core", 2.0)
    beds = f"beds settled {args.settle:g} s after the tiling" if args.settle > 0 else "beds as tiled"
    flat = {t: Target(f"flat cost, {t} thread{'s' if t > 1 else ''}: largest / smallest ({beds})", 1.3,
                      at_least=False)
            for t in (1, 2)}
    # What two cores give with no split and no synchronisation: two copies of the bed at once, one
    # thread and one core each, against one thread. Two threads cannot beat it by much (each copy
    # has all of its core's caches), so it tells a sitting whose cores slow each other down from a
    # kernel that waits.
    ceiling = Figure("two copies at once, one thread and core each, / one thread (single steps)")
    ceiling_quiet = Figure("two copies at once, one thread and core each, / one thread (quiet steps)")
    share_of_ceiling = Figure("two threads / two copies at once (single steps; median of the rounds' ratios)")
    share_of_ceiling_quiet = Figure("two threads / two copies at once (quiet steps; median of the rounds' ratios)")
    memory = {t: Target(f"memory, {t} thread{'s' if t > 1 else ''}, largest over the sizes (peak RSS or heap growth)",
                        1024, at_least=False,
                        unit=" B/particle") for t in (1, 2)}

    # The first run settles the bed if the folder has none yet.
    print(f"measuring in {work} (log: {sitting.log.name})", flush=True)
    sitting.run([SETTLED, "--steps", "10", "--repeats", "1"])
    if args.scaling and args.settle > 0:
        # The settled wide beds, made here on both cores if missing (the timed runs pin one thread
        # to core 0, where two settling threads would share it).
        print(f"settled wide beds ({args.settle:g} s after the tiling; made once, about 45 minutes; "
              "later runs read them)", flush=True)
        sitting.run([SCALING, "--copies", SCALING_SIZES, "--steps", "1", "--repeats", "1", "--warmup", "0",
                     "--settle", f"{args.settle:g}", "--settle-threads", "2"])

    host_gaps = [host_gaps_line(sitting.run([HOST_GAPS, "--seconds", "2"]))]
    round_trips = [round_trip(sitting.run([CORE_TO_CORE]))]
    for r in range(args.rounds):
        print(f"round {r + 1} of {args.rounds}: one thread, two threads, moving wall", flush=True)
        medians = variant_medians(sitting.run(
            [SETTLED, "--compare", "threads1,threads1+quiet", "--steps", "3000", "--repeats", "6"], pin_core=0))
        one_thread.values.append(medians["threads1"])
        one_thread_quiet.values.append(medians["threads1+quiet"])

        output = sitting.run(
            [SETTLED, "--compare", "threads1,threads2,threads1+quiet,threads2+quiet,separate,separate+quiet",
             "--steps", "3000", "--repeats", "8"])
        medians, repeats = variant_medians(output), variant_repeats(output)
        two_threads.values.append(medians["threads2"] / medians["threads1"])
        two_threads_quiet.values.append(medians["threads2+quiet"] / medians["threads1+quiet"])
        for stepping, ratio, share in (("", ceiling, share_of_ceiling),
                                       ("+quiet", ceiling_quiet, share_of_ceiling_quiet)):
            ratio.values.append(medians["separate" + stepping] / medians["threads1" + stepping])
            share.values.append(statistics.median(
                two / apart for two, apart in zip(repeats["threads2" + stepping], repeats["separate" + stepping])))

        settled = last_rate(sitting.run([SETTLED, "--steps", "3000", "--repeats", "4"], pin_core=0))
        moving = last_rate(sitting.run([SETTLED, "--steps", "3000", "--repeats", "4", "--wall-velocity", "0.1"],
                                       pin_core=0))
        moving_wall.values.append(moving / settled)

    host_gaps.append(host_gaps_line(sitting.run([HOST_GAPS, "--seconds", "2"])))
    round_trips.append(round_trip(sitting.run([CORE_TO_CORE])))

    if args.lammps:
        print("LAMMPS comparison", flush=True)
        output = sitting.run(["bash", LAMMPS_SCRIPT, "6000", str(args.rounds)], env={"WORK": work, "CPU": "0"})
        lammps.values = [float(x) for x in re.findall(r"ratio (\S+)$", output, re.M)]

    scaling_round_trips = []  # around the two-thread scaling run, whose small beds follow the cores' distance
    if args.scaling:
        for threads in (1, 2):
            print(f"scaling, {threads} thread(s)", flush=True)
            if threads == 2:
                scaling_round_trips.append(round_trip(sitting.run([CORE_TO_CORE])))
            # Five interleaved rounds, not three: the flatness takes the median over the rounds of
            # each size's cost against its round's median, and of three rounds two noisy ones
            # decided it (PerformanceLog.md, tenth session, run 7).
            output = sitting.run([SCALING, "--copies", SCALING_SIZES, "--steps", "100", "--repeats", "5",
                                  "--sort-interval", "100000", "--interleave", "--threads", str(threads),
                                  "--settle", f"{args.settle:g}"],
                                 pin_core=0 if threads == 1 else None)
            flatness, bytes_per_particle = scaling_figures(output)
            flat[threads].values = [flatness]
            memory[threads].values = [bytes_per_particle]
            if threads == 2:
                scaling_round_trips.append(round_trip(sitting.run([CORE_TO_CORE])))

    print("thread-independence tests", flush=True)
    tests = subprocess.run(["ctest", "--test-dir", os.path.join(ROOT, "build", "release"), "-R",
                            "ThreadIndependence|QuietSteps", "--output-on-failure"], capture_output=True, text=True)
    sitting.log.write(tests.stdout + tests.stderr)
    summary = re.search(r"(\d+)% tests passed, (\d+) tests failed out of (\d+)", tests.stdout)
    independent = tests.returncode == 0 and summary is not None and int(summary.group(3)) > 0

    targets = [one_thread, one_thread_quiet, two_threads, two_threads_quiet, moving_wall]
    if args.lammps:
        targets.append(lammps)
    if args.scaling:
        targets += [flat[1], flat[2], memory[1], memory[2]]
    lines = [
        f"# Performance targets, {started:%Y-%m-%d %H:%M}-{datetime.datetime.now():%H:%M}, commit {commit}, "
        f"{os.cpu_count()} cores, {args.rounds} rounds",
        "",
        "| target | median | range (each round) | status |",
        "| --- | --- | --- | --- |",
    ]
    lines += [t.row() for t in targets]
    lines.append(f"| results independent of the thread count (bitwise; `ctest -R \"ThreadIndependence|QuietSteps\"`) | "
                 f"{summary.group(0) if summary else 'no tests ran'} | | {'met' if independent else '**missed**'} |")
    lines += ["", "| figure (no target) | median | range (each round) |", "| --- | --- | --- |"]
    lines += [f.row() for f in (ceiling, ceiling_quiet, share_of_ceiling, share_of_ceiling_quiet)]
    lines += ["", f"Time the machine took from the cores (host-gaps-benchmark, 2 s, gaps over 20 us), before the "
              f"rounds: {host_gaps[0]}; after them: {host_gaps[1]}.",
              "", f"A cache line's round trip between the two cores (core-to-core-benchmark), before the rounds: "
              f"{round_trips[0]}; after them: {round_trips[1]}"
              + (f"; before and after the two-thread scaling run: {scaling_round_trips[0]}, {scaling_round_trips[1]}."
                 if scaling_round_trips else ".")]
    table = "\n".join(lines) + "\n"
    print()
    print(table)
    with open(os.path.join(work, f"targets-{stamp}.md"), "w", encoding="utf-8") as out:
        out.write(table)
    sitting.log.write(table)
    print(f"table: {os.path.join(work, f'targets-{stamp}.md')}")
    return 1 if any(t.missed() for t in targets) or not independent else 0


if __name__ == "__main__":
    sys.exit(main())
