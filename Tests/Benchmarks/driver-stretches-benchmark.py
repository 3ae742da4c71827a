#!/usr/bin/env python3
"""Times a Janssen driver's stroke with quiet stretches and with single steps, in turn.

    /usr/bin/python3 Tests/Benchmarks/driver-stretches-benchmark.py [--rounds 5] [--threads 1,2]
        [--end-width 0.035] [--bed FILE] [--driver MovingWall|FreeWall] [--mass-ratio 0.0625]

The README's main job (Drivers/Janssen/configs/main-job.ini: N = 3183, tc = 1e-4 s, dt = 2e-6 s,
the x = W wall at 0.1 m/s, a CSV row every 5 ms, VTK every 50 ms) from its settled bed, the stroke
cut short at --end-width (default 0.035 m: 0.1 s, 5e4 steps). With --driver FreeWall the x = W
wall is the free wall of --mass-ratio M_w / M_p instead, pushed out by the bed until it rests or
reaches --end-width; its stroke's steps are read from the time the driver prints at its end. Each
round runs every thread count
with time.quiet_stretches=true and =false, one after the other, so that a slow minute of the
machine falls on both; the table gives each variant's median rate and range over the rounds
(particle-timesteps per second of the whole command, loading the bed included) and the median of
the rounds' ratios stretches / single steps. The two variants' CSV files must be the same bytes
(exit code 1 if not, and for any other error, with a one-line message). Needs the release build.
Without --bed, the first run pours and settles the main job's bed (its filling, about 50 s on the
AMD machine) in build/driver-stretches/ and later runs reuse it; the grains and the bed's width
are read from what the driver prints on loading it. The time loop's stretches are described in Documentation/Architecture.md, "How a
run flows"; the figures are in Documentation/Performance.md.
"""

import argparse
import configparser
import os
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DRIVERS = os.path.join(ROOT, "build", "release", "Drivers", "Janssen")
CONFIG = os.path.join(ROOT, "Drivers", "Janssen", "configs", "main-job.ini")


def run_driver(driver, output, settings):
    """Runs the driver; returns its wall-clock seconds and what it printed. Ends the script with the
    driver's error if it fails."""
    command = [os.path.join(DRIVERS, driver), "--config", CONFIG, "--output", output, "--set", "output.progress=false"]
    for setting in settings:
        command += ["--set", setting]
    start = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit(f"error: {' '.join(command)} failed with exit code {result.returncode}:\n{result.stderr}")
    return seconds, result.stdout


def loaded_bed(printed):
    """The grains and the width of the bed the driver says it loaded."""
    found = re.search(r"loaded settled bed '.*': (\d+) particles, W = (\S+) m", printed)
    if not found:
        sys.exit("error: the driver did not say which bed it loaded:\n" + printed)
    return int(found.group(1)), float(found.group(2))


def stroke_end_time(printed):
    """The time at which the free wall's stroke ended, as the driver prints it (the run starts at
    t = 0 from the bed)."""
    found = re.search(r"free wall at (?:rest|the end width) at t = (\S+) s", printed)
    if not found:
        sys.exit("error: the driver did not say when the free wall's stroke ended:\n" + printed)
    return float(found.group(1))


def csv_rows(path):
    with open(path, encoding="utf-8") as csv:
        return csv.read().splitlines()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5, help="rounds of every variant (default 5)")
    parser.add_argument("--threads", default="1,2", help="thread counts, comma-separated (default 1,2)")
    parser.add_argument("--end-width", type=float, default=0.035, help="width the stroke ends at [m]")
    parser.add_argument("--bed", help="a settled bed (default: pour one in build/driver-stretches)")
    parser.add_argument("--driver", default="MovingWall", choices=["MovingWall", "FreeWall"],
                        help="the dynamic driver (default MovingWall)")
    parser.add_argument("--mass-ratio", type=float, default=0.0625,
                        help="FreeWall: the wall's mass over the bed's (default 0.0625)")
    arguments = parser.parse_args()
    if arguments.rounds < 1:
        sys.exit("error: --rounds must be at least 1")
    try:
        thread_counts = [int(t) for t in arguments.threads.split(",")]
    except ValueError:
        sys.exit(f"error: --threads '{arguments.threads}' is not a comma-separated list of integers")
    if not all(1 <= t <= 256 for t in thread_counts):
        sys.exit("error: --threads must be between 1 and 256")
    if not (0.0 < arguments.end_width <= 1.0):
        sys.exit("error: --end-width must be in (0, 1] m, wider than the bed")
    if not (arguments.mass_ratio > 0.0):
        sys.exit("error: --mass-ratio must be positive")
    for driver in ("MovingWall", arguments.driver):
        if not os.access(os.path.join(DRIVERS, driver), os.X_OK):
            sys.exit(f"error: {os.path.join(DRIVERS, driver)} is missing; build with cmake --preset "
                     "release && cmake --build --preset release")

    work = os.path.join(ROOT, "build", "driver-stretches")
    os.makedirs(work, exist_ok=True)
    bed = arguments.bed or os.path.join(work, "bed", "main-job_bed.restart")
    if not os.path.exists(bed):
        if arguments.bed:
            sys.exit(f"error: the bed file '{bed}' does not exist")
        print("pouring and settling the main job's bed (once) ...", flush=True)
        run_driver("MovingWall", os.path.join(work, "bed"), ["wall.end_width=0.02501", "output.vtk_interval=0"])

    # The stroke's steps: the wall's travel over its speed times the time step (main-job.ini's),
    # from the width of the bed the first run reports.
    config = configparser.ConfigParser()
    config.read(CONFIG)
    time_step = config.getfloat("species", "contact_time") * config.getfloat("time", "step_fraction",
                                                                            fallback=0.02)
    grains = steps = None
    rates = {}
    ratios = {t: [] for t in thread_counts}
    for round_index in range(arguments.rounds):
        print(f"round {round_index + 1} of {arguments.rounds}", flush=True)
        for threads in thread_counts:
            seconds = {}
            for stretches in ("true", "false"):
                output = os.path.join(work, f"{arguments.driver}-threads{threads}-stretches-{stretches}")
                seconds[stretches], printed = run_driver(arguments.driver, output, [
                    f"fill.bed_file={bed}", f"wall.end_width={arguments.end_width}",
                    f"free_wall.end_width={arguments.end_width}",
                    f"free_wall.mass_ratio={arguments.mass_ratio}",
                    f"parallel.threads={threads}", f"time.quiet_stretches={stretches}"])
                if steps is None:
                    grains, width = loaded_bed(printed)
                    if arguments.end_width <= width:
                        sys.exit(f"error: --end-width {arguments.end_width} m is not wider than the bed "
                                 f"({width} m)")
                    if arguments.driver == "FreeWall":
                        steps = round(stroke_end_time(printed) / time_step)
                    else:
                        steps = round((arguments.end_width - width) /
                                      (config.getfloat("wall", "velocity") * time_step))
            rows = {s: csv_rows(os.path.join(work, f"{arguments.driver}-threads{threads}-stretches-{s}",
                                             "main-job.csv"))
                    for s in ("true", "false")}
            if rows["true"] != rows["false"]:
                print(f"error: the CSV files of {threads} thread(s) differ between stretches and "
                      "single steps", file=sys.stderr)
                sys.exit(1)
            for stretches, value in seconds.items():
                rates.setdefault((threads, stretches), []).append(grains * steps / value)
            ratios[threads].append(seconds["false"] / seconds["true"])

    stroke = (f"stroke to W = {arguments.end_width} m" if arguments.driver == "MovingWall" else
              f"free wall (M_w / M_p = {arguments.mass_ratio}, end width {arguments.end_width} m)")
    print(f"\nthe main job's {stroke} from its settled bed: {steps} "
          f"steps of {grains} grains, {arguments.rounds} rounds")
    print("| threads | quiet stretches [particle-timesteps/s] | single steps | stretches / single "
          "(median of the rounds' ratios, range) |")
    print("| ---: | ---: | ---: | ---: |")
    for threads in thread_counts:
        cells = []
        for stretches in ("true", "false"):
            values = rates[(threads, stretches)]
            cells.append(f"{statistics.median(values):.3g} ({min(values):.3g}-{max(values):.3g})")
        r = ratios[threads]
        print(f"| {threads} | {cells[0]} | {cells[1]} | {statistics.median(r):.3f} "
              f"({min(r):.3f}-{max(r):.3f}) |")
    print("the CSV files of the two variants are the same bytes on every thread count")


if __name__ == "__main__":
    main()
