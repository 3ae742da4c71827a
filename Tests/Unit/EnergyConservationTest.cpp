// Conservation laws of the integrator and the contact forces.
//  - An elastic (e = 1), frictionless gas in a closed box conserves kinetic plus elastic energy:
//    velocity Verlet is symplectic, so the energy error stays bounded (no drift).
//  - A free cluster (no walls, no gravity) with friction and damping conserves total momentum and
//    total angular momentum (orbital plus spin) to round-off: the pair forces are equal and
//    opposite, act at a common contact point, and velocity Verlet conserves both sums exactly.

#include "DPMBase.h"
#include "LawTestSupport.h"
#include "Particles/RandomInsertion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace janssen;

namespace {

Vec3 angularMomentum(const ParticleHandler& p) {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
        sum += p.mass[i] * p.position[i].cross(p.velocity[i]) + p.angularVelocity[i] / p.inverseInertia[i];
    }
    return sum;
}

/// The scale of the angular-momentum sum: sum of |r x m v| + |I omega|.
double angularMomentumScale(const ParticleHandler& p) {
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        sum += p.mass[i] * p.position[i].cross(p.velocity[i]).norm() +
               p.angularVelocity[i].norm() / p.inverseInertia[i];
    }
    return sum;
}

double momentumScale(const ParticleHandler& p) {
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        sum += p.mass[i] * p.velocity[i].norm();
    }
    return sum;
}

} // namespace

TEST(EnergyConservation, ElasticFrictionlessGasInAClosedBox) {
    // 250 spheres (d = 4 mm +- 10 %, volume fraction 0.13) with random velocities up to 0.5 m/s in a
    // 4 cm box of six walls, e = 1, mu = 0, no gravity, dt = tc/50, 10^4 steps: kinetic + elastic
    // energy stays within 0.1 % of its initial value.
    const double tc = 1e-3, box = 0.04;
    DPMBase sim;
    const auto law = makeLaw(tc, 1.0, 0.0);
    const SpeciesIndex grain = sim.species().add({"grain", 2500.0, law});
    const SpeciesIndex wall = sim.species().add({"wall", 0.0, law});
    sim.species().setPairLaw(grain, wall, law);
    sim.walls().emplace<InfiniteWall>("bottom", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
    sim.walls().emplace<InfiniteWall>("top", wall, Vec3(0, 0, 1), Vec3(0, 0, box));
    sim.walls().emplace<InfiniteWall>("left", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    sim.walls().emplace<InfiniteWall>("right", wall, Vec3(1, 0, 0), Vec3(box, 0, 0));
    sim.walls().emplace<InfiniteWall>("front", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
    sim.walls().emplace<InfiniteWall>("back", wall, Vec3(0, 1, 0), Vec3(0, box, 0));
    RandomInsertionSettings insertion;
    insertion.count = 250;
    insertion.meanDiameter = 4e-3;
    insertion.polydispersity = 0.1;
    insertion.species = grain;
    insertRandomSpheres(sim.particles(), {Vec3(0, 0, 0), Vec3(box, box, box)}, insertion, sim.random());
    for (auto& v : sim.particles().velocity) {
        v = Vec3(sim.random().uniform(-0.5, 0.5), sim.random().uniform(-0.5, 0.5),
                 sim.random().uniform(-0.5, 0.5));
    }
    sim.setGravity(Vec3::Zero());
    sim.initialize();
    ASSERT_NEAR(sim.timeStepSize(), tc / 50.0, 1e-12 * tc);

    const double initial = sim.totalEnergy();
    ASSERT_GT(initial, 0.0);
    double maxError = 0.0, maxElasticShare = 0.0;
    std::size_t particleContactSamples = 0, wallContactSamples = 0;
    for (int step = 1; step <= 10000; ++step) {
        sim.timeStep();
        const ContactStatistics stats = sim.contactStatistics();
        const double energy = sim.particles().kineticEnergy() + stats.elasticEnergy;
        maxError = std::max(maxError, std::abs(energy / initial - 1.0));
        maxElasticShare = std::max(maxElasticShare, stats.elasticEnergy / initial);
        particleContactSamples += stats.particleContacts;
        wallContactSamples += stats.wallContacts;
    }
    // totalEnergy (which adds the zero potential energy here) agrees with the sum above.
    EXPECT_NEAR(sim.totalEnergy(), sim.particles().kineticEnergy() + sim.contactStatistics().elasticEnergy,
                1e-12 * initial);
    std::printf(
        "[ measured ] elastic gas: max |E/E0 - 1| = %.3e over 10^4 steps (tolerance 1e-3); max elastic "
        "share %.3e; contact-steps: %zu pair, %zu wall\n",
        maxError, maxElasticShare, particleContactSamples, wallContactSamples);
    EXPECT_LT(maxError, 1e-3);
    // The test means something only if many collisions happened, with both partners and walls, and
    // a measurable share of the energy was stored in springs at times.
    EXPECT_GT(particleContactSamples, 10000u);
    EXPECT_GT(wallContactSamples, 1000u);
    EXPECT_GT(maxElasticShare, 1e-3);
}

TEST(EnergyConservation, FreeClusterConservesMomentumAndAngularMomentum) {
    // 60 frictional (mu = 0.5), inelastic (e = 0.7) spheres of d = 3 mm +- 30 %, packed in a 1.6 cm
    // cube around the origin and thrown together with random velocities and spins; no walls, no
    // gravity; 5000 steps. Total momentum and total angular momentum about the origin change by less
    // than 1e-12 of sum |m v| and of sum (|r x m v| + |I omega|) respectively.
    const double tc = 1e-3, half = 0.008;
    DPMBase sim;
    const SpeciesIndex grain = sim.species().add({"grain", 2500.0, makeLaw(tc, 0.7, 0.5)});
    RandomInsertionSettings insertion;
    insertion.count = 60;
    insertion.meanDiameter = 3e-3;
    insertion.polydispersity = 0.3;
    insertion.species = grain;
    insertRandomSpheres(sim.particles(), {Vec3::Constant(-half), Vec3::Constant(half)}, insertion,
                        sim.random());
    auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        // Inward (so they collide) plus random, with random spins of up to 100 rad/s.
        p.velocity[i] =
            -30.0 * p.position[i] + Vec3(sim.random().uniform(-0.1, 0.1), sim.random().uniform(-0.1, 0.1),
                                         sim.random().uniform(-0.1, 0.1));
        p.angularVelocity[i] = Vec3(sim.random().uniform(-100, 100), sim.random().uniform(-100, 100),
                                    sim.random().uniform(-100, 100));
    }
    sim.setGravity(Vec3::Zero());
    sim.initialize();

    const Vec3 momentum0 = p.totalMomentum();
    const Vec3 angular0 = angularMomentum(p);
    const double momentumTolerance = 1e-12 * momentumScale(p);
    const double angularTolerance = 1e-12 * angularMomentumScale(p);
    const double rotational0 = p.rotationalKineticEnergy();
    double maxMomentumError = 0.0, maxAngularError = 0.0;
    std::size_t contactSamples = 0;
    for (int step = 1; step <= 5000; ++step) {
        sim.timeStep();
        maxMomentumError = std::max(maxMomentumError, (p.totalMomentum() - momentum0).norm());
        maxAngularError = std::max(maxAngularError, (angularMomentum(p) - angular0).norm());
        if (step % 10 == 0) {
            contactSamples += sim.contactStatistics().particleContacts;
        }
    }
    std::printf(
        "[ measured ] free cluster: max |dP| / sum|m v| = %.3e, max |dL| / sum(|r x m v| + |I w|) = %.3e "
        "(tolerance 1e-12); contacts sampled %zu\n",
        maxMomentumError / (momentumTolerance * 1e12), maxAngularError / (angularTolerance * 1e12),
        contactSamples);
    EXPECT_LT(maxMomentumError, momentumTolerance);
    EXPECT_LT(maxAngularError, angularTolerance);
    // Collisions did happen, and friction exchanged spin and orbital angular momentum.
    EXPECT_GT(contactSamples, 1000u);
    EXPECT_GT(std::abs(p.rotationalKineticEnergy() / rotational0 - 1.0), 0.1);
}
