// Results do not depend on the thread count: the same frictional scene (poured grains, walls, one
// of them moving) run with 1 and 2 threads gives the same trajectory bit for bit. Nor on the
// Verlet skin, which changes only how many non-touching pairs the lists hold and how often they
// are rebuilt (SkinIndependence below), nor on the chunks of the force loops
// (ChunkIndependence), nor on whether the steps run quietly, the next step's drift done in this
// step's force loop (QuietSteps).

#include "DPMBase.h"
#include "Interactions/NumericalInstability.h"
#include "Particles/RandomInsertion.h"
#include "PourScene.h"
#include "SameBits.h"
#include "Walls/FreeWall.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

using namespace janssen;

namespace {

/// Pour with a free wall at y = 0.025, inside the fixed one at 0.03: the grains push it, so its
/// kick reads the force on it after every step.
class PourAgainstAFreeWall : public Pour {
public:
    using Pour::Pour;
    void setupInitialConditions() override {
        Pour::setupInitialConditions();
        const SpeciesIndex wallSpecies = walls()[0].species();
        walls().emplace<FreeWall>("free", wallSpecies, Vec3(0, 1, 0), Vec3(0, 0.025, 0), 0.005, 0.2,
                                  gravity());
    }
};

/// Expects the particles' positions, velocities, angular velocities and forces and the walls'
/// forces and torques of the two runs to be equal bit for bit.
void expectSameState(const DPMBase& expected, const DPMBase& actual) {
    EXPECT_TRUE(sameBits(expected.particles().position, actual.particles().position));
    EXPECT_TRUE(sameBits(expected.particles().velocity, actual.particles().velocity));
    EXPECT_TRUE(sameBits(expected.particles().angularVelocity, actual.particles().angularVelocity));
    EXPECT_TRUE(sameBits(expected.particles().force, actual.particles().force));
    ASSERT_EQ(expected.walls().size(), actual.walls().size());
    for (std::size_t w = 0; w < expected.walls().size(); ++w) {
        EXPECT_EQ(
            std::memcmp(expected.walls()[w].force().data(), actual.walls()[w].force().data(), sizeof(Vec3)),
            0)
            << "wall " << w;
        EXPECT_EQ(
            std::memcmp(expected.walls()[w].torque().data(), actual.walls()[w].torque().data(), sizeof(Vec3)),
            0)
            << "wall " << w << "'s torque";
    }
}

} // namespace

TEST(ThreadIndependence, OneAndTwoThreadsGiveTheSameTrajectoryBitForBit) {
    Pour serial(1), two(2);
    for (int step = 0; step < 6000; ++step) {
        serial.timeStep();
        two.timeStep();
    }
    // The scene must have exercised friction, rebuilds and wall contacts for the check to mean much.
    const auto stats = serial.contactStatistics();
    EXPECT_GT(stats.particleContacts, 100u);
    EXPECT_GT(stats.wallContacts, 20u);
    EXPECT_GT(serial.interactions().rebuildCount(), 5u);
    expectSameState(serial, two);
}

TEST(ThreadIndependence, SortingByCellKeepsTheRunIndependentOfTheThreadCount) {
    // Renumbering the particles every 500 steps changes the order of the force sums, so the run
    // differs from an unsorted one, but 1 and 2 threads still agree bit for bit, and the physics
    // is intact: the same number of grains, the same total mass.
    Pour serial(1, 500), two(2, 500);
    for (int step = 0; step < 6000; ++step) {
        serial.timeStep();
        two.timeStep();
    }
    EXPECT_GT(serial.contactStatistics().particleContacts, 100u);
    EXPECT_TRUE(sameBits(serial.particles().position, two.particles().position));
    EXPECT_TRUE(sameBits(serial.particles().velocity, two.particles().velocity));
    EXPECT_TRUE(sameBits(serial.particles().angularVelocity, two.particles().angularVelocity));
    Pour unsorted(1);
    unsorted.initialize();
    EXPECT_EQ(serial.particles().size(), unsorted.particles().size());
    EXPECT_NEAR(serial.particles().totalMass(), unsorted.particles().totalMass(), 1e-15);
}

TEST(ThreadIndependence, FrictionlessKernelsAreThreadIndependentToo) {
    // Without friction the force loops run their frictionless versions (no springs, no torques).
    Pour serial(1, 0, false), two(2, 0, false);
    for (int step = 0; step < 4000; ++step) {
        serial.timeStep();
        two.timeStep();
    }
    EXPECT_GT(serial.contactStatistics().particleContacts, 100u);
    expectSameState(serial, two);
}

TEST(ThreadIndependence, AnySplitOfTheParticlesAmongThreadsGivesTheSameBits) {
    // The balancer moves the ranges' boundaries by the threads' measured speeds, so the result
    // must not depend on where they are: fixed, lopsided splits (one of them leaving a thread no
    // particles) and three threads give the serial trajectory bit for bit. (Range starts are
    // rounded to multiples of 64 particles: 400 grains split as 64 / 336 and 192 / 64 / 144.)
    Pour serial(1), lopsided(2), empty(2), three(3);
    lopsided.interactions().fixThreadShares({0.15, 0.85});
    empty.interactions().fixThreadShares({0.0, 1.0});
    three.interactions().fixThreadShares({0.5, 0.2, 0.3});
    EXPECT_EQ(three.interactions().threadRanges(400), (std::vector<std::int64_t>{0, 192, 256, 400}));
    EXPECT_EQ(lopsided.interactions().threadRanges(400), (std::vector<std::int64_t>{0, 64, 400}));
    for (int step = 0; step < 3000; ++step) {
        serial.timeStep();
        lopsided.timeStep();
        empty.timeStep();
        three.timeStep();
    }
    EXPECT_GT(serial.contactStatistics().particleContacts, 100u);
    for (Pour* parallel : {&lopsided, &empty, &three}) {
        EXPECT_TRUE(sameBits(serial.particles().position, parallel->particles().position));
        EXPECT_TRUE(sameBits(serial.particles().velocity, parallel->particles().velocity));
        EXPECT_TRUE(sameBits(serial.particles().angularVelocity, parallel->particles().angularVelocity));
        EXPECT_EQ(parallel->interactions().threadShares().size(), parallel->interactions().threadCount());
    }
    EXPECT_DOUBLE_EQ(lopsided.interactions().threadShares()[0], 0.15); // fixed: not rebalanced
}

TEST(ThreadIndependence, RenumberingIsAPermutationAndASortedBedStaysAsItIs) {
    // Renumbering moves whole particles (ids, springs and all) and changes no force: the forces
    // recomputed after it are those recomputed before it, particle by particle (matched by id). A
    // second renumbering finds the particles already in cell order and leaves everything alone.
    Pour pour(1);
    for (int step = 0; step < 3000; ++step) {
        pour.timeStep();
    }
    pour.refreshForces(); // dt = 0: the springs stay as they are
    const ParticleHandler before = pour.particles();
    pour.interactions().sortParticlesByCell(pour.particles());
    pour.refreshForces();
    const ParticleHandler& after = pour.particles();
    ASSERT_EQ(after.size(), before.size());
    std::size_t moved = 0;
    double largestForceChange = 0.0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        const std::size_t old = after.id[i]; // ids were given in index order
        ASSERT_EQ(before.id[old], after.id[i]);
        moved += old != i ? 1 : 0;
        EXPECT_EQ(after.position[i], before.position[old]);
        largestForceChange = std::max(largestForceChange, (after.force[i] - before.force[old]).norm() /
                                                              (before.mass[old] * 9.81));
    }
    EXPECT_GT(moved, after.size() / 2) << "a random pour should be far from cell order";
    // The sums run in another order, so forces agree to rounding, not bit for bit.
    EXPECT_LT(largestForceChange, 1e-9);
    const std::size_t rebuilds = pour.interactions().rebuildCount();
    const std::vector<ParticleId> sortedIds = after.id;
    pour.interactions().sortParticlesByCell(pour.particles());
    EXPECT_EQ(pour.particles().id, sortedIds);
    EXPECT_NE(pour.interactions().positionsAtLastBuild(after.size()), nullptr) << "the lists stay valid";
    EXPECT_EQ(pour.interactions().rebuildCount(), rebuilds);
}

TEST(ThreadIndependence, FewerParticlesThanThreadsOrNoneStepOnTwoThreads) {
    // The ranges start at multiples of 64 particles, so with 3 grains one thread gets all of them
    // and the other none; with no grains both get none. Both must step like one thread.
    auto run = [](unsigned threads, int grains) {
        auto simulation = std::make_unique<DPMBase>();
        DPMBase& sim = *simulation;
        sim.interactions().setThreadCount(threads);
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-3;
        law.restitution = 0.5;
        law.slidingFriction = 0.5;
        const auto s = sim.species().add({"grain", 2500.0, LinearViscoelasticFrictionLaw(law)});
        sim.walls().emplace<InfiniteWall>("base", s, Vec3(0, 0, -1), Vec3(0, 0, 0));
        for (int i = 0; i < grains; ++i) {
            sim.particles().add(Vec3(3e-3 * i, 0, 1.1e-3 + 1e-3 * i), 1e-3, s, 2500.0);
        }
        sim.setTimeStep(2e-5);
        for (int step = 0; step < 500; ++step) {
            sim.timeStep();
        }
        return simulation;
    };
    const auto serialRun = run(1, 3);
    const auto twoRun = run(2, 3);
    const DPMBase& serial = *serialRun;
    const DPMBase& two = *twoRun;
    ASSERT_EQ(two.particles().size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(std::memcmp(serial.particles().position[i].data(), two.particles().position[i].data(),
                              sizeof(Vec3)),
                  0)
            << "grain " << i;
    }
    EXPECT_EQ(std::memcmp(serial.walls()[0].force().data(), two.walls()[0].force().data(), sizeof(Vec3)), 0);
    EXPECT_LT(serial.walls()[0].force().z(), 0.0) << "the grains must press on the base (force on it: -z)";
    const auto empty = run(2, 0);
    EXPECT_EQ(empty->step(), 500u);
    EXPECT_EQ(empty->walls()[0].force().norm(), 0.0);
}

TEST(ThreadIndependence, SpringsRestoredMidRunGiveTheSameBitsOnTwoThreads) {
    // restoreSprings (as a restart file does) empties the lists until the next step rebuilds
    // them: the two-thread loops, which size their buffers at each job's start, must size them
    // again after that rebuild.
    Pour serial(1), two(2);
    for (Pour* run : {&serial, &two}) {
        for (int k = 0; k < 5000; ++k) {
            run->timeStep();
        }
        run->interactions().restoreSprings(run->interactions().pairSprings(),
                                           run->interactions().wallSprings());
        for (int k = 0; k < 300; ++k) {
            run->timeStep();
        }
        run->quietTimeSteps(200);
    }
    EXPECT_GT(serial.contactStatistics().particleContacts, 100u);
    expectSameState(serial, two);
}

TEST(SkinIndependence, ThinAndThickSkinsGiveTheSameTrajectoryBitForBit) {
    // A pair's force is added only while it touches, in the row's order of partners, so a skin of
    // 1 % or 50 % of the diameter (rebuilds almost every step, or rarely, on one and two threads)
    // must give the default's trajectory exactly; a contact missed by a late rebuild would not.
    // The particles are renumbered every 500 steps, by cells that do not depend on the skin.
    Pour standard(1, 500), thin(1, 500), thick(1, 500), thinOnTwo(2, 500);
    thin.interactions().setSkinFraction(0.01);
    thick.interactions().setSkinFraction(0.5);
    thinOnTwo.interactions().setSkinFraction(0.01);
    for (int step = 0; step < 4000; ++step) {
        standard.timeStep();
        thin.timeStep();
        thick.timeStep();
        thinOnTwo.timeStep();
    }
    EXPECT_GT(standard.contactStatistics().particleContacts, 100u);
    EXPECT_GT(thin.interactions().rebuildCount(), 3 * standard.interactions().rebuildCount());
    EXPECT_LT(thick.interactions().rebuildCount(), standard.interactions().rebuildCount());
    EXPECT_GT(thick.interactions().pairList().size(), 2 * thin.interactions().pairList().size());
    for (const Pour* other : {&thin, &thick, &thinOnTwo}) {
        expectSameState(standard, *other);
    }
}

TEST(SkinIndependence, ANonPositiveOrNonFiniteSkinIsRefused) {
    InteractionHandler handler;
    EXPECT_THROW(handler.setSkinFraction(0.0), std::invalid_argument);
    EXPECT_THROW(handler.setSkinFraction(-0.1), std::invalid_argument);
    EXPECT_THROW(handler.setSkinFraction(std::nan("")), std::invalid_argument);
    EXPECT_THROW(handler.setSkinFraction(INFINITY), std::invalid_argument);
    EXPECT_DOUBLE_EQ(handler.skinFraction(), 0.1) << "a refused value changes nothing";
    handler.setSkinFraction(0.05);
    EXPECT_DOUBLE_EQ(handler.skinFraction(), 0.05);
}

TEST(ChunkIndependence, AnyChunkOfTheForceLoopsGivesTheSameBits) {
    // Each thread computes a chunk's rows, wall contacts and kick before the next chunk's. Each
    // particle's sum keeps its order whatever the chunk, and a chunk's forces are final once its
    // rows are done, so chunks of 64 (seven of them for 400 grains, most wall contacts in another
    // chunk than their pairs) and 192 must give the default's bits (one chunk), on one thread and
    // on two (whose chunks of 64 are kicked while the other thread still reads the rows below it).
    Pour standard(1), chunksOf64(1), chunksOf192(1), two(2), twoInChunksOf64(2);
    chunksOf64.interactions().setForceChunk(64);
    chunksOf192.interactions().setForceChunk(192);
    twoInChunksOf64.interactions().setForceChunk(64);
    for (int step = 0; step < 4000; ++step) {
        standard.timeStep();
        chunksOf64.timeStep();
        chunksOf192.timeStep();
        two.timeStep();
        twoInChunksOf64.timeStep();
    }
    EXPECT_GT(standard.contactStatistics().particleContacts, 100u);
    EXPECT_GT(standard.contactStatistics().wallContacts, 20u);
    for (const Pour* other : {&chunksOf64, &chunksOf192, &two, &twoInChunksOf64}) {
        expectSameState(standard, *other);
    }
}

TEST(ChunkIndependence, AChunkThatIsNotAMultipleOfTheWallSumBlockIsRefused) {
    InteractionHandler handler;
    EXPECT_THROW(handler.setForceChunk(0), std::invalid_argument);
    EXPECT_THROW(handler.setForceChunk(100), std::invalid_argument);
    EXPECT_NO_THROW(handler.setForceChunk(128));
}

TEST(QuietSteps, QuietStretchesGiveTheBitsOfSingleSteps) {
    // DPMBase::quietTimeSteps does each step's first half kick and drift in the previous step's
    // force loop, chunk by chunk. Same sums in the same order, so stretches of 1 to 1500 steps
    // (crossing the stability checks every 1000 steps, renumberings every 500 and list rebuilds),
    // with chunks of 64 (seven for 400 grains) and the default, with and without friction, on one
    // thread and on two and three (which run a stretch in one thread-team job per balancer window,
    // InteractionHandler::moveAndComputeForcesForSteps; three threads on this machine's two cores
    // also make members wait for one that has no core), must give the single steps' bits.
    for (const bool friction : {true, false}) {
        Pour single(1, 500, friction), quiet(1, 500, friction), quietChunksOf64(1, 500, friction),
            quietTwo(2, 500, friction), quietThree(3, 500, friction);
        quietChunksOf64.interactions().setForceChunk(64);
        const std::vector<std::uint64_t> stretches{1, 2, 7, 250, 1500, 999, 1, 1240};
        std::uint64_t total = 0;
        for (const std::uint64_t stretch : stretches) {
            for (std::uint64_t k = 0; k < stretch; ++k) {
                single.timeStep();
            }
            for (Pour* run : {&quiet, &quietChunksOf64, &quietTwo, &quietThree}) {
                run->quietTimeSteps(stretch);
                EXPECT_FALSE(run->interactions().movedAhead()) << "a stretch ends at a whole step";
            }
            total += stretch;
        }
        ASSERT_EQ(single.step(), total);
        EXPECT_GT(single.contactStatistics().particleContacts, 100u);
        EXPECT_GT(single.interactions().rebuildCount(), 5u);
        for (const Pour* run : {&quiet, &quietChunksOf64, &quietTwo, &quietThree}) {
            EXPECT_EQ(run->step(), total);
            EXPECT_EQ(run->interactions().rebuildCount(), single.interactions().rebuildCount());
            expectSameState(single, *run);
        }
    }
}

TEST(QuietSteps, StretchesRebuildWhereSingleStepsDoAndMeasureDisplacementsOnlyNearTheSkin) {
    // Single steps measure every particle's displacement since the list build, against the
    // positions at the build; the later steps of a quiet stretch bound it from the largest speed
    // (DisplacementBound.h) and measure only where the bound would make the lists stale. So the
    // lists must be rebuilt in the same stretches (checked after each), on one thread and on two,
    // while the pour falls and while it settles, and the settling stretches must measure seldom.
    Pour single(1), quiet(1), quietTwo(2);
    const std::uint64_t stretch = 100;
    std::size_t measuredWhileFalling[3] = {0, 0, 0};
    for (int k = 0; k < 80 && !HasFailure(); ++k) {
        for (std::uint64_t step = 0; step < stretch; ++step) {
            single.timeStep();
        }
        quiet.quietTimeSteps(stretch);
        quietTwo.quietTimeSteps(stretch);
        EXPECT_EQ(quiet.interactions().rebuildCount(), single.interactions().rebuildCount())
            << "stretch " << k;
        EXPECT_EQ(quietTwo.interactions().rebuildCount(), single.interactions().rebuildCount())
            << "stretch " << k;
        if (k == 39) {
            measuredWhileFalling[0] = single.interactions().displacementMeasurements();
            measuredWhileFalling[1] = quiet.interactions().displacementMeasurements();
            measuredWhileFalling[2] = quietTwo.interactions().displacementMeasurements();
        }
    }
    expectSameState(single, quiet);
    expectSameState(single, quietTwo);
    const std::size_t settling[3] = {
        single.interactions().displacementMeasurements() - measuredWhileFalling[0],
        quiet.interactions().displacementMeasurements() - measuredWhileFalling[1],
        quietTwo.interactions().displacementMeasurements() - measuredWhileFalling[2]};
    std::printf("[ measured ] rebuilds %zu; displacement measurements in steps 1-4000 / 4001-8000: single "
                "%zu / %zu, quiet %zu / %zu, quiet on two threads %zu / %zu\n",
                single.interactions().rebuildCount(), measuredWhileFalling[0], settling[0],
                measuredWhileFalling[1], settling[1], measuredWhileFalling[2], settling[2]);
    EXPECT_GT(single.interactions().rebuildCount(), 5u);
    EXPECT_EQ(settling[0], 40 * stretch) << "a single step measures every time";
    EXPECT_LT(settling[1], settling[0] / 4);
    EXPECT_LT(settling[2], settling[0] / 4);
}

TEST(QuietSteps, PairedStepsGiveTheBitsOfSingleSteps) {
    // Between fixed walls a quiet stretch on one thread takes two steps per pass wherever the lists
    // hold by a wide margin for the second (InteractionHandler, PairedSteps.cpp). The same pour as
    // above, in the same stretches (renumbered every 500 steps, rebuilt while it falls), with and
    // without friction, in chunks of 64 and the default, must give the single steps' bits, and
    // many of its steps must have been paired; with paired steps off, none is.
    for (const bool friction : {true, false}) {
        Pour single(1, 500, friction, false), paired(1, 500, friction, false),
            pairedChunksOf64(1, 500, friction, false), unpaired(1, 500, friction, false);
        pairedChunksOf64.interactions().setForceChunk(64);
        unpaired.interactions().setPairedSteps(false);
        const std::vector<std::uint64_t> stretches{1, 2, 3, 7, 250, 1500, 999, 1, 1240};
        std::uint64_t total = 0;
        for (const std::uint64_t stretch : stretches) {
            for (std::uint64_t k = 0; k < stretch; ++k) {
                single.timeStep();
            }
            for (Pour* run : {&paired, &pairedChunksOf64, &unpaired}) {
                run->quietTimeSteps(stretch);
                EXPECT_FALSE(run->interactions().movedAhead()) << "a stretch ends at a whole step";
            }
            total += stretch;
        }
        EXPECT_GT(single.interactions().rebuildCount(), 5u);
        EXPECT_GT(single.contactStatistics().particleContacts, 100u);
        for (const Pour* run : {&paired, &pairedChunksOf64, &unpaired}) {
            EXPECT_EQ(run->step(), total);
            EXPECT_EQ(run->interactions().rebuildCount(), single.interactions().rebuildCount());
            expectSameState(single, *run);
        }
        // (The falling pour often comes near a rebuild, where steps are not paired: 51 % are.)
        EXPECT_GT(2 * paired.interactions().pairedStepCount(), total / 3) << "a third of the steps paired";
        EXPECT_GT(2 * pairedChunksOf64.interactions().pairedStepCount(), total / 3);
        EXPECT_EQ(unpaired.interactions().pairedStepCount(), 0u);
        EXPECT_EQ(single.interactions().pairedStepCount(), 0u) << "single steps never pair";
    }
}

TEST(QuietSteps, PairedStepsOnTwoThreadsGiveTheBitsOfSingleSteps) {
    // Two threads pair their steps too (PairedStepsOnTwoThreads.cpp): member 0 takes the rows the
    // worker's crossing pairs read first, its other rows' pairs into them buffered. The pour of the
    // test above, with and without friction, must give the single steps' bits on two threads with
    // the balancer's split, with chunks of 64 (several chunks per part, the second step trailing
    // by one), and with fixed splits that leave member 0 no rows below those the worker reads
    // (0.2), or the worker fewer rows than the lists' reach (0.95), or nothing at all (0 and 1).
    for (const bool friction : {true, false}) {
        Pour single(1, 500, friction, false);
        std::vector<std::unique_ptr<Pour>> runs;
        for (int k = 0; k < 7; ++k) {
            runs.push_back(std::make_unique<Pour>(2, 500, friction, false));
        }
        runs[1]->interactions().setForceChunk(64);
        const std::vector<std::vector<double>> shares{
            {0.8, 0.2}, {0.2, 0.8}, {0.95, 0.05}, {0.0, 1.0}, {1.0, 0.0}};
        for (std::size_t k = 0; k < shares.size(); ++k) {
            runs[k + 2]->interactions().fixThreadShares(shares[k]);
            runs[k + 2]->interactions().setForceChunk(64);
        }
        const std::vector<std::uint64_t> stretches{1, 2, 3, 7, 250, 1500, 999, 1, 1240};
        std::uint64_t total = 0;
        for (const std::uint64_t stretch : stretches) {
            for (std::uint64_t k = 0; k < stretch; ++k) {
                single.timeStep();
            }
            for (auto& run : runs) {
                run->quietTimeSteps(stretch);
                EXPECT_FALSE(run->interactions().movedAhead()) << "a stretch ends at a whole step";
            }
            total += stretch;
        }
        EXPECT_GT(single.interactions().rebuildCount(), 5u);
        for (std::size_t k = 0; k < runs.size(); ++k) {
            SCOPED_TRACE("run " + std::to_string(k) + (friction ? " with friction" : " without friction"));
            EXPECT_EQ(runs[k]->step(), total);
            EXPECT_EQ(runs[k]->interactions().rebuildCount(), single.interactions().rebuildCount());
            expectSameState(single, *runs[k]);
            EXPECT_GT(2 * runs[k]->interactions().pairedStepCount(), total / 3)
                << "a third of the steps paired";
        }
    }
}

TEST(QuietSteps, PairedStepsAreNotTakenBesideAMovingWallOrOnThreeThreads) {
    // A wall on a motion law moves in every step's boundary, which the second step of a pair would
    // run ahead of; three threads take single quiet steps (pairs are for one thread or two).
    Pour movingWall(1, 500, true, true), movingWallOnTwo(2, 500, true, true), onThree(3, 500, true, false);
    movingWall.quietTimeSteps(300);
    movingWallOnTwo.quietTimeSteps(300);
    onThree.quietTimeSteps(300);
    EXPECT_EQ(movingWall.interactions().pairedStepCount(), 0u);
    EXPECT_EQ(movingWallOnTwo.interactions().pairedStepCount(), 0u);
    EXPECT_EQ(onThree.interactions().pairedStepCount(), 0u);
}

TEST(QuietSteps, ASecondStepWhoseListsWentStaleStopsTheRunInsteadOfMissingContacts) {
    // Grains falling from rest speed up by g dt every step: from the first steps on each drift is
    // far longer than the one before. Without its margin (the next drift expected only as long as
    // the last), with a skin so thin that the bound reaches it within a few steps, the pair's
    // second step finds its lists stale, which single steps would have rebuilt: the run must stop
    // with NumericalInstability. With the default margin and skin the same fall pairs safely.
    // So must two threads, which check the second step at the next step's barrier.
    Pour withMargin(1, 0, true, false), single(1, 0, true, false);
    for (const unsigned threads : {1u, 2u}) {
        Pour marginless(threads, 0, true, false);
        marginless.interactions().setSkinFraction(1e-4);
        marginless.interactions().setPairedStepsMargin(1.0, 0.0);
        try {
            marginless.quietTimeSteps(200);
            ADD_FAILURE() << "the stale second step went unnoticed on " << threads << " threads";
        } catch (const NumericalInstability& error) {
            EXPECT_NE(std::string(error.what()).find("went stale for the second step of a pair"),
                      std::string::npos)
                << error.what();
        }
    }
    withMargin.quietTimeSteps(200);
    for (int k = 0; k < 200; ++k) {
        single.timeStep();
    }
    expectSameState(single, withMargin);
    EXPECT_GT(withMargin.interactions().pairedStepCount(), 0u);
    EXPECT_THROW(withMargin.interactions().setPairedStepsMargin(0.5, 0.0), std::invalid_argument);
    EXPECT_THROW(withMargin.interactions().setPairedStepsMargin(16.0, 0.5), std::invalid_argument);
    EXPECT_THROW(withMargin.interactions().setPairedStepsMargin(std::nan(""), 0.0), std::invalid_argument);
}

/// A cube of 5 x 5 x 5 grains at rest, each overlapping its neighbours by 2 % of a diameter, in a
/// box a tenth of a diameter wider on each side: released, it bursts apart from speeds of zero
/// against the walls and keeps colliding.
class CompressedCube : public DPMBase {
public:
    explicit CompressedCube(unsigned threads) { interactions().setThreadCount(threads); }
    void setupInitialConditions() override {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-3;
        law.restitution = 0.9;
        law.slidingFriction = 0.5;
        const auto grain = species().add({"grain", 2500.0, LinearViscoelasticFrictionLaw(law)});
        const double diameter = 0.004;
        const double spacing = 0.98 * diameter;
        const double low = 0.05 - 0.6 * diameter;
        const double high = 0.05 + 4 * spacing + 0.6 * diameter;
        walls().emplace<InfiniteWall>("base", grain, Vec3(0, 0, -1), Vec3(0, 0, 0.4 * diameter));
        walls().emplace<InfiniteWall>("x0", grain, Vec3(-1, 0, 0), Vec3(low, 0, 0));
        walls().emplace<InfiniteWall>("x1", grain, Vec3(1, 0, 0), Vec3(high, 0, 0));
        walls().emplace<InfiniteWall>("y0", grain, Vec3(0, -1, 0), Vec3(0, low, 0));
        walls().emplace<InfiniteWall>("y1", grain, Vec3(0, 1, 0), Vec3(0, high, 0));
        for (int x = 0; x < 5; ++x) {
            for (int y = 0; y < 5; ++y) {
                for (int z = 0; z < 5; ++z) {
                    particles().add(Vec3(0.05 + spacing * x, 0.05 + spacing * y, diameter + spacing * z),
                                    0.5 * diameter, grain, 2500.0);
                }
            }
        }
    }
};

TEST(QuietSteps, ABurstFromRestGivesTheBitsOfSingleSteps) {
    // Speeds that grow from zero, with rebuilds: the case the margin's share of the skin is kept
    // for. Every pair's first step is at least a stretch's second, so the last drift, 16 times
    // over, already bounds the next one's growth (even with no margin at all this burst stays
    // within the lists: checked). Quiet steps on one and two threads must give the single steps'
    // bits and pair more than a third of their steps.
    CompressedCube single(1);
    for (int k = 0; k < 600; ++k) {
        single.timeStep();
    }
    EXPECT_GT(single.interactions().rebuildCount(), 3u) << "the burst outruns the skin";
    for (const unsigned threads : {1u, 2u}) {
        for (const std::uint32_t chunk : {InteractionHandler::defaultForceChunk, std::uint32_t{64}}) {
            // (In chunks of 64 the second step of a pair trails the first by a chunk.)
            CompressedCube quiet(threads);
            quiet.interactions().setForceChunk(chunk);
            quiet.quietTimeSteps(600);
            SCOPED_TRACE(std::to_string(threads) + " threads, chunks of " + std::to_string(chunk));
            expectSameState(single, quiet);
            EXPECT_GT(2 * quiet.interactions().pairedStepCount(), 600u / 3);
        }
    }
}

TEST(QuietSteps, AMoveThatLeavesTheForcesAloneGetsTheLoopsMG) {
    // DPMBase's move sets each step's m g and says so (DisplacementCheck::forcesStarted), and the
    // force loops then skip their own pass. A move that does not say so must find m g set by the
    // loops, also on a handler that DPMBase's steps used before. Frictionless, so that two
    // evaluations of the same positions give the same bits.
    for (const unsigned threads : {1U, 2U}) {
        Pour pour(threads, 0, false);
        pour.initialize();
        for (int step = 0; step < 20; ++step) {
            pour.timeStep();
        }
        ParticleHandler& particles = pour.particles();
        InteractionHandler& handler = pour.interactions();
        const auto poison = [&] {
            std::fill(particles.force.begin(), particles.force.end(), Vec3::Constant(1e30));
            std::fill(particles.torque.begin(), particles.torque.end(), Vec3::Constant(1e30));
        };
        poison();
        handler.computeForces(particles, pour.walls(), pour.species(), pour.gravity(), 1e-5);
        const GappedArray<Vec3> expectedForce = particles.force;
        const GappedArray<Vec3> expectedTorque = particles.torque;
        poison();
        const InteractionHandler::ParticleRangeMove standStill =
            [](std::size_t, std::size_t, const GappedArray<Vec3>*) { return DisplacementCheck{}; };
        handler.moveAndComputeForces(particles, pour.walls(), pour.species(), pour.gravity(), 1e-5, false,
                                     standStill, {});
        EXPECT_TRUE(sameBits(expectedForce, particles.force)) << threads << " thread(s)";
        EXPECT_TRUE(sameBits(expectedTorque, particles.torque)) << threads << " thread(s)";
        EXPECT_LT(particles.force[0].norm(), 1.0); // not the poison
    }
}

TEST(QuietSteps, TheForceLoopMovesEveryParticleOnceForTheNextStep) {
    // The contract of moveAndComputeForces(..., kickAndMoveAhead): the force loop applies
    // kickAndMoveAhead, in place of the kick, to ranges that cover every particle once; the next
    // call then skips its own move and uses the displacement measured ahead.
    Pour pour(1);
    pour.interactions().setForceChunk(64);
    pour.initialize();
    const std::size_t n = pour.particles().size();
    std::vector<int> moves(n, 0), kicks(n, 0), kicksAndMoves(n, 0);
    auto move = [&](std::size_t begin, std::size_t end, const GappedArray<Vec3>*) {
        for (std::size_t i = begin; i < end; ++i) {
            ++moves[i];
        }
        return DisplacementCheck{};
    };
    auto kick = [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            ++kicks[i];
        }
    };
    const InteractionHandler::ParticleRangeMove kickAndMove = [&](std::size_t begin, std::size_t end,
                                                                  const GappedArray<Vec3>*) {
        for (std::size_t i = begin; i < end; ++i) {
            ++kicksAndMoves[i];
        }
        return DisplacementCheck{};
    };
    InteractionHandler& handler = pour.interactions();
    const Vec3 gravity = pour.gravity();
    handler.moveAndComputeForces(pour.particles(), pour.walls(), pour.species(), gravity, 1e-5, false, move,
                                 kick, &kickAndMove);
    EXPECT_TRUE(handler.movedAhead());
    const auto all = [&](const std::vector<int>& counts, int value) {
        return std::count(counts.begin(), counts.end(), value) == static_cast<std::ptrdiff_t>(n);
    };
    EXPECT_TRUE(all(moves, 1)) << "the call's own move";
    EXPECT_TRUE(all(kicksAndMoves, 1)) << "the kick and the next step's move in the force loop";
    EXPECT_TRUE(all(kicks, 0)) << "no separate kick";
    handler.moveAndComputeForces(pour.particles(), pour.walls(), pour.species(), gravity, 1e-5, false, move,
                                 kick);
    EXPECT_FALSE(handler.movedAhead());
    EXPECT_TRUE(all(moves, 1)) << "the second call's move was done ahead";
    EXPECT_TRUE(all(kicks, 1));
    EXPECT_TRUE(all(kicksAndMoves, 1));
}

TEST(QuietSteps, AFreeWallGetsItsForceAfterEveryQuietStep) {
    // Between two quiet steps the walls' forces are set only if a wall's kick reads them
    // (StepBoundary::readsWallForces); a free wall's does, on any thread count.
    PourAgainstAFreeWall single(1, 500), quiet(1, 500), quietTwo(2, 500);
    for (int k = 0; k < 3000; ++k) {
        single.timeStep();
    }
    for (PourAgainstAFreeWall* run : {&quiet, &quietTwo}) {
        run->quietTimeSteps(1000);
        run->quietTimeSteps(2000);
    }
    const auto& wall = static_cast<const FreeWall&>(single.walls()[5]);
    EXPECT_GT(wall.origin().y(), 0.025) << "the grains must have pushed the free wall out";
    for (const PourAgainstAFreeWall* run : {&quiet, &quietTwo}) {
        expectSameState(single, *run);
        EXPECT_EQ(std::memcmp(run->walls()[5].origin().data(), wall.origin().data(), sizeof(Vec3)), 0);
    }
}
