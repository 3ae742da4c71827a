// The thread-range balancer: ranges cover the particles once, in order, and the shares move
// towards the threads' median speeds over each window.

#include "Interactions/ThreadRangeBalancer.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace janssen;

namespace {

/// Runs `steps` steps in which thread t needs secondsPerParticle[t] per particle.
void simulateSteps(ThreadRangeBalancer& balancer, std::size_t particles,
                   const std::vector<double>& secondsPerParticle, unsigned steps) {
    const auto teams = static_cast<unsigned>(secondsPerParticle.size());
    for (unsigned step = 0; step < steps; ++step) {
        const std::vector<std::int64_t> start = balancer.ranges(particles, teams);
        for (unsigned t = 0; t < teams; ++t) {
            balancer.record(t, secondsPerParticle[t] * static_cast<double>(start[t + 1] - start[t]));
        }
        balancer.endStep();
    }
}

/// Runs `windows` balancing windows in which thread t needs secondsPerParticle[t] per particle.
void simulate(ThreadRangeBalancer& balancer, std::size_t particles,
              const std::vector<double>& secondsPerParticle, unsigned windows) {
    simulateSteps(balancer, particles, secondsPerParticle, windows * balancer.window());
}

} // namespace

TEST(ThreadRangeBalancer, RangesStartEqualAndCoverEveryParticleOnce) {
    ThreadRangeBalancer balancer;
    const std::vector<std::int64_t> start = balancer.ranges(1001, 3);
    ASSERT_EQ(start.size(), 4u);
    EXPECT_EQ(start.front(), 0);
    EXPECT_EQ(start.back(), 1001);
    // The inner starts are the multiples of the alignment nearest to equal thirds.
    constexpr auto alignment = ThreadRangeBalancer::alignment;
    for (std::size_t t = 1; t + 1 < start.size(); ++t) {
        EXPECT_EQ(start[t] % alignment, 0) << "start " << t;
        EXPECT_NEAR(static_cast<double>(start[t]), 1001.0 * static_cast<double>(t) / 3.0, 0.5 * alignment);
        EXPECT_LT(start[t - 1], start[t]);
    }
    EXPECT_EQ(balancer.ranges(5, 1), (std::vector<std::int64_t>{0, 5}));
}

TEST(ThreadRangeBalancer, SharesMoveHalfwayToTheMeasuredSpeedsEachWindow) {
    // Thread 0 is twice as slow: its fair share is 1/3. Halfway each window: 0.5, 0.4167, 0.375...
    ThreadRangeBalancer balancer;
    simulate(balancer, 3000, {2e-9, 1e-9}, 1);
    EXPECT_NEAR(balancer.shares()[0], 0.5 * (0.5 + 1.0 / 3.0), 1e-3);
    simulate(balancer, 3000, {2e-9, 1e-9}, 10);
    EXPECT_NEAR(balancer.shares()[0], 1.0 / 3.0, 2e-3);
    const std::vector<std::int64_t> start = balancer.ranges(3000, 2);
    EXPECT_NEAR(static_cast<double>(start[1]), 1000.0, 0.5 * ThreadRangeBalancer::alignment);
    // Equal speeds bring it back to halves.
    simulate(balancer, 3000, {1e-9, 1e-9}, 12);
    EXPECT_NEAR(balancer.shares()[0], 0.5, 2e-3);
}

TEST(ThreadRangeBalancer, ASingleDisturbedStepDoesNotMoveTheShares) {
    // Equal speeds, but in one step of the window thread 1 took a hundred times as long (the host
    // took its core away): the median speed ignores it, where a sum of the window's times would
    // have measured thread 1 at 64 / 163 of thread 0's speed and moved its share to 0.39.
    ThreadRangeBalancer balancer;
    for (unsigned step = 0; step < ThreadRangeBalancer::defaultWindow; ++step) {
        const std::vector<std::int64_t> start = balancer.ranges(3000, 2);
        for (unsigned t = 0; t < 2; ++t) {
            const double slowdown = t == 1 && step == 10 ? 100.0 : 1.0;
            balancer.record(t, 1e-9 * slowdown * static_cast<double>(start[t + 1] - start[t]));
        }
        balancer.endStep();
    }
    EXPECT_NEAR(balancer.shares()[0], 0.5, 1e-3);
    // A thread that is slower in most steps still gets its smaller share.
    simulate(balancer, 3000, {2e-9, 1e-9}, 1);
    EXPECT_NEAR(balancer.shares()[0], 0.5 * (0.5 + 1.0 / 3.0), 1e-3);
}

TEST(ThreadRangeBalancer, AThreadCountChangeStartsAgainFromEqualShares) {
    ThreadRangeBalancer balancer;
    simulate(balancer, 3000, {3e-9, 1e-9}, 4);
    ASSERT_LT(balancer.shares()[0], 0.4);
    balancer.ranges(3000, 3);
    ASSERT_EQ(balancer.shares().size(), 3u);
    EXPECT_DOUBLE_EQ(balancer.shares()[0], 1.0 / 3.0);
}

TEST(ThreadRangeBalancer, FixedSharesStayAndBadSharesAreRefused) {
    ThreadRangeBalancer balancer;
    balancer.fixShares({0.2, 0.8});
    simulate(balancer, 1000, {1e-9, 5e-9}, 3);
    EXPECT_DOUBLE_EQ(balancer.shares()[0], 0.2);
    EXPECT_EQ(balancer.ranges(1000, 2)[1], 192); // 200 to the nearest multiple of 64
    EXPECT_THROW(balancer.fixShares({0.5, 0.6}), std::invalid_argument);
    EXPECT_THROW(balancer.fixShares({-0.5, 1.5}), std::invalid_argument);
    balancer.fixShares({});
    EXPECT_DOUBLE_EQ(balancer.shares()[0], 0.5);
}

TEST(ThreadRangeBalancer, ASetWindowMovesTheSharesEveryThatManyStepsAndNoSooner) {
    ThreadRangeBalancer balancer;
    EXPECT_EQ(balancer.window(), ThreadRangeBalancer::defaultWindow);
    balancer.setWindow(200);
    EXPECT_EQ(balancer.stepsBeforeUpdate(), 200u);
    // Thread 0 twice as slow: the shares stay equal for 199 steps, then move halfway to 1/3.
    simulateSteps(balancer, 3000, {2e-9, 1e-9}, 199);
    EXPECT_NEAR(balancer.shares()[0], 0.5, 1e-12);
    EXPECT_EQ(balancer.stepsBeforeUpdate(), 1u);
    simulateSteps(balancer, 3000, {2e-9, 1e-9}, 1);
    EXPECT_NEAR(balancer.shares()[0], 0.5 * (0.5 + 1.0 / 3.0), 1e-3);
    EXPECT_EQ(balancer.stepsBeforeUpdate(), 200u);
    EXPECT_THROW(balancer.setWindow(0), std::invalid_argument);
    EXPECT_THROW(balancer.setWindow(ThreadRangeBalancer::maxWindow + 1), std::invalid_argument);
    EXPECT_EQ(balancer.window(), 200u) << "a refused window leaves the window as it was";
}
