#pragma once
/// \file ThreadRangeBalancer.h
/// How the parallel loops split the particles among threads: in contiguous index ranges sized in
/// proportion to how fast each thread has worked. Equal ranges would make every step wait for the
/// slowest thread, and on a shared machine the cores are not equally fast (on the 2-core test
/// machine one core ran the benchmark at 1.4e7 particle-timesteps per second, the other at 2.1e7;
/// Documentation/PerformanceLog.md). Each thread reports the seconds its range took; every `window`
/// steps the shares move towards the threads' speeds, each the median over the window's steps: a
/// step that something else slowed (the host taking a core away for a millisecond, a worker
/// woken late) says nothing about the split, and in a sum of the window's times it would move
/// the shares as far as a thread twice as slow (PerformanceLog.md, ninth session).
///
/// The split changes no result: the parallel loops give the serial loops' forces bit for bit for
/// any ranges whose starts are multiples of `alignment` (ParallelForces.cpp, WallBlockSums.h), so
/// the trajectory does not depend on the timings.

#include "Interactions/WallBlockSums.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace janssen {

/// Contiguous particle ranges for the threads, sized by their measured speeds (see the file comment).
class ThreadRangeBalancer {
public:
    /// Steps between updates of the shares, unless setWindow says otherwise.
    static constexpr unsigned defaultWindow = 64;
    /// The longest window setWindow takes.
    static constexpr unsigned maxWindow = 1024;
    /// Every range but the last starts at a multiple of this many particles, so that each block
    /// of the wall sums (WallBlockSums.h) lies in one range.
    static constexpr std::int64_t alignment = wallSumBlock;

    /// The ranges for `particleCount` particles on `teams` threads: thread t owns
    /// [start[t], start[t + 1]), start[0] = 0 and start[teams] = particleCount, the other starts
    /// the multiples of `alignment` nearest to the shares. Equal shares at first and whenever the
    /// thread count changes.
    const std::vector<std::int64_t>& ranges(std::size_t particleCount, unsigned teams);

    /// The ranges of the last ranges() call.
    const std::vector<std::int64_t>& currentRanges() const { return start_; }

    /// Thread `team` took `seconds` for its range of the last ranges() call.
    void record(unsigned team, double seconds);

    /// Thread `team` spent `seconds` of the last step on work outside its range while the others
    /// still had work of theirs (member 0's work between the steps of a job, while the others do
    /// their move for the next step): its share leaves room for it.
    void recordOtherWork(unsigned team, double seconds) {
        if (team < samples_.size()) {
            samples_[team].otherSeconds += seconds; // counted with its next record
        }
    }

    /// How many more steps (endStep calls) the shares, and with them the ranges, stay as they are.
    std::uint64_t stepsBeforeUpdate() const {
        return fixed_ ? std::numeric_limits<std::uint64_t>::max() : window_ - std::min(steps_, window_ - 1);
    }

    /// Steps between updates of the shares.
    unsigned window() const { return window_; }
    /// Sets the steps between updates of the shares, in [1, maxWindow]; the window under way
    /// starts again. A quiet job on several threads lasts at most one window.
    void setWindow(unsigned steps);

    /// Ends a step: every `window` steps, moves the shares halfway towards each thread's median
    /// speed over the window's steps (particles per second), unless the shares are fixed.
    void endStep();

    /// Fixes the shares (fractions of the particles, one per thread, summing to 1) and stops
    /// balancing; an empty vector returns to balancing from equal shares. For tests: any split
    /// must give the same result. Shares for another number of threads than ranges() is next
    /// called with are dropped there (equal shares, balancing again).
    void fixShares(std::vector<double> shares);

    /// The current shares.
    const std::vector<double>& shares() const { return shares_; }

private:
    void reset(unsigned teams);
    /// Sizes every thread's samples for the window, and starts them again.
    void resizeSamples();

    std::vector<double> shares_;
    std::vector<std::int64_t> start_;
    /// One thread's speeds (particles per second) in the steps of this window, on cache lines of
    /// their own (each thread records its own in every step): `speed` holds a window and one
    /// cache line more, so that no two threads' samples share a line.
    struct alignas(64) WindowSamples {
        std::vector<double> speed;
        unsigned count = 0;
        double otherSeconds = 0.0; ///< recordOtherWork's, not yet in a sample
    };
    std::vector<WindowSamples> samples_;
    std::vector<double> speed_; ///< each thread's median speed (no allocation per window)
    unsigned steps_ = 0;
    unsigned window_ = defaultWindow;
    bool fixed_ = false;
};

} // namespace janssen
