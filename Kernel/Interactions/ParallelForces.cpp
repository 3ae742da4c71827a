// The force loops on several threads (a ThreadTeam, Parallel/ThreadTeam.h), giving the serial
// loops' result bit for bit.
//
// In the serial loops a particle's force is m g, then its contacts as the partner j of
// lower-numbered particles (in increasing order of those), then its own row (increasing j), then
// its walls (in wall order); each wall's total is summed per block of particles in candidate
// order, then over the blocks in order (WallBlockSums.h).
// Floating-point addition is not associative, so keeping exactly these orders is what makes the
// result independent of the thread count.
//
// Thread t owns the particles [first[t], first[t+1]) and is the only one to write their forces
// and torques:
//  0. in a time step (moveAndComputeForces), it first kicks and drifts its particles; after a
//     barrier every thread reads all ranges' displacements and so takes the same decision on a
//     renumbering or list rebuild, which one thread then does while the others wait;
//  1. it evaluates the pairs whose row i lies in a lower range and whose partner j lies in its own
//     ("crossing" pairs) into per-pair buffers, advancing their springs, and raises its signal
//     (PassSignal.h);
//  2. it sums each of its particles in the serial order: m g, the buffered crossing contributions
//     (their rows precede the whole range), then its rows, whose other pairs are evaluated here in
//     blocks (ContactBlocks.h) and whose own crossing pairs come from the buffers of the later
//     ranges, which it waits for only before the rows that can have any; then its particles' wall
//     contacts, wall by wall. Their forces are then final, and it hands its range to
//     computeForces' afterForces (the second half kick). Its range starts at a multiple of the
//     wall sums' block, so it sums whole blocks;
//  3. it adds its blocks' wall sums, in block order, to the running totals of the lower ranges,
//     which it waits for (PassSignal), and raises its own (the first range, which waits for
//     none, does so before its last kick); the last range's totals are the walls' forces and
//     torques, set after the team's job (or between its steps, below). So each range's block
//     sums stay in its own core's cache, and only one value per wall and range crosses to the
//     next core. (Member 0 summing every range's blocks itself, as before, took the others'
//     block-sum lines from their cores each step, which made their wall loops 20 % slower:
//     PerformanceLog.md, ninth session.)
// During quiet steps (moveAndComputeForcesForSteps) one job takes the steps of a balancer window:
// there the walls' and the clock's work fall to member 0 between two steps, after the others'
// "forces done" signals, while the others already go on with the next step; everyone meets at
// 0.'s barrier. 3. is done there only in the job's last step, unless the walls' kicks read their
// forces between the steps (StepBoundary::readsWallForces). Every step of the job but its last
// does 0. of the next step in its force loop, chunk by chunk after the second half kick, as one
// thread does (kickAndMoveAhead): then 0. of the next step is only its barrier and decision. A
// thread may thus write the next step's displacements while member 0 still reads this step's,
// which is why they are kept per step parity.
// On two threads such a job may also take two steps in one pass (PairedStepsOnTwoThreads.cpp),
// where the boundary reads no wall force and says the next step is still: member 0 tells so
// between the steps, and every thread then decides alike from the lists' margin after the barrier.
// The signals replace a barrier between 1 and 2, at which every thread waited for the slowest.
// A later range evaluates the crossing pairs, not the rows' owner, because it can do so at once,
// while the owner has most of its rows to do first; the owner's wait is what keeps its particles'
// velocities unchanged (by its second half kick) until the later ranges have read them.

#include "Interactions/ContactBlocks.h"
#include "Interactions/InteractionHandler.h"
#include "Interactions/NumericalInstability.h"
#include "Math/FloatingPoint.h"
#include "Math/Headroom.h"
#include "Parallel/WallClock.h"

#include <algorithm>
#include <exception>
#include <functional>

namespace janssen {

void InteractionHandler::buildIncomingIndex(std::size_t particleCount) {
    // A transposed copy of the pair list: for each particle, the pairs in which it is the partner j,
    // in increasing order of i (a counting sort, filled row by row).
    incomingStart_.assign(particleCount + 1, 0);
    for (std::uint32_t j : pairs_.partner) {
        ++incomingStart_[j + 1];
    }
    for (std::size_t p = 0; p < particleCount; ++p) {
        incomingStart_[p + 1] += incomingStart_[p];
    }
    resizeDiscardingContents(incomingPair_, pairs_.partner.size());
    resizeDiscardingContents(incomingRow_, pairs_.partner.size());
    std::vector<std::uint32_t> fill(incomingStart_.begin(), incomingStart_.end() - 1);
    for (std::size_t i = 0; i + 1 < pairs_.rowStart.size(); ++i) {
        for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
            const std::uint32_t slot = fill[pairs_.partner[e]]++;
            incomingPair_[slot] = e;
            incomingRow_[slot] = static_cast<std::uint32_t>(i);
        }
    }
}

void InteractionHandler::prepareParallelBuffers(const ParticleHandler& particles, const WallHandler& walls,
                                                bool friction) {
    if (incomingStart_.size() != particles.size() + 1) {
        buildIncomingIndex(particles.size());
    }
    // Rewritten for the crossing pairs in each pass before they are read (Math/Headroom.h).
    resizeDiscardingContents(pairForce_, pairs_.size());
    resizeDiscardingContents(pairTouching_, pairs_.size());
    if (friction) {
        resizeDiscardingContents(pairTorqueOnFirst_, pairs_.size());
        resizeDiscardingContents(pairTorqueOnSecond_, pairs_.size());
    }
    wallSums_.resize(walls.size());
    for (WallBlockSums& sums : wallSums_) {
        sums.resize(particles.size());
    }
    for (ForceScratch& scratch : scratch_) {
        scratch.wallTotals.resize(walls.size());
    }
}

void InteractionHandler::addWallBlocksToRunningTotals(unsigned team, std::int64_t begin, std::int64_t end,
                                                      std::uint64_t pass) {
    const std::vector<WallSum>* lower = nullptr;
    if (team > 0) {
        wallTotalsReady_[team - 1].waitFor(pass);
        lower = &scratch_[team - 1].wallTotals;
    }
    // The blocks of [begin, end): begin is a multiple of the block, and only the last range's end
    // may not be, so every block belongs to exactly one range.
    const auto firstBlock = static_cast<std::size_t>(begin / wallSumBlock);
    const auto endBlock = static_cast<std::size_t>((end + wallSumBlock - 1) / wallSumBlock);
    std::vector<WallSum>& totals = scratch_[team].wallTotals;
    for (std::size_t w = 0; w < totals.size(); ++w) {
        // From zero in the first range, then range by range: the serial total's sums in its order.
        totals[w] = wallSums_[w].addBlocks(lower != nullptr ? (*lower)[w] : WallSum{}, firstBlock, endBlock);
    }
    wallTotalsReady_[team].raise(pass);
}

void InteractionHandler::setWallForcesFromRunningTotals(WallHandler& walls) const {
    const std::vector<WallSum>& totals = scratch_.back().wallTotals;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        walls[w].resetForce();
        walls[w].addForce(totals[w].force, totals[w].torque);
    }
}

template <bool Friction>
void InteractionHandler::computeForcesInParallel(
    ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species, const Vec3& gravity,
    double timeStep, bool renumber, const ParticleRangeMove* move, const ParticleRangeAction& afterForces,
    std::uint64_t steps, const StepBoundary* boundary, const ParticleRangeMove* kickAndMoveAhead) {
    const unsigned teams = threads_;
    scratch_.resize(teams);
    if (crossingReady_.size() != teams) {
        crossingReady_ = std::vector<PassSignal>(teams);
        forcesDone_ = std::vector<PassSignal>(teams);
        wallTotalsReady_ = std::vector<PassSignal>(teams);
    }
    ThreadTeam& threadTeam = threadTeam_.get(teams);
    // Each step is timed for the pair-loop chooser, from its start to the end of its forces; a step
    // that rebuilt is not counted. The move and rebuild are in it too, as they run in the same job.
    PairLoopTiming timing = startPairLoop();
    bool renumberThisStep = renumber; // written by member 0 between steps, read after the barrier
    bool stopped = false;             // a failure or a non-finite position ended the steps
    // The walls' totals between two steps of a job, only where the boundary reads them.
    const bool wallForcesEachStep = boundary == nullptr || boundary->readsWallForces;
    // Paired steps (PairedStepsOnTwoThreads.cpp): on two threads, in quiet jobs whose boundary reads
    // no wall force between the steps and may say that the next step is still.
    const bool pairsAllowed = pairedSteps_ && teams == 2 && kickAndMoveAhead != nullptr &&
                              !wallForcesEachStep && boundary->nextStepStill;
    for (std::uint64_t done = 0; done < steps && !stopped;) {
        if (done > 0) {
            // Between two jobs: as between two steps of a job, below.
            boundary->finishStep();
            renumberThisStep = boundary->startStep();
            timing = startPairLoop();
        }
        // The job's ranges, which hold until the balancer next moves the shares.
        prepareParallelBuffers(particles, walls, Friction);
        const std::vector<std::int64_t>& jobRanges = balancer_.ranges(particles.size(), teams);
        // Two ranges apart in memory (Math/GappedArray.h); more keep the arrays whole.
        moveParticleGapTo(particles, teams == 2 ? static_cast<std::size_t>(jobRanges[1]) : particles.size());
        const std::uint64_t jobSteps = std::min(steps - done, balancer_.stepsBeforeUpdate());
        ++forcePass_; // the number the threads' signals are raised for in this step
        for (ForceScratch& scratch : scratch_) {
            scratch.failure = nullptr;
            scratch.failed.lower();
            scratch.moved[0] = scratch.moved[1] = scratch.moved[2] = DisplacementCheck{};
        }
        // Whether the step member 0 has just started may be paired with the next as far as the
        // boundary and the pair-loop chooser go (written by member 0 between steps, read after the
        // barrier); the lists decide the rest. Not the job's first step (its move is not done
        // ahead) nor its last two (a pair ends moved ahead, and its second step's lists are checked
        // at the next step's barrier).
        bool mayPairThisStep = false;
        threadTeam.run([&](unsigned team) {
            flushSubnormalsToZero(); // per thread, as the serial loop does (Math/FloatingPoint.h)
            bool lastPaired = false; // the last step was the second of a pair
            for (std::uint64_t k = 0; k < jobSteps;) {
                if (k > 0 && team == 0) {
                    // Between two steps of the job: the other members have moved their particles
                    // for the next step in their force loops (or, without kickAndMoveAhead, move
                    // them now); member 0 waits only for their forces, then finishes the step and
                    // starts the next (neither touches the particles).
                    const std::uint64_t lastPass = forcePass_ + (lastPaired ? 1 : 0);
                    for (unsigned t = 1; t < teams; ++t) {
                        forcesDone_[t].waitFor(lastPass);
                    }
                    const double otherWorkStart = wallClockSeconds();
                    try {
                        if (wallForcesEachStep) {
                            setWallForcesFromRunningTotals(walls);
                        }
                        balancer_.endStep();
                        if (lastPaired) {
                            // The pair's first step ends, the second begins (renumbering nothing,
                            // as nextStepStill said), and the second ends below.
                            balancer_.endStep();
                            finishPairLoop(timing, 2);
                            ++pairedStepCount_;
                            boundary->finishStep();
                            boundary->startStep();
                        } else {
                            finishPairLoop(timing);
                        }
                        boundary->finishStep();
                        renumberThisStep = boundary->startStep();
                        mayPairThisStep = pairsAllowed && k + 2 < jobSteps && boundary->nextStepStill() &&
                                          pairLoop_.sameLoopFor(2);
                        timing = startPairLoop();
                    } catch (...) {
                        scratch_[0].fail(std::current_exception());
                    }
                    // Member 0's share leaves room for this work only where the others have work
                    // to do meanwhile, their move; moved ahead, they wait for it at the barrier,
                    // and the step takes max(forces) + this work whatever the split.
                    if (kickAndMoveAhead == nullptr) {
                        balancer_.recordOtherWork(0, wallClockSeconds() - otherWorkStart);
                    }
                    forcePass_ = lastPass + 1;
                }
                // The call's first move measures the displacements; the later ones bound them. Within
                // a job each step but the last does the next one's move in its force loop.
                ThreadStepEnds ends;
                ends.parity = static_cast<unsigned>(k % 2);
                ends.measure = done == 0 && k == 0;
                ends.movedAhead = kickAndMoveAhead != nullptr && k > 0;
                ends.kickAndMoveAhead = k + 1 < jobSteps ? kickAndMoveAhead : nullptr;
                ends.sumWallTotals = wallForcesEachStep || k + 1 == jobSteps;
                ends.afterPair = lastPaired;
                bool paired = false;
                if (!stepOnThread<Friction>(particles, walls, species, gravity, timeStep, renumberThisStep,
                                            move, afterForces, threadTeam, team, ends, mayPairThisStep,
                                            paired)) {
                    if (team == 0) {
                        stopped = true;
                    }
                    return;
                }
                forcesDone_[team].raise(forcePass_ + (paired ? 1 : 0));
                lastPaired = paired;
                k += paired ? 2 : 1;
            }
        });
        stopped = stopped || std::any_of(scratch_.begin(), scratch_.end(),
                                         [](const ForceScratch& s) { return bool(s.failure); });
        if (!stopped) {
            done += jobSteps;
            setWallForcesFromRunningTotals(walls);
            balancer_.endStep();
            finishPairLoop(timing);
        }
    }
    const bool nonFinite = std::any_of(scratch_.begin(), scratch_.end(), [](const ForceScratch& s) {
        return s.moved[0].nonFinite || s.moved[1].nonFinite || s.moved[2].nonFinite;
    });
    for (const ForceScratch& scratch : scratch_) {
        if (scratch.failure) {
            std::rethrow_exception(scratch.failure);
        }
    }
    if (stopped && nonFinite) {
        throw NumericalInstability("a particle position became non-finite (NaN or infinite)");
    }
}

// One step of one thread: 0., its move and the team's decision on a renumbering or rebuild, then
// 1.-2., its range's forces. Returns false, having computed no forces, if a thread failed or a
// position is not finite: every thread then returns false at the same point, so none waits at a
// barrier the others have left.
template <bool Friction>
bool InteractionHandler::stepOnThread(ParticleHandler& particles, WallHandler& walls,
                                      const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                                      const bool& renumber, const ParticleRangeMove* move,
                                      const ParticleRangeAction& afterForces, ThreadTeam& threadTeam,
                                      unsigned team, const ThreadStepEnds& ends, const bool& mayPair,
                                      bool& paired) {
    paired = false;
    const unsigned parity = ends.parity;
    const bool measure = ends.measure;
    // `renumber` is read only after the barrier: member 0 sets it for this step while the others move.
    const auto teams = static_cast<unsigned>(scratch_.size());
    auto anyFailure = [&] {
        return std::any_of(scratch_.begin(), scratch_.end(),
                           [](const ForceScratch& s) { return s.failed.isRaised(); });
    };
    DisplacementCheck all; // every range's move
    if (move != nullptr) {
        // 0. The time loop's kick and drift of this thread's range; then every thread takes the
        // same decision from all the ranges' displacements.
        // (Moved ahead, the last step's force loop did the move and its check.)
        if (!ends.movedAhead) {
            const std::vector<std::int64_t>& start = balancer_.currentRanges();
            scratch_[team].moved[parity] =
                (*move)(static_cast<std::size_t>(start[team]), static_cast<std::size_t>(start[team + 1]),
                        measure ? positionsAtLastBuild(particles.size()) : nullptr);
        }
        threadTeam.barrier(team);
        for (unsigned t = 0; t < teams; ++t) {
            all.include(scratch_[t].moved[parity]);
        }
        if (all.nonFinite || anyFailure()) {
            return false;
        }
        DisplacementBound& bound = scratch_[team].displacementBound;
        if (ends.afterPair) {
            // The pair's second step, decided on as one thread does (PairedSteps.cpp). Every
            // thread decides alike, and all stop here if its contacts cannot be trusted.
            DisplacementCheck second;
            for (unsigned t = 0; t < teams; ++t) {
                second.include(scratch_[t].moved[2]);
            }
            try {
                decideOnSecondStepOfPair(particles, walls, bound, second, timeStep);
            } catch (...) {
                if (team == 0) {
                    scratch_[0].fail(std::current_exception());
                }
                return false;
            }
        }
        const double maxDisplacementSquared = displacementToDecideOn(bound, all, measure, timeStep);
        if (renumber || listsStale(particles, walls, maxDisplacementSquared)) {
            // Every thread has decided before the lists change under the decision.
            threadTeam.barrier(team);
            if (team == 0) {
                try {
                    // A bound that would make the lists stale is replaced by the measurement.
                    double decidedSquared = maxDisplacementSquared;
                    if (!measure && listsStale(particles, walls, decidedSquared)) {
                        decidedSquared = measureDisplacementSquared(particles);
                    }
                    if (renumber) {
                        sortParticlesByCell(particles);
                    }
                    decidedDisplacementSquared_ =
                        rebuildIfNeeded(particles, walls, decidedSquared) ? 0.0 : decidedSquared;
                    prepareParallelBuffers(particles, walls, Friction);
                } catch (...) {
                    scratch_[0].fail(std::current_exception());
                }
            }
            threadTeam.barrier(team); // every thread sees the new lists, or the failure
            if (anyFailure()) {
                return false;
            }
            bound.reset(decidedDisplacementSquared_, driftRounding_);
        }
        if (measure && team == 0) {
            ++displacementMeasurements_;
        }
    }
    // Every particle's m g is set already if the last step moved ahead, or if every range's move
    // set it (a renumbering may have carried particles from one range to another).
    ThreadStepEnds stepEnds = ends;
    stepEnds.forcesStarted = ends.movedAhead;
    if (move != nullptr && !ends.movedAhead) {
        stepEnds.forcesStarted =
            std::all_of(scratch_.begin(), scratch_.end(),
                        [parity](const ForceScratch& s) { return s.moved[parity].forcesStarted; });
    }
    // Every thread takes the same decision: the bound, the moves and mayPair are the same for all.
    paired = move != nullptr && mayPair &&
             listsHoldForNextStep(particles, walls, scratch_[team].displacementBound, all, timeStep);
    try {
        if (paired) {
            computePairedStepsOfRange<Friction>(particles, walls, species, gravity, timeStep, team, stepEnds);
        } else {
            computeForcesOfRange<Friction>(particles, walls, species, gravity, timeStep, team, afterForces,
                                           stepEnds);
        }
    } catch (...) {
        scratch_[team].fail(std::current_exception()); // seen by all at the next barrier
        // The others must not wait for this range's results forever: they go on with whatever
        // the buffers hold, and the step's results are thrown away at that barrier.
        const std::uint64_t lastPass = forcePass_ + (paired ? 1 : 0);
        crossingReady_[team].raise(lastPass);
        wallTotalsReady_[team].raise(lastPass);
        if (team == 0) {
            boundaryRowsMoved_.raise(lastPass);
        }
    }
    return true;
}

// 1. The crossing pairs into [begin, end): the pairs whose row lies below `begin` (within the
// lists' reach) and whose partner lies in [begin, end), evaluated into the per-pair buffers, their
// springs advanced.
template <bool Friction>
void InteractionHandler::storeCrossingPairs(ParticleHandler& particles, const SpeciesHandler& species,
                                            double timeStep, std::int64_t begin, std::int64_t end,
                                            PairContactBlock& block) {
    const auto [rowStart, partner, spring, reducedMass, commonLaw] = rowLoopArrays(species);
    const auto reach = static_cast<std::int64_t>(pairs_.longestReach);
    const std::int64_t firstRow = std::max<std::int64_t>(0, begin - reach);
    // The rows below `begin` and their partners in [begin, end) may lie on two sides of the
    // arrays' gap (ParticleSide.h): each is read through its own.
    const ParticleSide rows =
        particleSide(particles, static_cast<std::size_t>(firstRow), static_cast<std::size_t>(begin));
    const ParticleSide partners =
        particleSide(particles, static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
    Vec3* const pairForce = pairForce_.data();
    Vec3* const pairTorqueOnFirst = pairTorqueOnFirst_.data();
    Vec3* const pairTorqueOnSecond = pairTorqueOnSecond_.data();
    std::uint8_t* const pairTouching = pairTouching_.data();
    auto storeBlock = [&]() {
        if (block.count == 0) {
            return;
        }
        evaluatePairBlock(block, commonLaw, Friction, timeStep);
        for (std::size_t k = 0; k < block.count; ++k) {
            const std::uint32_t e = block.entry[k];
            pairForce[e] = Vec3(block.forceX[k], block.forceY[k], block.forceZ[k]);
            if constexpr (Friction) {
                pairTorqueOnFirst[e] = Vec3(block.torqueIX[k], block.torqueIY[k], block.torqueIZ[k]);
                pairTorqueOnSecond[e] = Vec3(block.torqueJX[k], block.torqueJY[k], block.torqueJZ[k]);
                spring[e] = Vec3(block.springX[k], block.springY[k], block.springZ[k]);
            }
        }
        block.count = 0;
    };
    block.count = 0;
    for (std::int64_t index = firstRow; index < begin; ++index) {
        const auto i = static_cast<std::uint32_t>(index);
        // A row's partners are sorted: those in [begin, end) follow those below it and precede
        // those above it. Search from the end (most rows have none here).
        std::uint32_t crossingStart = rowStart[i + 1];
        while (crossingStart > rowStart[i] && partner[crossingStart - 1] >= begin) {
            --crossingStart;
        }
        if (crossingStart == rowStart[i + 1] || partner[crossingStart] >= end) {
            continue;
        }
        const Vec3 xi = rows.position[i];
        const RowParticle row(rows, i);
        for (std::uint32_t e = crossingStart; e < rowStart[i + 1] && partner[e] < end; ++e) {
            const std::uint32_t j = partner[e];
            const Vec3 separation = xi - partners.position[j];
            const double distanceSquared = separation.squaredNorm();
            const double radiusSum = row.radius + partners.radius[j];
            const bool touching = distanceSquared < radiusSum * radiusSum;
            pairTouching[e] = touching ? 1 : 0;
            if (!touching) {
                if constexpr (Friction) {
                    forgetSpring(spring[e]);
                }
                continue;
            }
            appendPair<Friction>(block, partners, species, commonLaw, row, j, e, separation, reducedMass[e],
                                 spring[e]);
            if (block.full()) {
                storeBlock();
            }
        }
    }
    storeBlock();
}

// 2a. Each particle of [begin, incomingEnd) starts from m g plus the buffered contributions of
// the rows below `begin` (the pairs of 1.), in the order of those rows.
template <bool Friction>
void InteractionHandler::startForcesWithCrossingPairs(ParticleHandler& particles, const Vec3& gravity,
                                                      std::int64_t begin, std::int64_t incomingEnd) {
    const Vec3* const pairForce = pairForce_.data();
    const Vec3* const pairTorqueOnSecond = pairTorqueOnSecond_.data();
    const std::uint8_t* const pairTouching = pairTouching_.data();
    const std::uint32_t* const incomingStart = incomingStart_.data();
    const std::uint32_t* const incomingPair = incomingPair_.data();
    const std::uint32_t* const incomingRow = incomingRow_.data();
    // [begin, incomingEnd) lies in one range, so on one side of the arrays' gap.
    Vec3* const force =
        particles.force.segment(static_cast<std::size_t>(begin), static_cast<std::size_t>(incomingEnd));
    Vec3* const torque =
        particles.torque.segment(static_cast<std::size_t>(begin), static_cast<std::size_t>(incomingEnd));
    for (std::int64_t row = begin; row < incomingEnd; ++row) {
        const auto p = static_cast<std::uint32_t>(row);
        Vec3 sum = particles.mass[p] * gravity;
        Vec3 torqueSum = Vec3::Zero();
        for (std::uint32_t k = incomingStart[p]; k < incomingStart[p + 1] && incomingRow[k] < begin; ++k) {
            const std::uint32_t e = incomingPair[k];
            if (pairTouching[e]) {
                sum -= pairForce[e];
                if constexpr (Friction) {
                    torqueSum += pairTorqueOnSecond[e];
                }
            }
        }
        force[p] = sum;
        torque[p] = torqueSum;
    }
}

// 2b-2c. The rows of one chunk [chunkBegin, chunkEnd) of a range, then the chunk's wall contacts,
// wall by wall; its forces are then final. Pairs whose partner lies at or beyond `bufferedFrom`
// (a later range's, or paired steps' boundary rows) take their results from the buffers, in row
// order; `waitForBuffers` is called before row `waitRow`, the first that can have such pairs.
// Gravity is set from `withGravity` on, up to the reach beyond the chunk and below `bufferedFrom`.
template <bool Friction>
void InteractionHandler::computeChunkOfRange(ParticleHandler& particles, const WallHandler& walls,
                                             const SpeciesHandler& species, const Vec3& gravity,
                                             double timeStep, unsigned team, std::int64_t chunkBegin,
                                             std::int64_t chunkEnd, std::int64_t bufferedFrom,
                                             std::int64_t waitRow, std::int64_t& withGravity,
                                             const std::function<void()>& waitForBuffers) {
    const auto [rowStart, partner, spring, reducedMass, commonLaw] = rowLoopArrays(species);
    // The chunk's rows, their partners below bufferedFrom and the particles given gravity lie in
    // this thread's range, on one side of the arrays' gap (ParticleSide.h).
    const ParticleSide side =
        particleSide(particles, static_cast<std::size_t>(chunkBegin), static_cast<std::size_t>(chunkEnd));
    const Vec3* const position = side.position;
    const double* const radius = side.radius;
    const Vec3* const pairForce = pairForce_.data();
    const Vec3* const pairTorqueOnFirst = pairTorqueOnFirst_.data();
    const std::uint8_t* const pairTouching = pairTouching_.data();
    Vec3* const force = side.force;
    Vec3* const torque = side.torque;
    PairContactBlock& block = scratch_[team].pairs;
    const auto reach = static_cast<std::int64_t>(pairs_.longestReach);

    // A buffered pair takes a slot too, so that the block adds everything to i in row order; its
    // results are copied in after the block is evaluated.
    std::size_t bufferedSlots[PairContactBlock::capacity];
    std::size_t bufferedCount = 0;
    auto addBlock = [&]() {
        if (block.count == 0) {
            return;
        }
        evaluatePairBlock(block, commonLaw, Friction, timeStep);
        for (std::size_t b = 0; b < bufferedCount; ++b) {
            const std::size_t k = bufferedSlots[b];
            const std::uint32_t e = block.entry[k];
            block.forceX[k] = pairForce[e].x();
            block.forceY[k] = pairForce[e].y();
            block.forceZ[k] = pairForce[e].z();
            if constexpr (Friction) {
                block.torqueIX[k] = pairTorqueOnFirst[e].x();
                block.torqueIY[k] = pairTorqueOnFirst[e].y();
                block.torqueIZ[k] = pairTorqueOnFirst[e].z();
                block.springX[k] = spring[e].x(); // already advanced in 1.
                block.springY[k] = spring[e].y();
                block.springZ[k] = spring[e].z();
            }
        }
        bufferedCount = 0;
        addPairBlock<Friction, true>(block, side, spring);
    };
    block.count = 0;
    for (const std::int64_t reached = std::min(bufferedFrom, chunkEnd + reach); withGravity < reached;
         ++withGravity) {
        const auto p = static_cast<std::uint32_t>(withGravity);
        force[p] = side.mass[p] * gravity;
        torque[p].setZero();
    }
    // With the branch-free pair loop, the rows below waitRow, whose partners all lie below
    // bufferedFrom, take the serial one (InteractionHandler.cpp); the rest buffer, below.
    const std::int64_t plainEnd =
        activePairLoop_ == PairLoop::branchFree ? std::clamp(waitRow, chunkBegin, chunkEnd) : chunkBegin;
    computePairForcesBranchFree<Friction>(particles, species, timeStep,
                                          static_cast<std::uint32_t>(chunkBegin),
                                          static_cast<std::uint32_t>(plainEnd), block);
    for (std::int64_t index = plainEnd; index < chunkEnd; ++index) {
        if (index == waitRow) {
            waitForBuffers();
        }
        const auto i = static_cast<std::uint32_t>(index);
        const Vec3 xi = position[i];
        const RowParticle row(side, i);
        for (std::uint32_t e = rowStart[i]; e < rowStart[i + 1]; ++e) {
            const std::uint32_t j = partner[e];
            if (j >= bufferedFrom) {
                if (pairTouching[e]) {
                    // Any inputs will do for this slot's lanes: its results are replaced.
                    stagePair(block, i, j, e, Vec3(1, 0, 0));
                    if (commonLaw == nullptr) {
                        block.law.laws[block.count] =
                            &species.pairLaw(particles.species[i], particles.species[j]);
                    }
                    block.updatesPartner[block.count] = 0;
                    bufferedSlots[bufferedCount++] = block.count++;
                    if (block.full()) {
                        addBlock();
                    }
                }
                continue;
            }
            const Vec3 separation = xi - position[j];
            const double distanceSquared = separation.squaredNorm();
            const double radiusSum = row.radius + radius[j];
            if (distanceSquared >= radiusSum * radiusSum) {
                if constexpr (Friction) {
                    forgetSpring(spring[e]);
                }
                continue;
            }
            block.updatesPartner[block.count] = 1;
            appendPair<Friction>(block, side, species, commonLaw, row, j, e, separation, reducedMass[e],
                                 spring[e]);
            if (block.full()) {
                addBlock();
            }
        }
    }
    addBlock();
    computeWallForcesOfRange<Friction>(particles, walls, species, timeStep,
                                       static_cast<std::uint32_t>(chunkBegin),
                                       static_cast<std::uint32_t>(chunkEnd), scratch_[team].walls);
}

// The work of one thread in one step, 1.-3. of the file comment. It runs as the caller's
// thread-team job and waits for the other threads only through their signals.
template <bool Friction>
void InteractionHandler::computeForcesOfRange(ParticleHandler& particles, WallHandler& walls,
                                              const SpeciesHandler& species, const Vec3& gravity,
                                              double timeStep, unsigned team,
                                              const ParticleRangeAction& afterForces,
                                              const ThreadStepEnds& ends) {
    // The balancer is given this thread's work from here on, without its wait in 2b.
    const double workStart = wallClockSeconds();
    const std::vector<std::int64_t>& ranges = balancer_.currentRanges();
    const auto teams = static_cast<unsigned>(ranges.size() - 1);
    const std::uint64_t pass = forcePass_;
    const std::int64_t begin = ranges[team];
    const std::int64_t end = ranges[team + 1];
    const auto reach = static_cast<std::int64_t>(pairs_.longestReach);
    DisplacementCheck nextMoved; // the next step's move, if done here (ends.kickAndMoveAhead)

    storeCrossingPairs<Friction>(particles, species, timeStep, begin, end, scratch_[team].pairs);
    crossingReady_[team].raise(pass);
    // Only the particles within the list's longest reach above the range's start can have
    // crossing contributions.
    const std::int64_t incomingEnd = begin == 0 ? begin : std::min(end, begin + reach);
    startForcesWithCrossingPairs<Friction>(particles, gravity, begin, incomingEnd);

    // The rows from waitRow on can have partners in later ranges: before them, this thread waits
    // for those ranges' crossing pairs (the time waited is not this range's work).
    const std::int64_t waitRow = std::max(begin, end - reach);
    double waited = 0.0;
    const std::function<void()> waitForLaterRanges = [&]() {
        const double waitStart = wallClockSeconds();
        for (unsigned later = team + 1; later < teams && ranges[later] < end + reach; ++later) {
            crossingReady_[later].waitFor(pass);
        }
        waited = wallClockSeconds() - waitStart;
    };
    // In chunks, as on one thread (InteractionHandler.cpp): a chunk's rows, then its wall contacts
    // and its kick. The rows from incomingEnd on get gravity just ahead of the rows that can reach
    // them, unless every particle's m g and zero torque are set already: by the last step's loop,
    // moving ahead (kickAndStartNextStepParticleRange), or by this step's moves
    // (DisplacementCheck::forcesStarted).
    std::int64_t withGravity = ends.forcesStarted ? end : incomingEnd;
    bool wallTotalsAdded = !ends.sumWallTotals; // 3., below
    for (std::int64_t chunkBegin = begin; chunkBegin < end; chunkBegin += forceChunk_) {
        const std::int64_t chunkEnd = std::min<std::int64_t>(end, chunkBegin + forceChunk_);
        computeChunkOfRange<Friction>(particles, walls, species, gravity, timeStep, team, chunkBegin,
                                      chunkEnd, end, waitRow, withGravity, waitForLaterRanges);
        // 3. for the first range, whose totals wait for no other: before its last kick, so that
        // the next range need not wait for that kick's stores too.
        if (team == 0 && chunkEnd == end && !wallTotalsAdded) {
            addWallBlocksToRunningTotals(team, begin, end, pass);
            wallTotalsAdded = true;
        }
        // Then the second half kick, or in a quiet job also the next step's first half kick and
        // drift: no other thread reads the chunk's particles any more (the rows that the later
        // ranges' crossing pairs read lie at or beyond waitRow, whose wait has passed).
        if (ends.kickAndMoveAhead) {
            nextMoved.include((*ends.kickAndMoveAhead)(static_cast<std::size_t>(chunkBegin),
                                                       static_cast<std::size_t>(chunkEnd), nullptr));
        } else if (afterForces) {
            afterForces(static_cast<std::size_t>(chunkBegin), static_cast<std::size_t>(chunkEnd));
        }
    }
    if (waitRow == end) {
        waitForLaterRanges(); // an empty range
    }
    if (ends.kickAndMoveAhead) {
        scratch_[team].moved[1 - ends.parity] = nextMoved;
    }
    balancer_.record(team, wallClockSeconds() - workStart - waited);
    // 3. This range's wall sums onto the lower ranges' (its wait is not this range's work), unless
    // nothing reads this step's or the first range did so above.
    if (!wallTotalsAdded) {
        addWallBlocksToRunningTotals(team, begin, end, pass);
    }
}

template void InteractionHandler::storeCrossingPairs<true>(ParticleHandler&, const SpeciesHandler&, double,
                                                           std::int64_t, std::int64_t, PairContactBlock&);
template void InteractionHandler::storeCrossingPairs<false>(ParticleHandler&, const SpeciesHandler&, double,
                                                            std::int64_t, std::int64_t, PairContactBlock&);
template void InteractionHandler::startForcesWithCrossingPairs<true>(ParticleHandler&, const Vec3&,
                                                                     std::int64_t, std::int64_t);
template void InteractionHandler::startForcesWithCrossingPairs<false>(ParticleHandler&, const Vec3&,
                                                                      std::int64_t, std::int64_t);
template void InteractionHandler::computeChunkOfRange<true>(ParticleHandler&, const WallHandler&,
                                                            const SpeciesHandler&, const Vec3&, double,
                                                            unsigned, std::int64_t, std::int64_t,
                                                            std::int64_t, std::int64_t, std::int64_t&,
                                                            const std::function<void()>&);
template void InteractionHandler::computeChunkOfRange<false>(ParticleHandler&, const WallHandler&,
                                                             const SpeciesHandler&, const Vec3&, double,
                                                             unsigned, std::int64_t, std::int64_t,
                                                             std::int64_t, std::int64_t, std::int64_t&,
                                                             const std::function<void()>&);
template void InteractionHandler::computeForcesOfRange<true>(ParticleHandler&, WallHandler&,
                                                             const SpeciesHandler&, const Vec3&, double,
                                                             unsigned, const ParticleRangeAction&,
                                                             const ThreadStepEnds&);
template void InteractionHandler::computeForcesOfRange<false>(ParticleHandler&, WallHandler&,
                                                              const SpeciesHandler&, const Vec3&, double,
                                                              unsigned, const ParticleRangeAction&,
                                                              const ThreadStepEnds&);
template void InteractionHandler::computeForcesInParallel<true>(ParticleHandler&, WallHandler&,
                                                                const SpeciesHandler&, const Vec3&, double,
                                                                bool, const ParticleRangeMove*,
                                                                const ParticleRangeAction&, std::uint64_t,
                                                                const StepBoundary*,
                                                                const ParticleRangeMove*);
template void InteractionHandler::computeForcesInParallel<false>(ParticleHandler&, WallHandler&,
                                                                 const SpeciesHandler&, const Vec3&, double,
                                                                 bool, const ParticleRangeMove*,
                                                                 const ParticleRangeAction&, std::uint64_t,
                                                                 const StepBoundary*,
                                                                 const ParticleRangeMove*);

} // namespace janssen
