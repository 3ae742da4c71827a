// The vector contact kernel (Interactions/ContactBlocks.h) gives bit for bit the forces, torques and
// springs of the scalar kernels (Interactions/ContactKernels.h) on random contacts: sticking and
// sliding, fresh and stored springs, springs out of the tangent plane, two species, both stiffness
// modes, with and without friction. Bitwise, because the serial and parallel force loops use one
// kernel each and the thread-independence guarantee is bitwise.

#include "Interactions/ContactBlocks.h"
#include "Interactions/ContactKernels.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace janssen;

namespace {

bool sameBits(const Vec3& a, const Vec3& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

/// Two species (grain, wall), a grain-grain law in constant-contact-time mode and a grain-wall
/// law with another friction; `stiffnessMode` switches the grain-grain law to constant stiffness.
SpeciesHandler makeSpecies(double grainFriction, double wallFriction, bool constantStiffness) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = 1e-4;
    p.restitution = 0.8;
    p.slidingFriction = grainFriction;
    if (constantStiffness) {
        p.stiffnessMode = StiffnessMode::ConstantStiffness;
        p.referenceMass = 1.3e-4;
    }
    SpeciesHandler species;
    const auto grain = species.add({"grain", 2500.0, LinearViscoelasticFrictionLaw(p)});
    p.slidingFriction = wallFriction;
    p.stiffnessMode = StiffnessMode::ConstantContactTime;
    const auto wall = species.add({"wall", 0.0, LinearViscoelasticFrictionLaw(p)});
    species.setPairLaw(grain, wall, LinearViscoelasticFrictionLaw(p));
    return species;
}

/// Random particles in overlapping pairs (2k, 2k+1), with random velocities, spins and springs of
/// up to a few overlaps (some zero, some far out of the tangent plane, so some contacts slide).
/// With mixedSpecies, every third partner is of the second species, so blocks hold two laws.
ParticleHandler makePairs(std::mt19937_64& random, std::size_t pairs, bool mixedSpecies,
                          std::vector<Vec3>& springs) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto vec = [&](double scale) -> Vec3 { return Vec3(unit(random), unit(random), unit(random)) * scale; };
    ParticleHandler particles;
    for (std::size_t k = 0; k < pairs; ++k) {
        const double ri = 2.5e-3 * (1.0 + 0.05 * unit(random));
        const double rj = 2.5e-3 * (1.0 + 0.05 * unit(random));
        const Vec3 direction = vec(1.0).normalized();
        const double overlap = 1e-5 * (1.0 + unit(random));
        const Vec3 xi = vec(0.01);
        particles.add(xi, ri, 0, 2500.0, vec(0.1), vec(50.0));
        const SpeciesIndex partner = mixedSpecies && k % 3 == 0 ? 1 : 0; // a block of mixed laws
        particles.add(xi - (ri + rj - overlap) * direction, rj, partner, 2500.0, vec(0.1), vec(50.0));
        const int kind = static_cast<int>(k % 4);
        const Vec3 spring = vec(kind == 3 ? 1e-4 : 1e-6);
        springs.push_back(kind == 0 ? Vec3::Zero() : spring);
    }
    return particles;
}

} // namespace

TEST(ContactBlocks, PairBlockMatchesTheScalarKernelBitForBit) {
    for (const bool mixedSpecies : {false, true}) {
        for (const bool constantStiffness : {false, true}) {
            for (const bool friction : {true, false}) {
                std::mt19937_64 random(constantStiffness ? 7 : 5);
                const SpeciesHandler species =
                    makeSpecies(friction ? 0.5 : 0.0, friction ? 0.3 : 0.0, constantStiffness);
                std::vector<Vec3> springs;
                const std::size_t pairs = 150; // more than two blocks, the last one partly filled
                ParticleHandler particles = makePairs(random, pairs, mixedSpecies, springs);
                const double dt = 2e-6;
                std::vector<Vec3> blockSprings = springs;
                std::vector<PairContactBlock> blocks(1);
                PairContactBlock& block = blocks.front();
                const ParticleSide side = particleSide(particles, 0, particles.size());
                std::size_t sliding = 0;
                for (std::size_t start = 0; start < pairs; start += PairContactBlock::capacity) {
                    block.count = 0;
                    for (std::size_t k = start; k < pairs && !block.full(); ++k) {
                        const auto i = static_cast<std::uint32_t>(2 * k);
                        const Vec3 separation = particles.position[i] - particles.position[i + 1];
                        const auto e = static_cast<std::uint32_t>(k);
                        const double reducedMass =
                            1.0 / (particles.inverseMass[i] + particles.inverseMass[i + 1]);
                        if (friction) {
                            appendPair<true>(block, side, species, nullptr, RowParticle(side, i), i + 1, e,
                                             separation, reducedMass, blockSprings[k]);
                        } else {
                            appendPair<false>(block, side, species, nullptr, RowParticle(side, i), i + 1, e,
                                              separation, reducedMass, blockSprings[k]);
                        }
                    }
                    evaluatePairBlock(block, nullptr, friction, dt);
                    for (std::size_t slot = 0; slot < block.count; ++slot) {
                        const std::size_t k = block.entry[slot];
                        const auto i = static_cast<std::uint32_t>(2 * k);
                        Vec3 spring = springs[k];
                        const ContactForce expected =
                            friction ? pairContactForce<true>(particles, i, i + 1, spring, species, dt)
                                     : pairContactForce<false>(particles, i, i + 1, spring, species, dt);
                        ASSERT_TRUE(expected.touching);
                        const Vec3 force(block.forceX[slot], block.forceY[slot], block.forceZ[slot]);
                        EXPECT_TRUE(sameBits(force, expected.force))
                            << "pair " << k << ": " << force.transpose() << " vs "
                            << expected.force.transpose();
                        if (friction) {
                            const Vec3 torqueI(block.torqueIX[slot], block.torqueIY[slot],
                                               block.torqueIZ[slot]);
                            const Vec3 torqueJ(block.torqueJX[slot], block.torqueJY[slot],
                                               block.torqueJZ[slot]);
                            const Vec3 advanced(block.springX[slot], block.springY[slot],
                                                block.springZ[slot]);
                            EXPECT_TRUE(sameBits(torqueI, expected.torqueOnFirst)) << "pair " << k;
                            EXPECT_TRUE(sameBits(torqueJ, expected.torqueOnSecond)) << "pair " << k;
                            EXPECT_TRUE(sameBits(advanced, spring)) << "pair " << k;
                            const double normalForce = expected.force.dot(expected.normal);
                            const Vec3 tangential = expected.force - normalForce * expected.normal;
                            sliding += tangential.norm() >= 0.5 * std::abs(normalForce) * (1 - 1e-12) ? 1 : 0;
                        }
                    }
                }
                if (friction) {
                    // Both branches of the Coulomb limit must have been taken.
                    EXPECT_GT(sliding, 10u);
                    EXPECT_LT(sliding, pairs - 10);
                }
            }
        }
    }
}

// With friction, every fourth particle is of the second species, so the blocks hold two laws.
TEST(ContactBlocks, WallBlockMatchesTheScalarKernelBitForBit) {
    for (const bool friction : {true, false}) {
        std::mt19937_64 random(11);
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        const SpeciesHandler species = makeSpecies(friction ? 0.5 : 0.0, friction ? 0.3 : 0.0, false);
        InfiniteWall wall("tilted", 1, Vec3(0.3, -0.2, -1.0).normalized(), Vec3(0.001, 0.002, 0.0));
        wall.setState(wall.origin(), Vec3(0.05, -0.01, 0.02));
        ParticleHandler particles;
        std::vector<Vec3> springs;
        const std::size_t contacts = 100;
        for (std::size_t k = 0; k < contacts; ++k) {
            const double r = 2.5e-3 * (1.0 + 0.05 * unit(random));
            const Vec3 along(unit(random), unit(random), unit(random));
            const Vec3 inPlane = 0.01 * (along - along.dot(wall.normal()) * wall.normal());
            const double overlap = 1e-5 * (1.0 + unit(random));
            const Vec3 x = wall.origin() + inPlane - (r - overlap) * wall.normal();
            particles.add(x, r, friction && k % 4 == 0 ? 1 : 0, 2500.0,
                          0.1 * Vec3(unit(random), unit(random), unit(random)),
                          50.0 * Vec3(unit(random), unit(random), unit(random)));
            const Vec3 spring = Vec3(unit(random), unit(random), unit(random)) * (k % 3 == 2 ? 1e-4 : 1e-6);
            springs.push_back(k % 3 == 0 ? Vec3::Zero() : spring);
        }
        std::vector<WallContactBlock> blocks(1);
        WallContactBlock& block = blocks.front();
        const ParticleSide side = particleSide(particles, 0, particles.size());
        for (std::size_t start = 0; start < contacts; start += WallContactBlock::capacity) {
            block.count = 0;
            for (std::size_t k = start; k < contacts && !block.full(); ++k) {
                const auto i = static_cast<std::uint32_t>(k);
                const double overlap = particles.radius[i] - wall.distance(particles.position[i]);
                if (friction) {
                    appendWallContact<true>(block, side, species, wall, nullptr, i, i, overlap, springs[k]);
                } else {
                    appendWallContact<false>(block, side, species, wall, nullptr, i, i, overlap, springs[k]);
                }
            }
            evaluateWallBlock(block, wall, nullptr, friction, 2e-6);
            for (std::size_t slot = 0; slot < block.count; ++slot) {
                const std::uint32_t i = block.particle[slot];
                Vec3 spring = springs[i];
                const ContactForce expected =
                    friction ? wallContactForce<true>(particles, i, wall, spring, species, 2e-6)
                             : wallContactForce<false>(particles, i, wall, spring, species, 2e-6);
                ASSERT_TRUE(expected.touching);
                const Vec3 force(block.forceX[slot], block.forceY[slot], block.forceZ[slot]);
                EXPECT_TRUE(sameBits(force, expected.force)) << "contact " << i;
                const Vec3 contactPoint = particles.position[i] - expected.armOfFirst * expected.normal;
                const Vec3 wallTorque(block.wallTorqueX[slot], block.wallTorqueY[slot],
                                      block.wallTorqueZ[slot]);
                EXPECT_TRUE(sameBits(wallTorque, (contactPoint - wall.origin()).cross(expected.force)))
                    << "contact " << i;
                if (friction) {
                    const Vec3 torque(block.torqueX[slot], block.torqueY[slot], block.torqueZ[slot]);
                    const Vec3 advanced(block.springX[slot], block.springY[slot], block.springZ[slot]);
                    EXPECT_TRUE(sameBits(torque, expected.torqueOnFirst)) << "contact " << i;
                    EXPECT_TRUE(sameBits(advanced, spring)) << "contact " << i;
                }
            }
        }
    }
}
