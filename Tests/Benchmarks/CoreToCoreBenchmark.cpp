/// \file CoreToCoreBenchmark.cpp
/// How long a cache line takes to go from one core to another and back: two threads, pinned to
/// the process's first two allowed cores, pass a counter to and fro, each on a cache line of its
/// own (one stores n, the other waits until it sees n and stores n back on its line). The median
/// round trip of `--repeats` blocks of `--round-trips` is printed, with the blocks' range.
///
/// A two-thread step waits for such crossings several times and reads the lines its neighbouring
/// range wrote, so its speed against one thread follows this figure: on the AMD EPYC machine of
/// the fifteenth session, the round trip went from 525-557 ns to 147-151 ns within an hour as
/// the host moved the virtual machine's cores, and two threads went from 1.59-1.66 to 1.90 times
/// one thread (Documentation/PerformanceLog.md). `check-performance-targets.py` prints it with
/// each sitting.
///
///     core-to-core-benchmark [--round-trips 200000] [--repeats 5]

#include "BenchmarkCores.h"
#include "BenchmarkOptions.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

/// A counter alone on its cache line, so that only the crossing being timed moves lines.
struct alignas(64) Mailbox {
    std::atomic<std::uint64_t> value{0};
};

/// The mean round trip [ns] of `roundTrips` passes between `first` and `second`.
double timeRoundTrips(int first, int second, std::uint64_t roundTrips) {
    Mailbox there;
    Mailbox back;
    std::thread answerer([&] {
        pinCallingThreadTo(second);
        for (std::uint64_t n = 1; n <= roundTrips; ++n) {
            while (there.value.load(std::memory_order_acquire) != n) {
            }
            back.value.store(n, std::memory_order_release);
        }
    });
    pinCallingThreadTo(first);
    // Wait until the answerer runs on its core, so that its start is not timed.
    there.value.store(1, std::memory_order_release);
    while (back.value.load(std::memory_order_acquire) != 1) {
    }
    const auto start = std::chrono::steady_clock::now();
    for (std::uint64_t n = 2; n <= roundTrips; ++n) {
        there.value.store(n, std::memory_order_release);
        while (back.value.load(std::memory_order_acquire) != n) {
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    answerer.join();
    return 1e9 * seconds / static_cast<double>(roundTrips - 1);
}

} // namespace

int main(int argc, char** argv) {
    namespace po = boost::program_options;
    std::uint64_t roundTrips = 200000;
    int repeats = 5;
    po::options_description options("core-to-core-benchmark options");
    options.add_options()("help", "print the options")("round-trips",
                                                       po::value(&roundTrips)->default_value(roundTrips),
                                                       "round trips per block (at least 2)")(
        "repeats", po::value(&repeats)->default_value(repeats), "timed blocks (at least 1)");
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
        if (roundTrips < 2 || repeats < 1) {
            throw std::invalid_argument("--round-trips must be at least 2 and --repeats at least 1");
        }
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    const std::vector<int> cores = allowedCores(2);
    if (cores.size() < 2) {
        std::cerr << "error: core-to-core-benchmark needs two allowed cores, the process has " << cores.size()
                  << "\n";
        return 2;
    }
    std::vector<double> blocks;
    for (int r = 0; r < repeats; ++r) {
        blocks.push_back(timeRoundTrips(cores[0], cores[1], roundTrips));
    }
    std::vector<double> sorted = blocks;
    std::sort(sorted.begin(), sorted.end());
    std::printf("core %d <-> core %d: round trip median %.1f ns (blocks %.1f-%.1f ns, %d blocks of %llu)\n",
                cores[0], cores[1], sorted[sorted.size() / 2], sorted.front(), sorted.back(), repeats,
                static_cast<unsigned long long>(roundTrips));
    return 0;
}
