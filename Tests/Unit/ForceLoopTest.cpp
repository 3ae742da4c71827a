// The force loops (InteractionHandler) give bit for bit what the scalar contact kernels
// (Interactions/ContactKernels.h) give when they are summed in the serial order: m g, then the
// pairs row by row in list order, with either pair loop (PairLoopChooser.h). The branch-free loop
// stages every list pair and keeps it by adding its touch test to the block's count, so this
// checks that staging: that exactly the touching pairs are evaluated, with their own inputs, that
// open pairs forget their springs and that touching ones store the advanced spring back, on one
// thread and on two (whose rows below a range's wait row take the same loop), with and without
// friction. With two grain species and a wall, the loops look up each contact's law; with one,
// they hand every block the common law; both must give the kernels' bits. And that the automatic
// choice picks the faster loop of a trial.

#include "Interactions/ContactKernels.h"
#include "Interactions/InteractionHandler.h"
#include "LawTestSupport.h"
#include "Walls/InfiniteWall.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace janssen;

namespace {

bool sameBits(const Vec3& a, const Vec3& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

/// One grain species (index 0); with `moreSpecies`, a second, softer grain species (1) and a wall
/// species (2), so that the pairs and wall contacts have several laws.
SpeciesHandler grainSpecies(double friction, bool moreSpecies = false) {
    SpeciesHandler species;
    species.add({"grain", 2500.0, makeLaw(1e-4, 0.8, friction)});
    if (moreSpecies) {
        species.add({"soft grain", 2000.0, makeLaw(2e-4, 0.6, 0.5 * friction)});
        species.add({"wall", 2500.0, makeLaw(1.5e-4, 0.7, friction)});
    }
    return species;
}

/// 1500 grains of d = 5 mm +-5 % at random in a 4 x 4 x 4 cm box: a dense random set in which
/// about half of the neighbour list's pairs overlap, with random velocities and spins.
/// With `twoSpecies`, every third grain is of species 1.
ParticleHandler randomGrains(std::mt19937_64& random, bool twoSpecies = false) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    ParticleHandler particles;
    for (int k = 0; k < 1500; ++k) {
        const Vec3 x(0.04 * unit(random), 0.04 * unit(random), 0.04 * unit(random));
        const Vec3 v(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
        const Vec3 omega = 100.0 * Vec3(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
        const SpeciesIndex kind = twoSpecies && k % 3 == 0 ? 1 : 0;
        particles.add(x, 2.5e-3 * (0.95 + 0.1 * unit(random)), kind, 2500.0, 0.1 * v, omega);
    }
    return particles;
}

/// The scalar kernels over the handler's list in the serial order (each particle: m g, its pairs in
/// list order, then its wall contacts wall by wall). `springs` (the list's, before the step) and
/// `wallSprings` (per wall and particle) are advanced as the step advances them. Returns the
/// forces; `torques` gets the torques.
template <bool Friction>
std::vector<Vec3> referenceForces(const ParticleHandler& particles, const PairList& list,
                                  const WallHandler& walls, const SpeciesHandler& species,
                                  const Vec3& gravity, double timeStep, std::vector<Vec3>& springs,
                                  std::vector<std::vector<Vec3>>& wallSprings, std::vector<Vec3>& torques) {
    std::vector<Vec3> forces(particles.size());
    torques.assign(particles.size(), Vec3::Zero());
    for (std::size_t p = 0; p < particles.size(); ++p) {
        forces[p] = particles.mass[p] * gravity;
    }
    for (std::uint32_t i = 0; i + 1 < list.rowStart.size(); ++i) {
        for (std::uint32_t e = list.rowStart[i]; e < list.rowStart[i + 1]; ++e) {
            const std::uint32_t j = list.partner[e];
            const ContactForce contact =
                pairContactForce<Friction>(particles, i, j, springs[e], species, timeStep);
            if (!contact.touching) {
                continue;
            }
            forces[i] += contact.force;
            forces[j] -= contact.force;
            torques[i] += contact.torqueOnFirst;
            torques[j] += contact.torqueOnSecond;
        }
    }
    for (std::size_t w = 0; w < walls.size(); ++w) {
        for (std::uint32_t p = 0; p < particles.size(); ++p) {
            const ContactForce contact =
                wallContactForce<Friction>(particles, p, walls[w], wallSprings[w][p], species, timeStep);
            if (contact.touching) {
                forces[p] += contact.force;
                torques[p] += contact.torqueOnFirst;
            }
        }
    }
    return forces;
}

/// Two steps of forces on the random grains (the second with the springs of the first, after the
/// grains moved by up to a tenth of a diameter, so that some contacts open and some close), each
/// compared with the reference bit for bit.
/// With `moreSpecies`, two grain species (grainSpecies) and a floor of the wall species at z = 0.
template <bool Friction>
void expectTheScalarKernelsBits(unsigned threads, PairLoop loop, bool moreSpecies = false) {
    std::mt19937_64 random(11);
    ParticleHandler particles = randomGrains(random, moreSpecies);
    const SpeciesHandler species = grainSpecies(Friction ? 0.5 : 0.0, moreSpecies);
    WallHandler walls;
    if (moreSpecies) {
        walls.emplace<InfiniteWall>("floor", 2, Vec3(0, 0, -1), Vec3(0, 0, 0));
    }
    InteractionHandler handler;
    handler.setThreadCount(threads);
    handler.setPairLoop(loop);
    handler.setSkinFraction(0.3); // the moves below stay within the list
    handler.setForceChunk(256);   // several chunks
    const Vec3 gravity(0.0, 0.0, -9.81);
    const double timeStep = 2e-6;
    // Numbered by cell, as runs are: then the list's reach is shorter than a thread's range (half
    // the grains), whose first rows have all their partners in it and take the branch-free loop
    // (unsorted, every row would take the waiting loop).
    handler.sortParticlesByCell(particles);
    handler.rebuild(particles, walls);
    if (threads > 1) {
        ASSERT_LT(handler.pairList().longestReach, particles.size() / 3);
    }
    std::size_t touching = 0;
    std::size_t opened = 0;
    std::size_t wallTouching = 0;
    for (int step = 0; step < 2; ++step) {
        if (step == 1) {
            std::uniform_real_distribution<double> unit(-1.0, 1.0);
            for (Vec3& x : particles.position) {
                x += 2.5e-4 * Vec3(unit(random), unit(random), unit(random));
            }
            ASSERT_FALSE(handler.rebuildIfNeeded(particles, walls)) << "the moves must keep the list";
        }
        const PairList& list = handler.pairList();
        std::vector<Vec3> springs(list.spring.begin(), list.spring.end());
        for (std::size_t e = 0; e < springs.size(); ++e) {
            const Vec3 separation = particles.position[list.owner[e]] - particles.position[list.partner[e]];
            const double reach = particles.radius[list.owner[e]] + particles.radius[list.partner[e]];
            const bool touches = separation.squaredNorm() < reach * reach;
            touching += touches ? 1 : 0;
            opened += !touches && springs[e].squaredNorm() > 0.0 ? 1 : 0;
        }
        std::vector<std::vector<Vec3>> wallSprings(walls.size(), std::vector<Vec3>(particles.size()));
        for (std::size_t w = 0; w < walls.size(); ++w) {
            for (std::uint32_t p = 0; p < particles.size(); ++p) {
                wallSprings[w][p] = handler.wallSpring(w, p);
                wallTouching += particles.position[p].z() < particles.radius[p] ? 1 : 0;
            }
        }
        std::vector<Vec3> torques;
        const std::vector<Vec3> forces = referenceForces<Friction>(particles, list, walls, species, gravity,
                                                                   timeStep, springs, wallSprings, torques);
        handler.computeForces(particles, walls, species, gravity, timeStep);
        ASSERT_EQ(handler.pairLoopInUse(), loop);
        for (std::size_t p = 0; p < particles.size(); ++p) {
            ASSERT_TRUE(sameBits(forces[p], particles.force[p])) << "force on " << p << ", step " << step;
            ASSERT_TRUE(sameBits(torques[p], particles.torque[p])) << "torque on " << p << ", step " << step;
        }
        for (std::size_t e = 0; e < springs.size(); ++e) {
            ASSERT_TRUE(sameBits(springs[e], handler.pairList().spring[e])) << "spring of entry " << e;
        }
        for (std::size_t w = 0; w < walls.size(); ++w) {
            for (std::uint32_t p = 0; p < particles.size(); ++p) {
                ASSERT_TRUE(sameBits(wallSprings[w][p], handler.wallSpring(w, p))) << "wall spring of " << p;
            }
        }
    }
    // The scene must exercise the loop: many touching and many open pairs, and (with friction)
    // open pairs whose stored spring the step must clear.
    EXPECT_GT(touching, 2000u);
    EXPECT_GT(handler.pairList().size() * 2 - touching, 2000u);
    if (Friction) {
        EXPECT_GT(opened, 50u);
    }
    if (moreSpecies) {
        EXPECT_GT(wallTouching, 100u); // over the two steps
    }
}

} // namespace

TEST(ForceLoop, FrictionalForcesAreTheScalarKernelsBitForBit) {
    expectTheScalarKernelsBits<true>(1, PairLoop::rows);
    expectTheScalarKernelsBits<true>(1, PairLoop::branchFree);
}

TEST(ForceLoop, FrictionlessForcesAreTheScalarKernelsBitForBit) {
    expectTheScalarKernelsBits<false>(1, PairLoop::rows);
    expectTheScalarKernelsBits<false>(1, PairLoop::branchFree);
}

TEST(ForceLoop, TwoThreadsGiveTheScalarKernelsBitForBit) {
    expectTheScalarKernelsBits<true>(2, PairLoop::rows);
    expectTheScalarKernelsBits<true>(2, PairLoop::branchFree);
}

TEST(ForceLoop, SeveralSpeciesAndAWallGiveTheScalarKernelsBitForBit) {
    for (const unsigned threads : {1u, 2u}) {
        expectTheScalarKernelsBits<true>(threads, PairLoop::rows, true);
        expectTheScalarKernelsBits<true>(threads, PairLoop::branchFree, true);
    }
    expectTheScalarKernelsBits<false>(1, PairLoop::branchFree, true);
}

TEST(ForceLoop, SwitchingBetweenThePairLoopsKeepsTheBits) {
    // The chooser switches pair loops between steps, so whatever one loop leaves in the list (the
    // springs of open pairs above all) must be what the other expects: alternating them must give
    // one loop's bits, springs included, while pairs open and close (a pair that touched under the
    // row loop and opens under the branch-free one must forget its spring there). A variant that
    // cleared springs only on a flag kept per pair failed this when a row loop left a flag unset.
    for (const unsigned threads : {1U, 2U}) {
        std::mt19937_64 random(5);
        ParticleHandler rowsOnly = randomGrains(random);
        const SpeciesHandler species = grainSpecies(0.5);
        WallHandler walls;
        InteractionHandler fixedHandler;
        InteractionHandler switchingHandler;
        for (InteractionHandler* handler : {&fixedHandler, &switchingHandler}) {
            handler->setThreadCount(threads);
            handler->setSkinFraction(0.3);
            handler->setForceChunk(256);
            handler->sortParticlesByCell(rowsOnly); // the second call finds them sorted
        }
        ParticleHandler switching = rowsOnly;
        fixedHandler.rebuild(rowsOnly, walls);
        switchingHandler.rebuild(switching, walls);
        fixedHandler.setPairLoop(PairLoop::rows);
        const Vec3 gravity(0.0, 0.0, -9.81);
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        std::size_t reopened = 0; // pairs that closed under one loop and opened under the other
        std::vector<std::uint8_t> touchedBefore(fixedHandler.pairList().size(), 0);
        for (int step = 0; step < 12; ++step) {
            const PairLoop loop = step % 2 == 0 ? PairLoop::rows : PairLoop::branchFree;
            switchingHandler.setPairLoop(loop);
            for (std::size_t p = 0; p < rowsOnly.size(); ++p) {
                const Vec3 move = 1e-4 * Vec3(unit(random), unit(random), unit(random));
                rowsOnly.position[p] += move;
                switching.position[p] += move;
            }
            ASSERT_FALSE(fixedHandler.rebuildIfNeeded(rowsOnly, walls)) << "the moves must keep the list";
            ASSERT_FALSE(switchingHandler.rebuildIfNeeded(switching, walls));
            fixedHandler.computeForces(rowsOnly, walls, species, gravity, 2e-6);
            switchingHandler.computeForces(switching, walls, species, gravity, 2e-6);
            ASSERT_EQ(switchingHandler.pairLoopInUse(), loop);
            for (std::size_t p = 0; p < rowsOnly.size(); ++p) {
                ASSERT_TRUE(sameBits(rowsOnly.force[p], switching.force[p]))
                    << "particle " << p << ", step " << step;
                ASSERT_TRUE(sameBits(rowsOnly.torque[p], switching.torque[p])) << "particle " << p;
            }
            const PairList& list = fixedHandler.pairList();
            for (std::size_t e = 0; e < list.size(); ++e) {
                ASSERT_TRUE(sameBits(list.spring[e], switchingHandler.pairList().spring[e]))
                    << "spring of entry " << e << ", step " << step;
                const bool touches = list.spring[e].squaredNorm() > 0.0;
                reopened += loop == PairLoop::branchFree && touchedBefore[e] && !touches ? 1 : 0;
                touchedBefore[e] = touches ? 1 : 0;
            }
        }
        EXPECT_GT(reopened, 20u) << threads << " threads";
    }
}

TEST(PairLoopChooser, ATrialTimesBothLoopsAndTheFasterRunsUntilTheNext) {
    // A trial alternates the loops in four blocks. Warm-up steps (the first half of each block) and
    // steps that rebuilt the lists are not counted: here they are made the fastest, so counting
    // them would pick the wrong loop. Nor does one slow block decide: the faster loop's first
    // block is made slower than the other loop's time, as when the machine takes a core away.
    for (const bool branchFreeFaster : {false, true}) {
        PairLoopChooser chooser;
        const double rowsTime = branchFreeFaster ? 2.0 : 1.0;
        const double branchFreeTime = branchFreeFaster ? 1.0 : 2.0;
        const PairLoop faster = branchFreeFaster ? PairLoop::branchFree : PairLoop::rows;
        for (std::uint64_t step = 0; step < 2 * PairLoopChooser::cycle; ++step) {
            const PairLoop loop = chooser.next();
            const std::uint64_t position = step % PairLoopChooser::cycle;
            const std::uint64_t block = position / PairLoopChooser::trialSteps;
            const bool inTrial = position < PairLoopChooser::trialLength;
            if (inTrial) {
                ASSERT_EQ(loop, block % 2 == 0 ? PairLoop::rows : PairLoop::branchFree) << "step " << step;
            } else {
                ASSERT_EQ(loop, faster) << "step " << step;
            }
            const bool warmUp = inTrial && PairLoopChooser::isWarmUp(position);
            const bool rebuilt = position == PairLoopChooser::trialSteps - 1;
            const bool slowBlock = inTrial && loop == faster && block < 2;
            double seconds = loop == PairLoop::rows ? rowsTime : branchFreeTime;
            if (slowBlock) {
                seconds = 3.0;
            }
            if (warmUp || rebuilt) {
                seconds = 0.1;
            }
            chooser.record(seconds, rebuilt);
        }
    }
    PairLoopChooser fixed;
    fixed.set(PairLoop::branchFree);
    for (int step = 0; step < 10; ++step) {
        EXPECT_EQ(fixed.next(), PairLoop::branchFree);
        fixed.record(1.0, false);
    }
}
