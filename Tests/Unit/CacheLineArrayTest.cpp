// The particle arrays and the pair list start on a cache line, whatever was allocated before them
// (Math/CacheLineArray.h): the hot loops' speed must not hang on the heap's 16-byte alignment.

#include "Math/CacheLineArray.h"
#include "Particles/ParticleHandler.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

using namespace janssen;

namespace {
bool onCacheLine(const void* pointer) {
    return reinterpret_cast<std::uintptr_t>(pointer) % 64 == 0;
}

void expectArraysOnCacheLines(const ParticleHandler& particles) {
    for (const void* array : {static_cast<const void*>(particles.position.storage()),
                              static_cast<const void*>(particles.velocity.storage()),
                              static_cast<const void*>(particles.angularVelocity.storage()),
                              static_cast<const void*>(particles.force.storage()),
                              static_cast<const void*>(particles.torque.storage()),
                              static_cast<const void*>(particles.radius.storage()),
                              static_cast<const void*>(particles.mass.storage()),
                              static_cast<const void*>(particles.inverseMass.storage()),
                              static_cast<const void*>(particles.inverseInertia.storage())}) {
        EXPECT_TRUE(onCacheLine(array)) << "an array at " << array;
    }
}
} // namespace

TEST(CacheLineArray, ParticleArraysStartOnACacheLineAsTheyGrowAndAreRenumbered) {
    ParticleHandler particles;
    std::vector<std::unique_ptr<char[]>> odd; // allocations of odd sizes in between
    for (int k = 0; k < 3000; ++k) {
        particles.add(Vec3(0.001 * k, 0, 0), 0.001, 0, 2500.0);
        if (k % 97 == 0) {
            odd.push_back(std::make_unique<char[]>(static_cast<std::size_t>(k % 61 + 1)));
            expectArraysOnCacheLines(particles);
        }
    }
    std::vector<std::uint32_t> reversed(particles.size());
    for (std::size_t k = 0; k < reversed.size(); ++k) {
        reversed[k] = static_cast<std::uint32_t>(reversed.size() - 1 - k);
    }
    particles.permute(reversed);
    expectArraysOnCacheLines(particles);
    EXPECT_EQ(particles.position[0], Vec3(0.001 * 2999, 0, 0)) << "the renumbering kept the values";
}

TEST(CacheLineArray, CopiesAndSmallArraysStartOnACacheLineToo) {
    for (std::size_t n : {1u, 3u, 5u, 100u, 4097u}) {
        const auto small = std::make_unique<char[]>(n % 13 + 1);
        CacheLineArray<double> values(n, 1.5);
        const CacheLineArray<double> copy = values;
        EXPECT_TRUE(onCacheLine(values.data())) << n;
        EXPECT_TRUE(onCacheLine(copy.data())) << n;
        EXPECT_EQ(copy, values);
    }
}

// A core that walks up to an array's end fetches up to a kilobyte beyond it; no other array's
// elements, nor any other allocation, may lie there (Math/CacheLineArray.h).
TEST(CacheLineArray, NoOtherAllocationStartsInTheGapAfterAnArray) {
    constexpr std::size_t gap = CacheLineAllocator<Vec3>::trailingGap;
    static_assert(gap >= 1024, "the prefetchers ran up to 1 KiB past a walk's end");
    std::vector<CacheLineArray<Vec3>> arrays;
    std::vector<std::unique_ptr<char[]>> others;
    for (std::size_t k = 0; k < 40; ++k) {
        arrays.emplace_back(100 + 37 * k);
        others.push_back(std::make_unique<char[]>(16 + 8 * k));
    }
    auto startsInGapAfter = [&](const void* start) {
        const auto address = reinterpret_cast<std::uintptr_t>(start);
        for (const CacheLineArray<Vec3>& array : arrays) {
            const auto end = reinterpret_cast<std::uintptr_t>(array.data() + array.size());
            if (address >= end && address < end + gap) {
                return true;
            }
        }
        return false;
    };
    for (const CacheLineArray<Vec3>& array : arrays) {
        EXPECT_FALSE(startsInGapAfter(array.data())) << "an array at " << array.data();
    }
    for (const auto& other : others) {
        EXPECT_FALSE(startsInGapAfter(other.get()))
            << "an allocation at " << static_cast<const void*>(other.get());
    }
}
