/// \file HostGapsBenchmark.cpp
/// How much of each core the machine takes away from a busy program: one thread per allowed core,
/// pinned there, reads the clock in a tight loop for `--seconds` and records every gap between
/// two readings longer than `--threshold-us` (the host running another virtual machine on that
/// core, an interrupt storm, a process of ours preempting the thread). It prints per core the
/// share of the time lost in gaps, their number by length and the longest, and the share lost on *either*
/// core (the union of the gaps), which is what a two-thread run loses when its threads wait for
/// each other every step, against a one-thread run's share of one core. The two-thread targets of
/// the Performance issue depend on this more than the one-thread ones (Documentation/PerformanceLog.md,
/// tenth session), so `check-performance-targets.py` prints it with each sitting. A core slowed
/// without a gap (a neighbour on the same physical core) shows in the speed of its readings: the
/// slowest tenth of its 10 ms windows against their median.
///
///     host-gaps-benchmark [--seconds 2] [--threshold-us 20]

#include "BenchmarkCores.h"
#include "BenchmarkOptions.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>
#include <utility>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

/// The gaps one core's spinning thread saw, as [start, end) in seconds since the common start.
struct CoreGaps {
    int core = -1;
    std::vector<std::pair<double, double>> gaps;
    double lostSeconds = 0.0;
    double longestSeconds = 0.0;
    std::vector<double> readingsPerWindow; ///< clock readings in each 10 ms window (its speed)
};

constexpr double windowSeconds = 0.01;

/// Spins on `core` until `stop` and records the gaps between clock readings above `threshold`.
void spinAndRecord(CoreGaps& result, Clock::time_point start, Clock::time_point stop, double threshold) {
    pinCallingThreadTo(result.core);
    auto last = Clock::now();
    auto windowEnd =
        last + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(windowSeconds));
    double readings = 0.0;
    while (last < stop) {
        const auto now = Clock::now();
        readings += 1.0;
        if (now >= windowEnd) {
            result.readingsPerWindow.push_back(readings);
            readings = 0.0;
            windowEnd +=
                std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(windowSeconds));
        }
        const double gap = std::chrono::duration<double>(now - last).count();
        if (gap > threshold) {
            result.gaps.emplace_back(std::chrono::duration<double>(last - start).count(),
                                     std::chrono::duration<double>(now - start).count());
            result.lostSeconds += gap;
            result.longestSeconds = std::max(result.longestSeconds, gap);
        }
        last = now;
    }
}

/// The total length of the union of all cores' gaps [s].
double unionSeconds(const std::vector<CoreGaps>& cores) {
    std::vector<std::pair<double, double>> all;
    for (const CoreGaps& core : cores) {
        all.insert(all.end(), core.gaps.begin(), core.gaps.end());
    }
    std::sort(all.begin(), all.end());
    double total = 0.0;
    double coveredUntil = -1.0;
    for (const auto& [begin, end] : all) {
        const double from = std::max(begin, coveredUntil);
        if (end > from) {
            total += end - from;
        }
        coveredUntil = std::max(coveredUntil, end);
    }
    return total;
}

} // namespace

int main(int argc, char** argv) {
    namespace po = boost::program_options;
    double seconds = 2.0;
    double thresholdMicroseconds = 20.0;
    po::options_description options("host-gaps-benchmark options");
    options.add_options()("help", "print the options")("seconds", po::value(&seconds)->default_value(seconds),
                                                       "how long each core's thread spins [s]")(
        "threshold-us", po::value(&thresholdMicroseconds)->default_value(thresholdMicroseconds),
        "the shortest gap between two clock readings that counts as lost time [us]");
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
        if (!(seconds > 0.0) || !(thresholdMicroseconds > 0.0)) {
            throw std::invalid_argument("--seconds and --threshold-us must be positive");
        }
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }

    std::vector<CoreGaps> cores;
    for (int core : allowedCores(CPU_SETSIZE)) {
        cores.emplace_back().core = core;
    }
    if (cores.empty()) {
        std::cerr << "error: cannot read the cores this process may use\n";
        return 2;
    }
    const auto start = Clock::now() + std::chrono::milliseconds(20); // the threads start first
    const auto stop =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    std::vector<std::thread> threads;
    for (CoreGaps& core : cores) {
        threads.emplace_back([&core, start, stop, thresholdMicroseconds] {
            std::this_thread::sleep_until(start);
            spinAndRecord(core, start, stop, 1e-6 * thresholdMicroseconds);
        });
    }
    for (std::thread& thread : threads) {
        thread.join();
    }
    for (const CoreGaps& core : cores) {
        std::printf("core %d: lost %.2f %% in %zu gaps over %.0f us (longest %.0f us)\n", core.core,
                    100.0 * core.lostSeconds / seconds, core.gaps.size(), thresholdMicroseconds,
                    1e6 * core.longestSeconds);
    }
    const double classes[] = {50e-6, 200e-6, 1e-3};
    for (const CoreGaps& core : cores) {
        std::size_t counts[4] = {};
        for (const auto& [begin, end] : core.gaps) {
            const double gap = end - begin;
            counts[std::upper_bound(std::begin(classes), std::end(classes), gap) - std::begin(classes)]++;
        }
        std::printf(
            "core %d: gaps per second up to 50 us %.0f, 50-200 us %.0f, 200 us-1 ms %.0f, over 1 ms %.1f\n",
            core.core, static_cast<double>(counts[0]) / seconds, static_cast<double>(counts[1]) / seconds,
            static_cast<double>(counts[2]) / seconds, static_cast<double>(counts[3]) / seconds);
    }
    for (CoreGaps& core : cores) {
        std::vector<double>& speeds = core.readingsPerWindow;
        if (speeds.size() < 10) {
            continue;
        }
        std::sort(speeds.begin(), speeds.end());
        const double median = speeds[speeds.size() / 2];
        std::printf(
            "core %d: the slowest tenth of the 10 ms windows read the clock at %.2f of the median speed or "
            "less (slowest %.2f)\n",
            core.core, speeds[speeds.size() / 10] / median, speeds.front() / median);
    }
    std::printf("lost on either core: %.2f %% of %.1f s\n", 100.0 * unionSeconds(cores) / seconds, seconds);
    return 0;
}
