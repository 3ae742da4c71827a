// The per-thread signal of the thread team (Kernel/Parallel/PassSignal.h): its raise stores the
// pass without a fence, so a waiter that falls asleep just as the pass is raised may miss the
// wake-up; its first sleep is bounded for that. Every raise must therefore reach a sleeper within
// that bound, wherever it falls relative to the sleeper's going to sleep.

#include "Parallel/PassSignal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

using namespace janssen;

namespace {

using Clock = std::chrono::steady_clock;

double secondsBetween(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
}

} // namespace

TEST(PassSignal, ARaiseWakesASleeperWhereverItFallsAgainstItsGoingToSleep) {
    // The waiter is told to sleep at once (sleepNow) and goes to sleep some 5 us after it starts;
    // the raise comes 0-40 us after that start, before, across and after that moment. A notified
    // sleeper returns some 10 us after the raise on the test machine; one that only the bounded
    // first sleep wakes, after up to 1 ms (that is what the raise without a fence can leave to
    // it, rarely); a lost wake-up would keep it asleep for good. So: every waiter within 50 ms
    // (room for CTest's other tests on the cores), and few after more than 0.5 ms (with the
    // notification removed from raise, 398 of these 400 trials took longer than that).
    const std::atomic<bool> sleepNow{true};
    constexpr int trials = 400;
    double longest = 0.0;
    int slow = 0;
    for (int trial = 0; trial < trials; ++trial) {
        PassSignal signal;
        std::atomic<bool> started{false};
        Clock::time_point woke;
        std::thread waiter([&] {
            started.store(true);
            signal.waitFor(1, &sleepNow);
            woke = Clock::now();
        });
        while (!started.load()) {
        }
        const auto delay = std::chrono::microseconds(trial % 41);
        const Clock::time_point start = Clock::now();
        while (Clock::now() - start < delay) {
        }
        const Clock::time_point raised = Clock::now();
        signal.raise(1);
        waiter.join();
        const double latency = secondsBetween(raised, woke);
        longest = std::max(longest, latency);
        slow += latency > 0.5e-3 ? 1 : 0;
    }
    EXPECT_LT(longest, 0.05);
    EXPECT_LT(slow, trials / 4);
}

TEST(PassSignal, AWaiterSeesWhatTheRaiserWroteBeforeTheRaise) {
    // The raise is a release store and the wait an acquire load, so the raiser's plain writes
    // before the raise are the waiter's to read after the wait (ThreadSanitizer, in the tsan
    // preset, reports a data race here if that order is lost).
    for (int trial = 1; trial <= 200; ++trial) {
        PassSignal signal;
        int written = 0;
        std::thread raiser([&] {
            written = trial;
            signal.raise(1);
        });
        signal.waitFor(1);
        EXPECT_EQ(written, trial);
        raiser.join();
    }
}
