// The particle arrays' gap at the threads' range boundary (Math/GappedArray.h): where it is, that
// it moves without changing a value, that the loops' segments read the right elements, and that a
// two-thread run opens it at the boundary and a one-thread step closes it again.

#include "Math/GappedArray.h"
#include "Math/Vec3.h"
#include "PourScene.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

using namespace janssen;

namespace {

/// Element i holds (i, 2i, 3i): a value that says which element it is.
GappedArray<Vec3> numbered(std::size_t n) {
    GappedArray<Vec3> values;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i);
        values.push_back(Vec3(x, 2 * x, 3 * x));
    }
    return values;
}

/// True if every element still holds its own number, read by index and by iteration.
bool stillNumbered(const GappedArray<Vec3>& values) {
    std::size_t i = 0;
    for (const Vec3& v : values) {
        const double x = static_cast<double>(i);
        if (v != Vec3(x, 2 * x, 3 * x) || values[i] != v) {
            return false;
        }
        ++i;
    }
    return i == values.size();
}

std::uintptr_t address(const void* pointer) {
    return reinterpret_cast<std::uintptr_t>(pointer);
}

} // namespace

TEST(GappedArray, MovingTheGapChangesNoValue) {
    GappedArray<Vec3> values = numbered(1000);
    for (std::size_t split : {512u, 64u, 960u, 0u, 500u, 501u, 1000u, 320u}) {
        values.moveGapTo(split);
        EXPECT_TRUE(stillNumbered(values)) << "gap at " << split;
        EXPECT_EQ(values.split(), split);
        EXPECT_EQ(values.gapOpen(), split < values.size());
    }
    values.closeGap();
    EXPECT_FALSE(values.gapOpen());
    EXPECT_TRUE(stillNumbered(values));
}

TEST(GappedArray, TheGapLeavesAtLeastAKilobyteAndTheUpperSideOnACacheLine) {
    GappedArray<Vec3> vectors = numbered(1000);
    GappedArray<double> scalars(1000);
    for (std::size_t split : {64u, 512u, 896u}) { // multiples of the balancer's alignment
        vectors.moveGapTo(split);
        scalars.moveGapTo(split);
        EXPECT_GE(address(&vectors[split]) - address(&vectors[split - 1]) - sizeof(Vec3), 1024u);
        EXPECT_GE(address(&scalars[split]) - address(&scalars[split - 1]) - sizeof(double), 1024u);
        EXPECT_EQ(address(&vectors[split]) % 64, 0u) << split;
        EXPECT_EQ(address(&scalars[split]) % 64, 0u) << split;
    }
}

TEST(GappedArray, ASegmentReadsItsSideAndARangeAcrossTheGapIsRefused) {
    GappedArray<Vec3> values = numbered(300);
    values.moveGapTo(128);
    const Vec3* lower = values.segment(0, 128);
    const Vec3* upper = values.segment(128, 300);
    for (std::size_t i = 0; i < 128; ++i) {
        EXPECT_EQ(&lower[i], &values[i]);
    }
    for (std::size_t i = 128; i < 300; ++i) {
        EXPECT_EQ(&upper[i], &values[i]);
    }
    EXPECT_THROW(values.segment(100, 200), std::logic_error);
    values.closeGap();
    EXPECT_EQ(values.segment(100, 200), values.storage()) << "no gap, no offset";
}

TEST(GappedArray, GrowingClosesTheGapAndKeepsTheValues) {
    GappedArray<Vec3> values = numbered(200);
    values.moveGapTo(64);
    values.push_back(Vec3(200, 400, 600));
    EXPECT_FALSE(values.gapOpen());
    EXPECT_TRUE(stillNumbered(values));
    values.moveGapTo(128);
    values.resize(150);
    EXPECT_FALSE(values.gapOpen());
    EXPECT_TRUE(stillNumbered(values));
}

TEST(GappedArray, OpeningTheGapAddsOnlyTheGapToTheMemory) {
    GappedArray<Vec3> values = numbered(4096);
    values.moveGapTo(2048);
    EXPECT_EQ(values.capacityBytes(), (4096 + defaultGapElements) * sizeof(Vec3));
}

TEST(GappedArray, TwoThreadsOpenTheGapAtTheirBoundaryAndOneThreadClosesIt) {
    Pour pour(2, 0, true, false);
    pour.initialize();
    for (int step = 0; step < 20; ++step) {
        pour.timeStep();
    }
    const ParticleHandler& particles = pour.particles();
    const std::vector<std::int64_t>& ranges = pour.interactions().threadRanges(particles.size());
    ASSERT_EQ(ranges.size(), 3u);
    EXPECT_TRUE(particles.position.gapOpen());
    EXPECT_EQ(particles.position.split(), static_cast<std::size_t>(ranges[1]));
    for (const GappedArray<double>* array :
         {&particles.radius, &particles.mass, &particles.inverseMass, &particles.inverseInertia}) {
        EXPECT_EQ(array->split(), particles.position.split());
    }
    pour.interactions().setThreadCount(1);
    pour.timeStep();
    EXPECT_FALSE(particles.position.gapOpen());
    EXPECT_FALSE(particles.velocity.gapOpen());
}
