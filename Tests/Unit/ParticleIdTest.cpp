// Particle ids: given in order at add(), carried along when the particles are renumbered, and
// restored only as a set of distinct ids.

#include "Particles/ParticleHandler.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace janssen;

namespace {
ParticleHandler threeParticles() {
    ParticleHandler particles;
    for (int k = 0; k < 3; ++k) {
        particles.add(Vec3(0.01 * k, 0, 0), 0.001 * (k + 1), 0, 2500.0);
    }
    return particles;
}
} // namespace

TEST(ParticleId, AddGivesConsecutiveIdsAndPermuteCarriesThem) {
    ParticleHandler particles = threeParticles();
    EXPECT_EQ(particles.id, (std::vector<ParticleId>{0, 1, 2}));
    EXPECT_EQ(particles.nextId(), 3u);
    particles.permute({2, 0, 1});
    EXPECT_EQ(particles.id, (std::vector<ParticleId>{2, 0, 1}));
    EXPECT_EQ(particles.radius[0], 0.003); // the particle with id 2 is now at index 0
    particles.clear();
    EXPECT_EQ(particles.nextId(), 0u);
}

TEST(ParticleId, RestoredIdsMustBeDistinctAndOnePerParticle) {
    ParticleHandler particles = threeParticles();
    particles.restoreIds({7, 40, 3});
    EXPECT_EQ(particles.nextId(), 41u);
    EXPECT_EQ(particles.id[particles.add(Vec3(0, 0, 1), 0.001, 0, 2500.0)], 41u);
    EXPECT_THROW(particles.restoreIds({1, 2}), std::invalid_argument);
    EXPECT_THROW(particles.restoreIds({5, 5, 6, 7}), std::invalid_argument);
}
