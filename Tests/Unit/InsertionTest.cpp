// RandomInsertion (insertRandomSpheres): N spheres wholly inside the region, no two overlapping
// (nor overlapping particles already there), diameters uniform in mean (1 -+ p); the same seed gives
// the same spheres bit for bit, another seed other ones; and asking for more than fit throws,
// saying how many did.

#include "Particles/RandomInsertion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

using namespace janssen;

namespace {

const AxisAlignedBox region{Vec3(0.0, -0.01, 0.02), Vec3(0.03, 0.02, 0.06)};

RandomInsertionSettings settings(std::size_t count, double polydispersity) {
    RandomInsertionSettings s;
    s.count = count;
    s.meanDiameter = 2e-3;
    s.polydispersity = polydispersity;
    s.density = 2500.0;
    return s;
}

ParticleHandler insert(std::uint64_t seed, std::size_t count, double polydispersity) {
    ParticleHandler particles;
    RandomGenerator random(seed);
    insertRandomSpheres(particles, region, settings(count, polydispersity), random);
    return particles;
}

/// Smallest gap |x_i - x_j| - r_i - r_j over all pairs (brute force).
double smallestGap(const ParticleHandler& p) {
    double gap = 1.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            gap = std::min(gap, (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j]);
        }
    }
    return gap;
}

} // namespace

TEST(Insertion, PlacesNonOverlappingSpheresInsideTheRegion) {
    // 1500 spheres, d = 2 mm +- 30 %, volume fraction 0.19 of a 3 x 3 x 4 cm region: every sphere
    // lies inside the region (centre at least r from each face), no two overlap (smallest gap >= 0),
    // all diameters lie in [1.4, 2.6] mm and they fill that range (extremes within 1 % of its ends).
    const double p = 0.3;
    const ParticleHandler particles = insert(42, 1500, p);
    ASSERT_EQ(particles.size(), 1500u);
    double smallestDiameter = 1.0, largestDiameter = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double r = particles.radius[i];
        EXPECT_TRUE(region.shrunk(r).contains(particles.position[i])) << "sphere " << i << " sticks out";
        smallestDiameter = std::min(smallestDiameter, 2.0 * r);
        largestDiameter = std::max(largestDiameter, 2.0 * r);
        EXPECT_DOUBLE_EQ(particles.mass[i], 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r);
    }
    const double gap = smallestGap(particles);
    std::printf(
        "[ measured ] insertion: smallest gap %.3e m, diameters in [%.5f, %.5f] mm (allowed [1.4, 2.6])\n",
        gap, 1e3 * smallestDiameter, 1e3 * largestDiameter);
    EXPECT_GE(gap, 0.0);
    EXPECT_GE(smallestDiameter, 2e-3 * (1.0 - p));
    EXPECT_LE(largestDiameter, 2e-3 * (1.0 + p));
    EXPECT_LT(smallestDiameter, 2e-3 * (1.0 - 0.99 * p));
    EXPECT_GT(largestDiameter, 2e-3 * (1.0 + 0.99 * p));
}

TEST(Insertion, MonodisperseGivesEqualDiameters) {
    // p = 0: every diameter equals the mean (to round-off, 1e-15 relative).
    const ParticleHandler particles = insert(7, 200, 0.0);
    for (double r : particles.radius) {
        EXPECT_NEAR(2.0 * r, 2e-3, 1e-15 * 2e-3);
    }
    EXPECT_GE(smallestGap(particles), 0.0);
}

TEST(Insertion, RespectsParticlesAlreadyPresent) {
    // A second insertion (100 spheres of 4 mm) into a region already holding 600 of 2 mm avoids
    // them: no overlap at all.
    ParticleHandler particles;
    RandomGenerator random(3);
    insertRandomSpheres(particles, region, settings(600, 0.2), random);
    auto bigger = settings(100, 0.0);
    bigger.meanDiameter = 4e-3;
    insertRandomSpheres(particles, region, bigger, random);
    ASSERT_EQ(particles.size(), 700u);
    EXPECT_GE(smallestGap(particles), 0.0);
}

TEST(Insertion, SameSeedSamePositionsOtherSeedOtherPositions) {
    // Bitwise identical radii and positions from the same seed; another seed differs everywhere.
    const ParticleHandler a = insert(2024, 500, 0.1);
    const ParticleHandler b = insert(2024, 500, 0.1);
    const ParticleHandler c = insert(2025, 500, 0.1);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), c.size());
    std::size_t samePositionAsOtherSeed = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.radius[i], b.radius[i]);
        EXPECT_EQ(a.position[i].x(), b.position[i].x());
        EXPECT_EQ(a.position[i].y(), b.position[i].y());
        EXPECT_EQ(a.position[i].z(), b.position[i].z());
        samePositionAsOtherSeed += (a.position[i] == c.position[i]) ? 1 : 0;
    }
    EXPECT_EQ(samePositionAsOtherSeed, 0u);
}

TEST(Insertion, TooManyThrowsSayingHowManyFitted) {
    // 2 mm spheres into a 1 cm cube: random sequential placement jams below ~90 spheres, far fewer
    // than the 2000 asked for. The error names the count that fitted, which is the count in the handler.
    ParticleHandler particles;
    RandomGenerator random(1);
    auto s = settings(2000, 0.0);
    s.maxAttemptsPerParticle = 500;
    std::string message;
    try {
        insertRandomSpheres(particles, {Vec3(0, 0, 0), Vec3(0.01, 0.01, 0.01)}, s, random);
    } catch (const std::runtime_error& error) {
        message = error.what();
    }
    ASSERT_FALSE(message.empty()) << "no exception";
    const std::size_t fitted = particles.size();
    std::printf("[ measured ] overfull insertion: \"%s\"\n", message.c_str());
    EXPECT_GT(fitted, 20u);
    EXPECT_LT(fitted, 2000u);
    EXPECT_NE(message.find("only " + std::to_string(fitted) + " of 2000"), std::string::npos) << message;
    EXPECT_GE(smallestGap(particles), 0.0); // those that were placed are still valid
}

TEST(Insertion, RegionSmallerThanAParticleIsRefused) {
    // A 1 mm box cannot hold a 2 mm sphere: std::invalid_argument, nothing inserted.
    ParticleHandler particles;
    RandomGenerator random(1);
    EXPECT_THROW(
        insertRandomSpheres(particles, {Vec3(0, 0, 0), Vec3(1e-3, 1e-3, 1e-3)}, settings(1, 0.0), random),
        std::invalid_argument);
    EXPECT_TRUE(particles.empty());
}
