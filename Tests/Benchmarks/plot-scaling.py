#!/usr/bin/python3
"""Plots the output of scaling-benchmark (its table rows) as cost per particle-timestep and memory
per particle against N.

    ./Tests/Benchmarks/scaling-benchmark > scaling.txt
    /usr/bin/python3 Tests/Benchmarks/plot-scaling.py scaling.txt -o scaling.png
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table", help="scaling-benchmark output")
    parser.add_argument("-o", "--output", default="scaling.png")
    args = parser.parse_args()
    rows = []
    with open(args.table) as stream:
        for line in stream:
            fields = line.split()
            if len(fields) >= 6 and fields[0].replace(".", "").isdigit():
                rows.append([float(f) for f in fields[:6]])
    if not rows:
        sys.exit(f"error: '{args.table}' holds no scaling-benchmark rows")
    data = np.array(rows)
    n, median, low, high, nanoseconds, memory = data.T
    figure, (cost, space) = plt.subplots(1, 2, figsize=(10, 4))
    cost.errorbar(n, 1e9 / median, yerr=[1e9 / median - 1e9 / high, 1e9 / low - 1e9 / median], fmt="o-", capsize=3)
    cost.axhline(np.median(1e9 / median), color="0.5", ls=":", label="median")
    cost.fill_between([n.min(), n.max()], 0.7 * np.median(1e9 / median), 1.3 * np.median(1e9 / median),
                      color="0.9", label="median +- 30 %")
    cost.set_xscale("log")
    cost.set_xlabel("number of particles N")
    cost.set_ylabel("cost per particle-timestep [ns]")
    cost.set_ylim(bottom=0)
    cost.legend(fontsize=8)
    space.plot(n, memory, "s-")
    space.axhline(1024, color="r", ls="--", label="1 KiB target")
    space.set_xscale("log")
    space.set_xlabel("number of particles N")
    space.set_ylabel("memory per particle [bytes]")
    space.set_ylim(bottom=0)
    space.legend(fontsize=8)
    figure.suptitle("JanssenDPM scaling, settled Janssen bed tiled along x, one thread")
    figure.tight_layout()
    figure.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
