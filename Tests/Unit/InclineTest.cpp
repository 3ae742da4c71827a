// A sphere on an inclined plane (a tilted InfiniteWall, gravity along -z), released at rest at its
// static equilibrium overlap. Rigid-body mechanics: if the friction it needs to roll, 2/7 m g
// sin(theta), is below mu m g cos(theta), i.e. tan(theta) < 3.5 mu, it rolls without slipping and
// accelerates at 5/7 g sin(theta); otherwise it slides with g (sin(theta) - mu cos(theta)).
//
// The acceleration is measured as the change of the downhill velocity between t = 20 tc and
// t = 100 tc, after the tangential spring has built up (its oscillation is damped within a few tc).

#include "DPMBase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace janssen;

namespace {

struct InclineRun {
    double acceleration = 0.0; ///< downhill acceleration over the window [m/s^2]
    double slipVelocity = 0.0; ///< downhill velocity of the contact point at the end [m/s]
    double velocity = 0.0;     ///< downhill velocity of the centre at the end [m/s]
};

constexpr double contactTime = 1e-3; // tc [s]
constexpr double g = 9.81;           // |gravity| [m/s^2]

InclineRun runIncline(double thetaDegrees, double mu) {
    const double theta = thetaDegrees * std::numbers::pi / 180.0;
    // m: unit normal of the plane pointing into the particle region; s: downhill unit vector.
    const Vec3 m(std::sin(theta), 0.0, std::cos(theta));
    const Vec3 s(std::cos(theta), 0.0, -std::sin(theta));

    DPMBase sim;
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = contactTime;
    p.restitution = 0.5;
    p.slidingFriction = mu;
    const LinearViscoelasticFrictionLaw law(p);
    const SpeciesIndex grain = sim.species().add({"grain", 2500.0, law});
    const SpeciesIndex wall = sim.species().add({"wall", 0.0, law});
    sim.species().setPairLaw(grain, wall, law);
    sim.walls().emplace<InfiniteWall>("incline", wall, Vec3(-m), Vec3(0, 0, 0));
    sim.setGravity(Vec3(0, 0, -g));

    // At rest the normal spring carries the normal weight: k delta = m_i g cos(theta), with
    // k = m_i * stiffnessPerMass for a wall contact.
    const double radius = 2.5e-3;
    const double overlap = g * std::cos(theta) / law.stiffnessPerMass();
    sim.particles().add((radius - overlap) * m, radius, grain, 2500.0);
    sim.initialize(); // dt = tc/50

    auto downhillVelocity = [&] { return sim.particles().velocity[0].dot(s); };
    const auto stepsTo = [&](double t) {
        return static_cast<std::uint64_t>(std::llround(t / sim.timeStepSize()));
    };
    const std::uint64_t windowStart = stepsTo(20.0 * contactTime);
    const std::uint64_t windowEnd = stepsTo(100.0 * contactTime);
    double startVelocity = 0.0, startTime = 0.0;
    while (sim.step() < windowEnd) {
        sim.timeStep();
        if (sim.step() == windowStart) {
            startVelocity = downhillVelocity();
            startTime = sim.time();
        }
    }
    InclineRun run;
    run.acceleration = (downhillVelocity() - startVelocity) / (sim.time() - startTime);
    run.velocity = downhillVelocity();
    const double arm = radius - (radius - sim.walls()[0].distance(sim.particles().position[0])) * 0.5;
    run.slipVelocity =
        (sim.particles().velocity[0] - arm * sim.particles().angularVelocity[0].cross(m)).dot(s);
    EXPECT_EQ(sim.contactStatistics().wallContacts, 1u) << "the sphere must stay on the plane";
    return run;
}

void report(const char* what, double measured, double expected) {
    std::printf("[ measured ] %s: %.6g m/s^2 (expected %.6g, error %.4f %%)\n", what, measured, expected,
                100.0 * std::abs(measured / expected - 1.0));
}

double rollingAcceleration(double thetaDegrees) {
    return 5.0 / 7.0 * g * std::sin(thetaDegrees * std::numbers::pi / 180.0);
}
double slidingAcceleration(double thetaDegrees, double mu) {
    const double theta = thetaDegrees * std::numbers::pi / 180.0;
    return g * (std::sin(theta) - mu * std::cos(theta));
}

} // namespace

TEST(Incline, RollsWithoutSlippingBelowTheThreshold) {
    // mu = 0.5, theta = 30 deg: tan(theta) = 0.577 < 3.5 mu = 1.75. a = 5/7 g sin(theta) within 1 %,
    // and the contact point is at rest: slip velocity below 1e-3 of the centre's velocity.
    const auto run = runIncline(30.0, 0.5);
    report("rolling, mu 0.5, 30 deg", run.acceleration, rollingAcceleration(30.0));
    EXPECT_NEAR(run.acceleration, rollingAcceleration(30.0), 0.01 * rollingAcceleration(30.0));
    EXPECT_LT(std::abs(run.slipVelocity), 1e-3 * run.velocity);
}

TEST(Incline, RollsJustBelowTheThreshold) {
    // mu = 0.2, theta = 30 deg: tan(theta) = 0.577 < 3.5 mu = 0.7 (the friction needed is 82 % of
    // the Coulomb limit). Still rolling: a = 5/7 g sin(theta) within 1 %.
    const auto run = runIncline(30.0, 0.2);
    report("rolling, mu 0.2, 30 deg", run.acceleration, rollingAcceleration(30.0));
    EXPECT_NEAR(run.acceleration, rollingAcceleration(30.0), 0.01 * rollingAcceleration(30.0));
    EXPECT_LT(std::abs(run.slipVelocity), 1e-3 * run.velocity);
}

TEST(Incline, SlidesAboveTheThreshold) {
    // mu = 0.1, theta = 30 deg: tan(theta) = 0.577 > 3.5 mu = 0.35. a = g (sin - mu cos) within 1 %,
    // and the contact point slips downhill.
    const auto run = runIncline(30.0, 0.1);
    report("sliding, mu 0.1, 30 deg", run.acceleration, slidingAcceleration(30.0, 0.1));
    EXPECT_NEAR(run.acceleration, slidingAcceleration(30.0, 0.1), 0.01 * slidingAcceleration(30.0, 0.1));
    EXPECT_GT(run.slipVelocity, 0.1 * run.velocity);
}

TEST(Incline, SlidesJustAboveTheThreshold) {
    // mu = 0.15, theta = 30 deg: tan(theta) = 0.577 > 3.5 mu = 0.525. Sliding, within 1 %; the slip
    // grows at g (sin - 3.5 mu cos) = 0.44 m/s^2, i.e. to 12 % of the centre's velocity.
    const auto run = runIncline(30.0, 0.15);
    report("sliding, mu 0.15, 30 deg", run.acceleration, slidingAcceleration(30.0, 0.15));
    EXPECT_NEAR(run.acceleration, slidingAcceleration(30.0, 0.15), 0.01 * slidingAcceleration(30.0, 0.15));
    EXPECT_GT(run.slipVelocity, 0.05 * run.velocity);
}

TEST(Incline, FrictionlessSlidesAtFullGravityComponent) {
    // mu = 0: no tangential force, a = g sin(theta) within 1 %.
    const auto run = runIncline(20.0, 0.0);
    report("frictionless, 20 deg", run.acceleration, slidingAcceleration(20.0, 0.0));
    EXPECT_NEAR(run.acceleration, slidingAcceleration(20.0, 0.0), 0.01 * slidingAcceleration(20.0, 0.0));
}

TEST(Incline, VeryLargeFrictionRollsEvenOnASteepPlane) {
    // mu = 10, theta = 60 deg: tan(theta) = 1.73 < 35. Rolls: a = 5/7 g sin(theta) within 1 %.
    const auto run = runIncline(60.0, 10.0);
    report("rolling, mu 10, 60 deg", run.acceleration, rollingAcceleration(60.0));
    EXPECT_NEAR(run.acceleration, rollingAcceleration(60.0), 0.01 * rollingAcceleration(60.0));
    EXPECT_LT(std::abs(run.slipVelocity), 1e-3 * run.velocity);
}
