// The arrays that are rebuilt now and then keep at most an eighth of spare room (Math/Headroom.h):
// std::vector's doubling once left a settled bed on two threads holding 1120 bytes per particle
// instead of 878 after a rebuild that added a few pairs.

#include "Math/Headroom.h"
#include "PourScene.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

using namespace janssen;

TEST(Headroom, ABufferThatGrowsKeepsAnEighthToSpareNotDoubleItsSize) {
    std::vector<double> buffer;
    resizeDiscardingContents(buffer, 1000);
    EXPECT_EQ(buffer.size(), 1000u);
    EXPECT_LE(buffer.capacity(), capacityWithHeadroom(1000));
    // Growth within the spare room keeps the allocation; beyond it, an eighth again.
    const double* const first = buffer.data();
    resizeDiscardingContents(buffer, 1100);
    EXPECT_EQ(buffer.data(), first);
    resizeDiscardingContents(buffer, 1200);
    EXPECT_EQ(buffer.size(), 1200u);
    EXPECT_GE(buffer.capacity(), 1200u);
    EXPECT_LE(buffer.capacity(), capacityWithHeadroom(1200)); // std::vector's resize: 2200
    // Shrinking keeps the room for the next growth.
    const double* const second = buffer.data();
    resizeDiscardingContents(buffer, 500);
    EXPECT_EQ(buffer.data(), second);
}

TEST(Headroom, TrimmingKeepsTheContentsAndAnEighthOfSpareRoom) {
    std::vector<int> array;
    for (int k = 0; k < 1025; ++k) {
        array.push_back(k);
    }
    ASSERT_GE(array.capacity(), 2048u); // doubled past 1024
    trimToHeadroom(array);
    EXPECT_EQ(array.size(), 1025u);
    EXPECT_LE(array.capacity(), capacityWithHeadroom(1025));
    std::vector<int> expected(1025);
    std::iota(expected.begin(), expected.end(), 0);
    EXPECT_EQ(array, expected);
    // Within the room: left as it is.
    const int* const trimmed = array.data();
    trimToHeadroom(array);
    EXPECT_EQ(array.data(), trimmed);
}

TEST(Headroom, TheListsAndTwoThreadBuffersHoldAtMostAnEighthMoreThanTheyUse) {
    for (unsigned threads : {1u, 2u}) {
        Pour pour(threads, 0, true, false); // the lists grow at almost every rebuild as it packs
        std::size_t checkedRebuilds = 0;
        std::size_t grownRebuilds = 0;
        std::size_t lastRebuild = 0;
        std::size_t lastPairs = 0;
        for (int step = 0; step < 6000; ++step) {
            pour.timeStep();
            if (pour.interactions().rebuildCount() == lastRebuild) {
                continue;
            }
            lastRebuild = pour.interactions().rebuildCount();
            const InteractionHandler::ArrayBytes bytes = pour.interactions().arrayBytes();
            // An eighth of spare room in each array, so at most an eighth over all of them.
            EXPECT_LE(bytes.held, capacityWithHeadroom(bytes.used))
                << threads << " threads, rebuild " << lastRebuild << ": " << bytes.used << " bytes used";
            ++checkedRebuilds;
            const std::size_t pairs = pour.interactions().pairList().size();
            grownRebuilds += pairs > lastPairs ? 1 : 0;
            lastPairs = pairs;
        }
        // The check means something only if the lists grew at many rebuilds.
        EXPECT_GT(checkedRebuilds, 10u) << threads << " threads";
        EXPECT_GT(grownRebuilds, 5u) << threads << " threads";
    }
}
