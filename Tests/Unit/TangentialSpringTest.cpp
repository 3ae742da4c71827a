// The tangential spring xi of a frictional contact (paper Eq. 4 with the Coulomb limit):
//  - it persists from step to step and across rebuilds of the contact lists: a rebuild hands it on
//    bit for bit, so a run with extra rebuilds is identical to one without;
//  - it is zero once the contact opens, every bit of it (forgetSpring);
//  - it stays in the tangent plane of a contact whose normal turns;
//  - while the contact slides, the tangential force is exactly mu |f_n|.

#include "DPMBase.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numbers>
#include <utility>
#include <vector>

using namespace janssen;

namespace {

constexpr double contactTime = 1e-3; // tc [s]

LinearViscoelasticFrictionLaw frictionLaw(double mu, double e = 0.7) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = contactTime;
    p.restitution = e;
    p.slidingFriction = mu;
    return LinearViscoelasticFrictionLaw(p);
}

/// Two equal spheres meeting obliquely without gravity: normal closing speed 0.1 m/s, tangential
/// 0.05 m/s and some spin, so the contact sticks and slips.
void obliquePair(DPMBase& sim, double mu) {
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, frictionLaw(mu)});
    const double r = 1e-3;
    sim.particles().add(Vec3(0, 0, 0), r, s, 2500.0, Vec3(0.05, 0.025, 0.01), Vec3(0, 0, 30));
    sim.particles().add(Vec3(2 * r + 1e-6, 0, 0), r, s, 2500.0, Vec3(-0.05, -0.025, -0.01), Vec3(10, 0, 0));
    sim.setGravity(Vec3::Zero());
}

/// A spinning sphere hitting a base wall obliquely, without gravity.
void obliqueWallHit(DPMBase& sim, double mu) {
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, frictionLaw(mu)});
    const SpeciesIndex w = sim.species().add({"wall", 0.0, frictionLaw(mu)});
    sim.species().setPairLaw(s, w, frictionLaw(mu));
    sim.walls().emplace<InfiniteWall>("base", w, Vec3(0, 0, -1), Vec3(0, 0, 0));
    const double r = 1e-3;
    sim.particles().add(Vec3(0, 0, r + 1e-6), r, s, 2500.0, Vec3(0.03, 0.01, -0.1), Vec3(20, -10, 5));
    sim.setGravity(Vec3::Zero());
}

bool inPairList(const DPMBase& sim, std::uint32_t i, std::uint32_t j) {
    const PairList& list = sim.interactions().pairList();
    for (std::uint32_t e = list.rowStart[i]; e < list.rowStart[i + 1]; ++e) {
        if (list.partner[e] == j) {
            return true;
        }
    }
    return false;
}

bool sameState(const ParticleHandler& a, const ParticleHandler& b) {
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a.position[i] != b.position[i] || a.velocity[i] != b.velocity[i] ||
            a.angularVelocity[i] != b.angularVelocity[i]) {
            return false;
        }
    }
    return true;
}

/// Runs the scene twice, once plainly and once with a forced list rebuild before every step, and
/// checks spring and state after each step. spring(sim) reads the contact's spring, touching(sim)
/// says whether the partners overlap, inList(sim) whether the contact is still in the lists.
void checkPersistenceAndClearing(const std::function<void(DPMBase&)>& setup,
                                 const std::function<Vec3(const DPMBase&)>& spring,
                                 const std::function<bool(const DPMBase&)>& touching,
                                 const std::function<bool(const DPMBase&)>& inList) {
    DPMBase plain, rebuilt;
    setup(plain);
    setup(rebuilt);
    plain.initialize();
    rebuilt.initialize();
    int contactSteps = 0;
    bool checkedExplicitRebuild = false, checkedOpening = false;
    for (int step = 0; step < 3000 && !checkedOpening; ++step) {
        const bool wasTouching = touching(plain);
        if (wasTouching && contactSteps == 200) {
            // A rebuild in the middle of the contact hands on exactly the same spring vector.
            const Vec3 before = spring(rebuilt);
            ASSERT_GT(before.norm(), 0.0);
            const std::size_t count = rebuilt.interactions().rebuildCount();
            rebuilt.interactions().invalidate();
            ASSERT_TRUE(rebuilt.interactions().rebuildIfNeeded(rebuilt.particles(), rebuilt.walls()));
            ASSERT_EQ(rebuilt.interactions().rebuildCount(), count + 1);
            const Vec3 after = spring(rebuilt);
            EXPECT_EQ(after.x(), before.x());
            EXPECT_EQ(after.y(), before.y());
            EXPECT_EQ(after.z(), before.z());
            checkedExplicitRebuild = true;
        } else {
            rebuilt.interactions().invalidate(); // rebuilt at the next step
        }
        plain.timeStep();
        rebuilt.timeStep();
        // Rebuilding every step changes nothing: same spring, same trajectory, bit for bit.
        ASSERT_EQ(spring(plain), spring(rebuilt)) << "step " << step;
        ASSERT_TRUE(sameState(plain.particles(), rebuilt.particles())) << "step " << step;
        if (touching(plain)) {
            ++contactSteps;
            // A touching frictional contact with tangential motion carries a spring.
            EXPECT_GT(spring(plain).norm(), 0.0) << "step " << step;
        } else if (wasTouching) {
            // The contact has just opened; it is still in the lists, and its spring is zero.
            ASSERT_TRUE(inList(plain));
            EXPECT_TRUE(spring(plain).isZero(0.0)) << spring(plain).transpose();
            checkedOpening = true;
        }
    }
    EXPECT_TRUE(checkedExplicitRebuild);
    EXPECT_TRUE(checkedOpening) << "the contact did not open";
    // The contact lasted about tc = 500 steps of tc/500.
    EXPECT_GT(contactSteps, 400);
    std::printf(
        "[ measured ] contact lasted %d steps; %zu rebuilds in the forced run, %zu in the plain run\n",
        contactSteps, rebuilt.interactions().rebuildCount(), plain.interactions().rebuildCount());
}

} // namespace

TEST(TangentialSpring, PairSpringPersistsAcrossRebuildsAndClearsOnOpening) {
    // Exact (bitwise) equality of the spring and of the trajectories with and without rebuilds.
    auto setup = [](DPMBase& sim) {
        obliquePair(sim, 0.5);
        sim.setTimeStep(contactTime / 500.0);
    };
    checkPersistenceAndClearing(
        setup, [](const DPMBase& sim) { return sim.interactions().pairSpring(0, 1); },
        [](const DPMBase& sim) {
            const auto& p = sim.particles();
            return (p.position[0] - p.position[1]).norm() < p.radius[0] + p.radius[1];
        },
        [](const DPMBase& sim) { return inPairList(sim, 0, 1); });
}

TEST(TangentialSpring, AnOpenContactsSpringEndsAsPositiveZeroInEveryBit) {
    // forgetSpring writes only to springs that are not zero already, to keep their cache lines
    // clean; a -0 component counts as set, so the bits are those of setZero() in every case.
    auto bits = [](const Vec3& v) {
        return std::bit_cast<std::uint64_t>(v.x()) | std::bit_cast<std::uint64_t>(v.y()) |
               std::bit_cast<std::uint64_t>(v.z());
    };
    for (const Vec3& stored : {Vec3(0.0, 0.0, 0.0), Vec3(-0.0, 0.0, 0.0), Vec3(0.0, 0.0, -0.0),
                               Vec3(1e-300, 0.0, 0.0), Vec3(2e-5, -3e-6, 4e-7)}) {
        Vec3 spring = stored;
        forgetSpring(spring);
        EXPECT_EQ(bits(spring), 0u) << "stored " << stored.transpose();
    }
}

TEST(TangentialSpring, WallSpringPersistsAcrossRebuildsAndClearsOnOpening) {
    // The same for a particle-wall contact (InteractionHandler::wallSpring).
    auto setup = [](DPMBase& sim) {
        obliqueWallHit(sim, 0.5);
        sim.setTimeStep(contactTime / 500.0);
    };
    checkPersistenceAndClearing(
        setup, [](const DPMBase& sim) { return sim.interactions().wallSpring(0, 0); },
        [](const DPMBase& sim) {
            return sim.walls()[0].distance(sim.particles().position[0]) < sim.particles().radius[0];
        },
        // The wall lists hold every particle within radius + skin at the last build, and a particle
        // that touched the wall one step ago cannot have left them (tested in NeighbourSearchTest).
        [](const DPMBase& sim) {
            return sim.walls()[0].distance(sim.particles().position[0]) <
                   sim.particles().radius[0] + 0.5 * sim.interactions().skin();
        });
}

TEST(TangentialSpring, StaysInTheTangentPlaneOfARotatingContact) {
    // A small sphere (r = 1 mm) released 10 degrees off the top of a heavy sphere (r = 2 mm, 1000
    // times denser) that rests on a base: it rolls and slides over it, the contact normal turning
    // by tens of degrees before the small sphere flies off. At every step |xi . n| < 1e-12 |xi|,
    // and the spring is zero once the contact opens.
    DPMBase sim;
    const auto law = frictionLaw(0.5);
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, law});
    const SpeciesIndex w = sim.species().add({"wall", 0.0, law});
    sim.species().setPairLaw(s, w, law);
    sim.walls().emplace<InfiniteWall>("base", w, Vec3(0, 0, -1), Vec3(0, 0, 0));
    const double rBig = 2e-3, rSmall = 1e-3;
    const double sag = 9.81 / law.stiffnessPerMass(); // static overlap m g / k for k = m stiffnessPerMass
    const Vec3 big(0, 0, rBig - sag);
    const double phi = 10.0 * std::numbers::pi / 180.0;
    const Vec3 n0(std::sin(phi), 0.0, std::cos(phi));
    sim.particles().add(big, rBig, s, 2.5e6);
    sim.particles().add(big + (rBig + rSmall - sag) * n0, rSmall, s, 2500.0);
    sim.initialize();

    const auto& p = sim.particles();
    double maxTilt = 0.0, maxOffPlane = 0.0;
    int contactSteps = 0;
    bool opened = false;
    for (int step = 0; step < 20000 && !opened; ++step) {
        sim.timeStep();
        const Vec3 separation = p.position[1] - p.position[0];
        const Vec3 n = separation.normalized();
        const Vec3 xi = sim.interactions().pairSpring(0, 1);
        if (separation.norm() < rBig + rSmall) {
            ++contactSteps;
            ASSERT_GT(xi.norm(), 0.0) << "step " << step;
            maxOffPlane = std::max(maxOffPlane, std::abs(xi.dot(n)) / xi.norm());
            maxTilt = std::max(maxTilt, std::acos(std::clamp(n.dot(n0), -1.0, 1.0)));
        } else if (contactSteps > 0) {
            ASSERT_TRUE(inPairList(sim, 0, 1));
            EXPECT_TRUE(xi.isZero(0.0));
            opened = true;
        }
    }
    std::printf(
        "[ measured ] rotating contact: normal turned by %.1f deg over %d steps; max |xi.n|/|xi| = %.2e "
        "(tolerance 1e-12)\n",
        maxTilt * 180.0 / std::numbers::pi, contactSteps, maxOffPlane);
    EXPECT_TRUE(opened) << "the small sphere never left the big one";
    EXPECT_GT(maxTilt, 20.0 * std::numbers::pi / 180.0);
    EXPECT_LT(maxOffPlane, 1e-12);
}

TEST(TangentialSpring, SlidingSphereFeelsExactlyTheCoulombForce) {
    // A sphere launched at v0 = 0.5 m/s without spin along a base (mu = 0.3, gravity on) slides until
    // t_roll = 2 v0 / (7 mu g), then rolls at 5/7 v0. While it slides, |f_t| = mu |f_n| within 1e-9
    // relative (f = the force the base feels, reversed). The slip ends at t_roll within 1 %, and
    // afterwards it rolls at 5/7 v0 within 1 %.
    DPMBase sim;
    const double mu = 0.3, v0 = 0.5, g = 9.81, r = 1e-3;
    const auto law = frictionLaw(mu);
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, law});
    const SpeciesIndex w = sim.species().add({"wall", 0.0, law});
    sim.species().setPairLaw(s, w, law);
    sim.walls().emplace<InfiniteWall>("base", w, Vec3(0, 0, -1), Vec3(0, 0, 0));
    sim.particles().add(Vec3(0, 0, r - g / law.stiffnessPerMass()), r, s, 2500.0, Vec3(v0, 0, 0));
    sim.setGravity(Vec3(0, 0, -g));
    sim.initialize(); // dt = tc/50
    const auto& p = sim.particles();
    const double rollTime = 2.0 * v0 / (7.0 * mu * g);
    double maxDeviation = 0.0, slipEnd = -1.0;
    int slidingSteps = 0;
    while (sim.time() < 2.0 * rollTime) {
        sim.timeStep();
        if (sim.time() > 5.0 * contactTime && sim.time() < 0.8 * rollTime) {
            const Vec3 f = -sim.walls()[0].force();
            const double normal = f.z();
            const double tangential = Vec3(f.x(), f.y(), 0.0).norm();
            maxDeviation = std::max(maxDeviation, std::abs(tangential / (mu * std::abs(normal)) - 1.0));
            ++slidingSteps;
        }
        // Slip velocity of the contact point, v_x - r omega_y.
        if (slipEnd < 0.0 && p.velocity[0].x() - r * p.angularVelocity[0].y() < 1e-4 * v0) {
            slipEnd = sim.time();
        }
    }
    const double rollingSpeed = p.velocity[0].x();
    const Vec3 f = -sim.walls()[0].force();
    std::printf(
        "[ measured ] sliding: max ||f_t|/(mu |f_n|) - 1| = %.2e over %d steps (tolerance 1e-9); slip "
        "ends at %.5f t_roll; rolling speed %.5f v0 (expected 5/7 = %.5f)\n",
        maxDeviation, slidingSteps, slipEnd / rollTime, rollingSpeed / v0, 5.0 / 7.0);
    EXPECT_GT(slidingSteps, 100);
    EXPECT_LT(maxDeviation, 1e-9);
    EXPECT_NEAR(slipEnd, rollTime, 0.01 * rollTime);
    EXPECT_NEAR(rollingSpeed, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
    // Rolling: the contact point is at rest and the friction has (nearly) vanished.
    EXPECT_LT(std::abs(p.velocity[0].x() - r * p.angularVelocity[0].y()), 1e-3 * v0);
    EXPECT_LT(Vec3(f.x(), f.y(), 0.0).norm(), 0.01 * mu * f.z());
}

TEST(TangentialSpring, SlidingPairFeelsExactlyTheCoulombForce) {
    // Two spheres meeting with a tangential relative speed of 0.1 m/s and a normal one of 0.05 m/s,
    // mu = 0.1: sticking would need 0.1 < 3.5 mu 0.05, and friction slows the slip by at most
    // 3.5 mu 0.1 = 0.035 m/s over the contact, so they slide throughout: |f_t| = mu |f_n| within 1e-9
    // relative at every step where |f_n| exceeds 1 % of its peak (f = the force on particle 0, no gravity).
    DPMBase sim;
    const double mu = 0.1, r = 1e-3;
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, frictionLaw(mu)});
    sim.particles().add(Vec3(0, 0, 0), r, s, 2500.0, Vec3(0.025, 0.05, 0));
    sim.particles().add(Vec3(2 * r + 1e-7, 0, 0), r, s, 2500.0, Vec3(-0.025, -0.05, 0));
    sim.setGravity(Vec3::Zero());
    sim.setTimeStep(contactTime / 200.0);
    sim.initialize();
    const auto& p = sim.particles();
    std::vector<std::pair<double, double>> forces; // (f_n, |f_t|) at contact steps
    bool touched = false;
    for (int step = 0; step < 2000; ++step) {
        sim.timeStep();
        const Vec3 separation = p.position[0] - p.position[1];
        if (separation.norm() >= 2 * r) {
            if (touched) {
                break;
            }
            continue;
        }
        touched = true;
        const Vec3 n = separation.normalized();
        const double normal = p.force[0].dot(n);
        forces.emplace_back(normal, (p.force[0] - normal * n).norm());
    }
    double peak = 0.0;
    for (const auto& [normal, tangential] : forces) {
        peak = std::max(peak, std::abs(normal));
    }
    double maxDeviation = 0.0;
    int counted = 0;
    for (const auto& [normal, tangential] : forces) {
        if (std::abs(normal) > 0.01 * peak) {
            maxDeviation = std::max(maxDeviation, std::abs(tangential / (mu * std::abs(normal)) - 1.0));
            ++counted;
        }
    }
    std::printf("[ measured ] sliding pair: max ||f_t|/(mu |f_n|) - 1| = %.2e over %d of %zu contact steps "
                "(tolerance 1e-9)\n",
                maxDeviation, counted, forces.size());
    EXPECT_GT(counted, 150);
    EXPECT_LT(maxDeviation, 1e-9);
}
