// Isolated head-on collisions without gravity: the linear spring-dashpot law gives exactly the
// requested contact time tc and restitution e (paper Eqs. 3, 5-7), for equal and unequal masses
// and for a sphere hitting a wall, up to the time discretisation (dt = tc/1000 here).
//
// Measured: the restitution is minus the ratio of the normal relative velocity after and before
// the contact; the duration runs from the overlap's zero crossing on entry to the one on exit, each
// found by linear interpolation between the two steps that bracket it.

#include "DPMBase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

using namespace janssen;

namespace {

constexpr double contactTime = 1e-3;              // tc [s]
constexpr double timeStep = contactTime / 1000.0; // dt [s]
constexpr double approachSpeed = 0.1;             // normal relative speed before contact [m/s]

struct CollisionMeasurement {
    double restitution = std::numeric_limits<double>::quiet_NaN();
    double duration = std::numeric_limits<double>::quiet_NaN();
};

LinearViscoelasticFrictionLaw frictionlessLaw(double tc, double e) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = tc;
    p.restitution = e;
    p.slidingFriction = 0.0;
    return LinearViscoelasticFrictionLaw(p);
}

/// Steps `sim` through one collision. overlap(sim) and normalVelocity(sim) describe the contact;
/// the normal velocity is negative while the partners approach.
CollisionMeasurement measureCollision(DPMBase& sim, const std::function<double(const DPMBase&)>& overlap,
                                      const std::function<double(const DPMBase&)>& normalVelocity,
                                      double dt = timeStep) {
    sim.setGravity(Vec3::Zero());
    sim.setTimeStep(dt);
    sim.initialize();
    CollisionMeasurement result;
    const double approach = normalVelocity(sim);
    double previousOverlap = overlap(sim);
    double previousTime = sim.time();
    double entry = std::numeric_limits<double>::quiet_NaN();
    // Linear interpolation of the zero crossing between two steps.
    auto crossing = [&](double currentOverlap) {
        return previousTime +
               (sim.time() - previousTime) * previousOverlap / (previousOverlap - currentOverlap);
    };
    const auto maxSteps = static_cast<int>(20.0 * contactTime / dt);
    for (int step = 0; step < maxSteps; ++step) {
        sim.timeStep();
        const double current = overlap(sim);
        if (std::isnan(entry) && current > 0.0 && previousOverlap <= 0.0) {
            entry = crossing(current);
        } else if (!std::isnan(entry) && current <= 0.0 && previousOverlap > 0.0) {
            result.duration = crossing(current) - entry;
            sim.timeStep(); // one more free-flight step: no force acts any more
            result.restitution = -normalVelocity(sim) / approach;
            return result;
        }
        previousOverlap = current;
        previousTime = sim.time();
    }
    ADD_FAILURE() << "the contact did not open within " << maxSteps << " steps";
    return result;
}

/// Two spheres on the x axis, closing at approachSpeed, with a gap of about 20 steps of flight.
CollisionMeasurement collideSpheres(const LinearViscoelasticFrictionLaw& law, double radius0, double density0,
                                    double radius1, double density1, double dt = timeStep) {
    DPMBase sim;
    const SpeciesIndex s = sim.species().add({"grain", density0, law});
    const double gap = 20.5 * approachSpeed * dt;
    sim.particles().add(Vec3(0, 0, 0), radius0, s, density0, Vec3(0.5 * approachSpeed, 0, 0));
    sim.particles().add(Vec3(radius0 + radius1 + gap, 0, 0), radius1, s, density1,
                        Vec3(-0.5 * approachSpeed, 0, 0));
    return measureCollision(
        sim,
        [](const DPMBase& d) {
            const auto& p = d.particles();
            return p.radius[0] + p.radius[1] - (p.position[0] - p.position[1]).norm();
        },
        [](const DPMBase& d) {
            const auto& p = d.particles();
            const Vec3 n = (p.position[0] - p.position[1]).normalized();
            return (p.velocity[0] - p.velocity[1]).dot(n);
        },
        dt);
}

/// A sphere falling (without gravity) onto a base wall at z = 0 at approachSpeed.
CollisionMeasurement collideWithWall(const LinearViscoelasticFrictionLaw& law, double radius, double density,
                                     double dt = timeStep) {
    DPMBase sim;
    const SpeciesIndex grain = sim.species().add({"grain", density, law});
    const SpeciesIndex wall = sim.species().add({"wall", 0.0, law});
    sim.species().setPairLaw(grain, wall, law);
    sim.walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
    const double gap = 20.5 * approachSpeed * dt;
    sim.particles().add(Vec3(0, 0, radius + gap), radius, grain, density, Vec3(0, 0, -approachSpeed));
    return measureCollision(
        sim,
        [](const DPMBase& d) {
            return d.particles().radius[0] - d.walls()[0].distance(d.particles().position[0]);
        },
        [](const DPMBase& d) { return d.particles().velocity[0].dot(-d.walls()[0].normal()); }, dt);
}

void report(const std::string& what, double measured, double expected) {
    std::printf("[ measured ] %s: %.6g (expected %.6g, error %.4f %%)\n", what.c_str(), measured, expected,
                100.0 * std::abs(measured / expected - 1.0));
}

/// Test names e10, e50, e80, e100.
std::string restitutionName(const ::testing::TestParamInfo<double>& param) {
    char name[16];
    std::snprintf(name, sizeof name, "e%d", static_cast<int>(std::lround(100.0 * param.param)));
    return name;
}

class CollisionTest : public ::testing::TestWithParam<double> {
protected:
    /// Restitution within 0.5 % of e, duration within 1 % of tc.
    void expectRequestedContact(const CollisionMeasurement& m, const std::string& label) const {
        const double e = GetParam();
        report(label + " restitution", m.restitution, e);
        report(label + " duration/tc", m.duration / contactTime, 1.0);
        EXPECT_NEAR(m.restitution, e, 0.005 * e);
        EXPECT_NEAR(m.duration, contactTime, 0.01 * contactTime);
    }
    std::string label(const char* what) const {
        return std::string(what) + " e=" + std::to_string(GetParam());
    }
};

} // namespace

TEST_P(CollisionTest, EqualSpheres) {
    // Two equal glass spheres (r = 1 mm): m_ij = m/2.
    const auto m = collideSpheres(frictionlessLaw(contactTime, GetParam()), 1e-3, 2500.0, 1e-3, 2500.0);
    expectRequestedContact(m, label("equal spheres"));
}

TEST_P(CollisionTest, UnequalRadii) {
    // r = 1 mm against r = 2 mm: mass ratio 8, m_ij = 8/9 m_small. The law scales with m_ij.
    const auto m = collideSpheres(frictionlessLaw(contactTime, GetParam()), 1e-3, 2500.0, 2e-3, 2500.0);
    expectRequestedContact(m, label("radii 1:2"));
}

TEST_P(CollisionTest, UnequalDensities) {
    // Same radius, densities 2500 and 10000 kg/m^3: mass ratio 4.
    const auto m = collideSpheres(frictionlessLaw(contactTime, GetParam()), 1e-3, 2500.0, 1e-3, 10000.0);
    expectRequestedContact(m, label("densities 1:4"));
}

TEST_P(CollisionTest, SphereOnWall) {
    // A wall contact uses the particle's own mass, m_ij = m_i.
    const auto m = collideWithWall(frictionlessLaw(contactTime, GetParam()), 1e-3, 2500.0);
    expectRequestedContact(m, label("sphere-wall"));
}

INSTANTIATE_TEST_SUITE_P(Collision, CollisionTest, ::testing::Values(0.1, 0.5, 0.8, 1.0), restitutionName);

TEST(Collision, PaperEquation5AsPrintedGivesALongerContact) {
    // The minus sign printed in Eq. 5 with the damping of Eq. 6: k/m = (pi^2 - ln^2 e)/tc^2,
    // gamma/m = -2 ln e / tc. A law with contact time tc'' = tc pi / sqrt(pi^2 - 2 ln^2 e) and
    // restitution e'' = exp(ln(e) tc''/tc) has exactly these coefficients. At e = 0.8 that is
    // tc'' = 1.00508 tc: the contact lasts 0.51 % longer than requested (the squared frequency is
    // 1.0102 times too small; the contact time goes with its square root).
    const double e = 0.8;
    const double logE = std::log(e);
    const double pi = std::numbers::pi;
    const double printedTc = contactTime * pi / std::sqrt(pi * pi - 2.0 * logE * logE);
    const double printedE = std::exp(logE * printedTc / contactTime);
    const auto printed = frictionlessLaw(printedTc, printedE);
    // The construction reproduces Eq. 5 (minus sign) and Eq. 6 to round-off.
    const double eq5 = LinearViscoelasticFrictionLaw::paperEquation5StiffnessPerMass(contactTime, e);
    const double eq6 = LinearViscoelasticFrictionLaw::dampingPerMassFor(contactTime, e);
    EXPECT_NEAR(printed.stiffnessPerMass(), eq5, 1e-12 * eq5);
    EXPECT_NEAR(printed.dampingPerMass(), eq6, 1e-12 * eq6);

    const auto m = collideSpheres(printed, 1e-3, 2500.0, 1e-3, 2500.0);
    report("Eq. 5 as printed, duration/tc", m.duration / contactTime, printedTc / contactTime);
    // The simulated duration matches tc'' within 0.1 %, i.e. it is longer than the requested tc by
    // 0.51 % (more than 0.4 %, far outside the 0.05 % the corrected law reaches at this dt).
    EXPECT_NEAR(m.duration, printedTc, 1e-3 * printedTc);
    EXPECT_GT(m.duration / contactTime, 1.004);

    // The corrected law (plus sign), run the same way, lasts tc within 0.05 %.
    const auto corrected = collideSpheres(frictionlessLaw(contactTime, e), 1e-3, 2500.0, 1e-3, 2500.0);
    report("corrected Eq. 5, duration/tc", corrected.duration / contactTime, 1.0);
    EXPECT_NEAR(corrected.duration, contactTime, 5e-4 * contactTime);
}

TEST(Collision, ConstantStiffnessModeScalesContactTimeWithMass) {
    // With k fixed by a reference mass m_ref and e = 1, a pair of reduced mass m_ij oscillates with
    // omega = sqrt(k / m_ij), so its contact lasts tc sqrt(m_ij / m_ref): 2 tc for m_ij = 4 m_ref
    // (within 1 %), and the collision stays elastic (restitution 1 within 0.5 %).
    const double radius = 1e-3, density = 2500.0;
    const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = contactTime;
    p.restitution = 1.0;
    p.slidingFriction = 0.0;
    p.stiffnessMode = StiffnessMode::ConstantStiffness;

    p.referenceMass = 0.5 * mass / 4.0; // two equal spheres: m_ij = m/2 = 4 m_ref
    const auto pair = collideSpheres(LinearViscoelasticFrictionLaw(p), radius, density, radius, density);
    report("constant stiffness, pair m_ij = 4 m_ref, duration/tc", pair.duration / contactTime, 2.0);
    EXPECT_NEAR(pair.duration, 2.0 * contactTime, 0.01 * 2.0 * contactTime);
    EXPECT_NEAR(pair.restitution, 1.0, 0.005);

    p.referenceMass = mass / 4.0; // a wall contact: m_ij = m = 4 m_ref
    const auto wall = collideWithWall(LinearViscoelasticFrictionLaw(p), radius, density);
    report("constant stiffness, wall m_i = 4 m_ref, duration/tc", wall.duration / contactTime, 2.0);
    EXPECT_NEAR(wall.duration, 2.0 * contactTime, 0.01 * 2.0 * contactTime);
    EXPECT_NEAR(wall.restitution, 1.0, 0.005);

    // The reference pair itself (m_ij = m_ref) lasts tc.
    p.referenceMass = 0.5 * mass;
    const auto reference = collideSpheres(LinearViscoelasticFrictionLaw(p), radius, density, radius, density);
    EXPECT_NEAR(reference.duration, contactTime, 0.01 * contactTime);
}

// ---- The extremes of restitution, at the time step each needs ----
//
// The scheme's restitution error is first order in dt: the dashpot force gamma v jumps from zero
// to its full value when a contact opens and closes, and the steps sample that jump; and the force
// of a step uses the half-step velocity. In absolute terms the error is about -(0.1 ... 0.4) dt/tc
// (a model of the scheme, and the measurements below), so it matters relative to a small e: at the
// default dt = tc/50, e = 0.01 comes out near 0.004 and e = 0.001 near 0. Small restitutions need
// dt of order 0.004 e tc for 1 %; e = 1 has no dashpot and is exact to round-off at any stable dt.

namespace {
void expectRestitution(const CollisionMeasurement& m, double e, double tolerance, const std::string& label) {
    report(label, m.restitution, e);
    EXPECT_NEAR(m.restitution, e, tolerance * e) << label;
}
} // namespace

TEST(Collision, ElasticAtTheDefaultTimeStep) {
    // e = 1, dt = tc/50: restitution 1 within 1 % (measured: 1 to 1e-5), sphere-sphere and sphere-wall.
    const auto law = frictionlessLaw(contactTime, 1.0);
    const double dt = contactTime / 50.0;
    expectRestitution(collideSpheres(law, 1e-3, 2500.0, 1e-3, 2500.0, dt), 1.0, 0.01, "e=1 spheres, tc/50");
    expectRestitution(collideWithWall(law, 1e-3, 2500.0, dt), 1.0, 0.01, "e=1 sphere-wall, tc/50");
}

TEST(Collision, NearlyCriticalDampingAtASmallStep) {
    // e = 0.01 at dt = tc/8000: within 1 % (model of the scheme: -0.46 %), sphere-sphere and wall.
    const auto law = frictionlessLaw(contactTime, 0.01);
    const double dt = contactTime / 8000.0;
    expectRestitution(collideSpheres(law, 1e-3, 2500.0, 1e-3, 2500.0, dt), 0.01, 0.01,
                      "e=0.01 spheres, tc/8000");
    expectRestitution(collideWithWall(law, 1e-3, 2500.0, dt), 0.01, 0.01, "e=0.01 sphere-wall, tc/8000");
}

TEST(Collision, VanishingRestitutionAtAVerySmallStep) {
    // e = 1e-3 (the limit e -> 0) at dt = tc/30000: within 1 % (model: -0.45 %).
    const auto law = frictionlessLaw(contactTime, 1e-3);
    const double dt = contactTime / 30000.0;
    expectRestitution(collideSpheres(law, 1e-3, 2500.0, 1e-3, 2500.0, dt), 1e-3, 0.01,
                      "e=1e-3 spheres, tc/30000");
    expectRestitution(collideWithWall(law, 1e-3, 2500.0, dt), 1e-3, 0.01, "e=1e-3 sphere-wall, tc/30000");
}

TEST(Collision, RestitutionErrorIsFirstOrderInTheTimeStep) {
    // e = 0.01: halving dt from tc/1000 to tc/2000 halves the error e_measured - e (ratio 2 within
    // 20 %), the signature of a first-order error; at the default tc/50 the error is large
    // (measured restitution below 0.8 e), which is why the tests above use smaller steps.
    const auto law = frictionlessLaw(contactTime, 0.01);
    const double coarse = collideSpheres(law, 1e-3, 2500.0, 1e-3, 2500.0, contactTime / 1000.0).restitution;
    const double fine = collideSpheres(law, 1e-3, 2500.0, 1e-3, 2500.0, contactTime / 2000.0).restitution;
    const double atDefault = collideSpheres(law, 1e-3, 2500.0, 1e-3, 2500.0, contactTime / 50.0).restitution;
    report("e=0.01 spheres, tc/1000", coarse, 0.01);
    report("e=0.01 spheres, tc/2000", fine, 0.01);
    report("e=0.01 spheres, tc/50", atDefault, 0.01);
    EXPECT_NEAR((coarse - 0.01) / (fine - 0.01), 2.0, 0.4);
    EXPECT_LT(atDefault, 0.8 * 0.01);
}
