// DisplacementBound (Kernel/Interactions/DisplacementBound.h) must never fall below the true
// displacement of a drifting particle, rounding included: the lists are rebuilt at the same steps
// as with measured displacements only if it does not.

#include "Interactions/DisplacementBound.h"
#include "Math/RandomGenerator.h"
#include "Math/Vec3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace janssen;

namespace {

/// Drifts a particle from `start` for `steps` steps of dt with the velocities `velocity(step)`,
/// as the time loop does (x += dt v), growing a bound from |v|; returns by how much the bound's
/// square exceeded the squared displacement at its tightest (negative: the bound failed).
template <class Velocity>
double smallestSlack(const Vec3& start, double timeStep, int steps, double driftRounding, Velocity velocity) {
    DisplacementBound bound;
    bound.reset(0.0, driftRounding);
    Vec3 x = start;
    double slack = std::numeric_limits<double>::infinity();
    for (int step = 0; step < steps; ++step) {
        const Vec3 v = velocity(step);
        x = x + timeStep * v;
        bound.grow(v.squaredNorm(), timeStep);
        slack = std::min(slack, bound.squared() - (x - start).squaredNorm());
    }
    return slack;
}

/// The drift rounding the handler allows for coordinates up to `largestCoordinate`
/// (InteractionHandler::rebuild).
double driftRoundingFor(double largestCoordinate, double skin) {
    return 4.0 * std::numeric_limits<double>::epsilon() * (largestCoordinate + skin);
}

} // namespace

TEST(DisplacementBound, IsInfiniteUntilReset) {
    DisplacementBound bound;
    EXPECT_TRUE(std::isinf(bound.squared()));
    bound.reset(4e-8, 0.0);
    EXPECT_NEAR(bound.squared(), 4e-8, 1e-15);
}

TEST(DisplacementBound, HoldsForRandomDriftsOfAGrain) {
    // Velocities of a grain in a bed (up to 1 m/s, changing direction every step), dt = 2e-6 s,
    // coordinates of a few centimetres: the bound grows as the sum of |v| dt, which a random walk
    // stays well inside, and a straight run meets within the relative margin.
    RandomGenerator random(11);
    const Vec3 start(0.0213, 0.0071, 0.0339);
    const double rounding = driftRoundingFor(0.04, 5e-4);
    const double walk = smallestSlack(start, 2e-6, 5000, rounding, [&](int) {
        return Vec3(random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0));
    });
    EXPECT_GT(walk, 0.0);
    const double straight =
        smallestSlack(start, 2e-6, 5000, rounding, [](int) { return Vec3(0.3, -0.4, 1.2); });
    EXPECT_GE(straight, 0.0);
}

TEST(DisplacementBound, CoversTheRoundingOfTheDriftFarFromTheOrigin) {
    // At x = 1000 m an ulp is 1.1e-13 m. A drift of 0.6 ulp per step rounds to a whole ulp, so the
    // particle moves 1.7 times dt |v|: the bound holds only with the drift-rounding term.
    const Vec3 start(1000.3, 1000.7, 999.1);
    const double ulp = std::nextafter(1000.3, 2000.0) - 1000.3;
    const double timeStep = 1e-5;
    const Vec3 velocity(0.6 * ulp / timeStep, 0.0, 0.0);
    const auto constant = [&](int) { return velocity; };
    EXPECT_GE(smallestSlack(start, timeStep, 2000, driftRoundingFor(1000.7, 5e-4), constant), 0.0);
    EXPECT_LT(smallestSlack(start, timeStep, 2000, 0.0, constant), 0.0)
        << "without the rounding term the bound should fail here (else this test shows nothing)";
}
