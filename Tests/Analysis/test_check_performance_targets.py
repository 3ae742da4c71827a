"""Tests/Benchmarks/check-performance-targets.py: it reads the benchmarks' output as they print it
(lines copied from real runs) and judges each target by its rounds."""
import importlib.util
import os

import pytest

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Benchmarks",
                      "check-performance-targets.py")
spec = importlib.util.spec_from_file_location("check_performance_targets", SCRIPT)
targets = importlib.util.module_from_spec(spec)
spec.loader.exec_module(targets)

COMPARE_OUTPUT = """\
bed: read the settled bed from settled-bed-N3183-tc0.0001.restart
repeat 1 threads1: 2.01e+07 particle-timesteps/s
threads1: median 2.032e+07 (1.000 of threads1; per round 1.000, 1.000-1.000), spread 2.006e+07-2.059e+07, 0 outputs
threads2: median 3.576e+07 (1.759 of threads1; per round 1.759, 1.756-1.763), spread 3.522e+07-3.629e+07, 0 outputs
threads2: the threads' shares of the particles at the end: 0.504 0.496
threads1+quiet: median 2.107e+07 (1.037 of threads1; per round 1.037, 1.016-1.057), spread 2.093e+07-2.121e+07
threads2+quiet: median 3.571e+07 (1.757 of threads1; per round 1.759, 1.635-1.883), spread 3.365e+07-3.778e+07
threads2+quiet: the threads' shares of the particles at the end: 0.489 0.511
particle-timesteps/s: 2.032e+07
"""

SCALING_OUTPUT = """\
         N   pts/s median          min          max         ns/pts B/particle   contacts/p  E_kin/p [J]     list/p  rebuilds    pair loop  paired  heap B/p
      1000      2.314e+07    2.289e+07    2.336e+07          43.22          0        1.980     1.87e-08      2.995         0  branch-free    0.98       570
      3183      2.157e+07    2.149e+07    2.162e+07          46.37          0        2.046     3.07e-09      3.010         0  branch-free    0.98       552
     31830       1.78e+07    1.749e+07    1.797e+07          56.16        443        1.730     5.55e-08      3.138         0  branch-free    0.98       477
   1005828      1.813e+07    1.805e+07    1.817e+07          55.14        995        1.699     6.05e-08      3.152         0  branch-free    0.98       470
cost relative to the round's median over the sizes (median of 3 rounds):
      1000    0.929
      3183    1.012
flatness: relative cost from 0.929 to 1.192 (largest / smallest 1.28)
"""


def test_compare_medians_are_read_per_variant():
    medians = targets.variant_medians(COMPARE_OUTPUT)
    assert medians == {"threads1": 2.032e7, "threads2": 3.576e7, "threads1+quiet": 2.107e7,
                       "threads2+quiet": 3.571e7}
    assert targets.last_rate(COMPARE_OUTPUT) == 2.032e7


def test_scaling_gives_flatness_and_the_larger_memory_figure_of_any_size():
    flatness, bytes_per_particle = targets.scaling_figures(SCALING_OUTPUT)
    assert flatness == 1.28
    assert bytes_per_particle == 995  # the resident figure of 1e6 grains beats every heap figure
    heap_only = SCALING_OUTPUT.replace("        995  ", "        400  ")
    assert targets.scaling_figures(heap_only)[1] == 570  # the heap of 1000 grains, whose resident figure is 0


@pytest.mark.parametrize("values, status", [
    ([2.1e7, 2.0e7, 2.2e7], "met"),
    ([2.1e7, 1.9e7, 2.05e7], "met in the median (2 of 3 rounds)"),
    ([1.9e7, 1.95e7, 2.05e7], "**missed** (1 of 3 rounds)"),
])
def test_a_target_is_judged_by_its_rounds(values, status):
    target = targets.Target("one thread", 2e7)
    target.values = values
    assert target.row().endswith(f"| {status} |")
    assert target.missed() == status.startswith("**missed**")


def test_an_upper_bound_is_met_only_below_it():
    memory = targets.Target("memory", 1024, at_least=False)
    memory.values = [1024.0]
    assert memory.missed()
    memory.values = [1023.0]
    assert not memory.missed()
    assert targets.Target("not run", 1.0).row().endswith("| not measured | | |")


def test_the_round_trip_is_read_from_core_to_core_benchmark():
    output = "core 0 <-> core 1: round trip median 151.2 ns (blocks 147.0-160.3 ns, 5 blocks of 200000)\n"
    assert targets.round_trip(output) == "151.2 ns"
    assert targets.round_trip("error: core-to-core-benchmark needs two allowed cores, the process has 1\n") == "?"
