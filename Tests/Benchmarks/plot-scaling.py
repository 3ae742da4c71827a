#!/usr/bin/python3
"""Plots the output of scaling-benchmark (its table rows) as cost per particle-timestep and memory
per particle against N; several tables (say one and two threads) give one curve each.

    ./Tests/Benchmarks/scaling-benchmark > scaling.txt
    /usr/bin/python3 Tests/Benchmarks/plot-scaling.py scaling.txt -o scaling.png
    /usr/bin/python3 Tests/Benchmarks/plot-scaling.py one.txt two.txt --labels "1 thread" "2 threads"
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_table(path):
    """The columns N, median, min, max (particle-timesteps per second), the resident bytes per
    particle and, from tables that have it (the last of 13 columns), the heap's bytes per particle
    (else None)."""
    rows, heap = [], []
    with open(path) as stream:
        for line in stream:
            fields = line.split()
            if len(fields) >= 6 and fields[0].replace(".", "").isdigit():
                rows.append([float(f) for f in fields[:6]])
                heap.append(float(fields[12]) if len(fields) == 13 else None)
    if not rows:
        sys.exit(f"error: '{path}' holds no scaling-benchmark rows")
    n, median, low, high, _, memory = np.array(rows).T
    return n, median, low, high, memory, (np.array(heap) if None not in heap else None)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("tables", nargs="+", help="scaling-benchmark outputs")
    parser.add_argument("--labels", nargs="+", help="one legend label per table (default: the file names)")
    parser.add_argument("-o", "--output", default="scaling.png")
    args = parser.parse_args()
    labels = args.labels if args.labels else args.tables
    if len(labels) != len(args.tables):
        sys.exit(f"error: {len(args.tables)} tables but {len(labels)} labels")
    figure, (cost, space) = plt.subplots(1, 2, figsize=(10, 4))
    for table, label in zip(args.tables, labels):
        n, median, low, high, memory, heap = read_table(table)
        line = cost.errorbar(n, 1e9 / median, yerr=[1e9 / median - 1e9 / high, 1e9 / low - 1e9 / median],
                             fmt="o-", capsize=3, label=label)
        color = line[0].get_color()
        middle = np.median(1e9 / median)
        cost.fill_between([n.min(), n.max()], 0.7 * middle, 1.3 * middle, color=color, alpha=0.12,
                          label=f"{label}: median +- 30 %")
        space.plot(n, memory, "s-", color=color, label=f"{label}: resident")
        if heap is not None:
            # The resident growth hides a bed that fits under an earlier peak; the heap does not.
            space.plot(n, heap, "^--", color=color, label=f"{label}: heap")
    cost.set_xscale("log")
    cost.set_xlabel("number of particles N")
    cost.set_ylabel("wall-clock cost per particle-timestep [ns]")
    cost.set_ylim(bottom=0)
    cost.legend(fontsize=8)
    space.axhline(1024, color="r", ls="--", label="1 KiB target")
    space.set_xscale("log")
    space.set_xlabel("number of particles N")
    space.set_ylabel("memory per particle [bytes]")
    space.set_ylim(bottom=0)
    space.legend(fontsize=8)
    figure.suptitle("JanssenDPM scaling, settled Janssen bed tiled along x")
    figure.tight_layout()
    figure.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
