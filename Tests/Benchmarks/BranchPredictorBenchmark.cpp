/// \file BranchPredictorBenchmark.cpp
/// How long a sequence of unpredictable branches the processor's branch predictor learns when the
/// same sequence comes again and again, as a settled bed's touch tests do every time step. A loop
/// walks N random numbers and branches on each being below one half (a coin toss per branch),
/// the same N numbers over and over; it prints the time per branch against N. While the
/// predictor holds the whole sequence a branch costs a fraction of a nanosecond; beyond, half of
/// them are mispredicted. PerformanceLog.md, "Branches the predictor cannot learn", for what it
/// explains.
///
///     branch-predictor-benchmark [--lengths 1000,3000,10000,...] [--branches 300000000]

#include "BenchmarkOptions.h"
#include "CommaList.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace po = boost::program_options;

namespace {

/// One pass over the sequence: counts the values below one half, with a branch on each (the
/// empty asm keeps the compiler from turning the branch into a select).
[[gnu::noinline]] std::size_t countBelowHalf(const std::vector<double>& values) {
    std::size_t count = 0;
    for (double value : values) {
        if (value < 0.5) {
            ++count;
            asm volatile("");
        }
    }
    return count;
}

} // namespace

int main(int argc, char** argv) {
    std::string lengths = "1000,3000,10000,20000,30000,60000,100000,300000,1000000";
    double branches = 3e8;
    po::options_description options("branch-predictor-benchmark options");
    options.add_options()("help",
                          "show this help")("lengths", po::value(&lengths)->default_value(lengths),
                                            "comma-separated lengths of the repeated sequence of branches")(
        "branches", po::value(&branches)->default_value(branches), "branches timed per length");
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
        std::mt19937_64 random(3);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        std::printf("%10s %14s %12s\n", "branches", "ns/branch", "taken");
        for (std::size_t length : parseCommaList(lengths)) {
            if (length == 0) {
                throw std::invalid_argument("--lengths: a length must be positive");
            }
            std::vector<double> values(length);
            for (double& value : values) {
                value = unit(random);
            }
            std::size_t count = 0;
            for (int pass = 0; pass < 20; ++pass) { // the predictor learns the sequence
                count += countBelowHalf(values);
            }
            const auto passes = std::max<std::size_t>(1, static_cast<std::size_t>(branches) / length);
            const auto start = std::chrono::steady_clock::now();
            for (std::size_t pass = 0; pass < passes; ++pass) {
                count += countBelowHalf(values);
            }
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double timed = static_cast<double>(passes * length);
            // "taken": the fraction of branches taken (about one half: a coin toss each).
            std::printf("%10zu %14.2f %12.3f\n", length, 1e9 * seconds / timed,
                        static_cast<double>(count) / (timed + 20.0 * static_cast<double>(length)));
        }
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    return 0;
}
