// The fused passes of the time loop (Kernel/Integration/VelocityVerlet.h) must give the bits of
// the passes they replace: kickDriftAndStartForcesParticleRange is kickAndDriftParticleRange
// followed by setting the range's force to m g and its torque to zero (the force loops then skip
// that pass, as the result's forcesStarted tells them).

#include "Integration/VelocityVerlet.h"
#include "Math/RandomGenerator.h"
#include "SameBits.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

using namespace janssen;

namespace {

/// Particles with random positions, velocities, spins, forces and torques (radii 2-3 mm).
ParticleHandler randomParticles(std::size_t count) {
    RandomGenerator random(7);
    auto randomVector = [&](double scale) {
        return Vec3(random.uniform(-scale, scale), random.uniform(-scale, scale),
                    random.uniform(-scale, scale));
    };
    ParticleHandler particles;
    for (std::size_t i = 0; i < count; ++i) {
        particles.add(randomVector(0.01), random.uniform(2e-3, 3e-3), 0, 2500.0, randomVector(0.5),
                      randomVector(10.0));
        particles.force[i] = randomVector(1e-3);
        particles.torque[i] = randomVector(1e-6);
    }
    return particles;
}

} // namespace

TEST(VelocityVerlet, MoveThatStartsTheForcesGivesTheBitsOfTheMoveAndThenMG) {
    const Vec3 gravity(0.0, 0.0, -9.81);
    const double halfTimeStep = 1e-6;
    const double timeStep = 2e-6;
    const std::size_t begin = 3;
    const std::size_t end = 61; // not a multiple of the vector width: the remainder loop too
    for (const bool rotation : {false, true}) {
        for (const bool measure : {false, true}) {
            ParticleHandler plain = randomParticles(64);
            ParticleHandler fused = plain;
            const GappedArray<Vec3> reference = plain.position; // some positions to measure from
            const GappedArray<Vec3>* from = measure ? &reference : nullptr;
            const DisplacementCheck plainMoved =
                kickAndDriftParticleRange(plain, halfTimeStep, timeStep, rotation, begin, end, from);
            for (std::size_t i = begin; i < end; ++i) {
                plain.force[i] = plain.mass[i] * gravity;
                plain.torque[i].setZero();
            }
            const DisplacementCheck fusedMoved = kickDriftAndStartForcesParticleRange(
                fused, halfTimeStep, timeStep, rotation, gravity, begin, end, from);

            EXPECT_TRUE(sameBits(plain.position, fused.position)) << "rotation " << rotation;
            EXPECT_TRUE(sameBits(plain.velocity, fused.velocity));
            EXPECT_TRUE(sameBits(plain.angularVelocity, fused.angularVelocity));
            EXPECT_TRUE(sameBits(plain.force, fused.force)); // m g in the range, untouched outside
            EXPECT_TRUE(sameBits(plain.torque, fused.torque));
            EXPECT_EQ(plainMoved.maxSquared, fusedMoved.maxSquared);
            EXPECT_EQ(plainMoved.maxSpeedSquared, fusedMoved.maxSpeedSquared);
            EXPECT_EQ(plainMoved.nonFinite, fusedMoved.nonFinite);
            EXPECT_TRUE(fusedMoved.forcesStarted); // what lets the force loop skip its m g pass
            EXPECT_FALSE(plainMoved.forcesStarted);
            // The kick used the old forces: the velocities changed by them, not by m g.
            ParticleHandler kickedByGravity = randomParticles(64);
            for (std::size_t i = begin; i < end; ++i) {
                kickedByGravity.force[i] = kickedByGravity.mass[i] * gravity;
            }
            kickAndDriftParticleRange(kickedByGravity, halfTimeStep, timeStep, rotation, begin, end, from);
            EXPECT_FALSE(sameBits(kickedByGravity.velocity, fused.velocity));
        }
    }
}

TEST(VelocityVerlet, MoveThatStartsTheForcesReportsANonFinitePosition) {
    ParticleHandler particles = randomParticles(8);
    particles.velocity[5] = Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
    const DisplacementCheck moved =
        kickDriftAndStartForcesParticleRange(particles, 1e-6, 2e-6, true, Vec3(0, 0, -9.81), 0, 8);
    EXPECT_TRUE(moved.nonFinite);
}
