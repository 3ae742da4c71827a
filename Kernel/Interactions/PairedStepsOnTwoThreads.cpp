// Paired steps on two threads: two time steps of a quiet job in one pass over each thread's range,
// the same bits as single steps.
//
// One thread pairs its steps by letting the second trail the first by the lists' reach
// (PairedSteps.cpp). Two threads split the particles at `split`: member 0 owns [0, split), the
// worker [split, n), and in a single step the worker evaluates the crossing pairs (rows below split,
// partners above) into buffers (ParallelForces.cpp). For the worker's second step those crossing
// pairs need member 0's top rows in their second step's state, which member 0's own order of
// work would give only at the end of its first pass. So member 0 splits its range once more, at
// `top`, a block start at least the reach below split:
//  - T = [top, split), the rows the worker's crossing pairs read, and
//  - R = [0, top), whose pairs into T are buffered like crossing pairs, by member 0 itself.
// Then, in one pass each:
//  member 0: R's pairs into T for step 1; T's step 1 (m g and those buffered pairs, its rows, the
//            worker's crossing pairs for its rows, its walls, its kick and next move); raises
//            boundaryRowsMoved_; R's steps 1 and 2 paired as on one thread, with R's pairs into T
//            for step 2 evaluated right after R's first step ends; T's step 2 last.
//  worker:   its crossing pairs for step 1; its steps 1 and 2 paired as on one thread; just
//            before its second step's first chunk (its first step then covers the reach above
//            split), it waits for boundaryRowsMoved_ and evaluates its crossing pairs for step 2.
// Every particle's force is then the same sum in the same order as in single steps: m g, the
// contributions of lower rows (buffered where the lower row is in another part, in row order),
// its row (buffered partners in row order too), its walls. Each buffer is read for step 1 before
// step 2 overwrites it: T's step 1 reads the worker's, before boundaryRowsMoved_; R's step 1 and
// T's step 1 read R's pairs into T, before R's first step ends. And no particle is kicked while
// another part still reads its step-1 state: the worker reads T's rows within the reach of split,
// which member 0 kicks only after that crossing pass (its waits, as in single steps); member 0
// reads none of the worker's particles, and R's pairs read T only where they are evaluated.
//
// The pair is taken where single steps would reuse the lists for the second step by the margin
// of listsHoldForNextStep, as on one thread; the second step's move is decided on at the next
// step's barrier (ParallelForces.cpp, stepOnThread), which stops the run if those lists were stale.
// The pair's walls add no totals: pairs are taken only where nothing reads the wall forces
// between steps, and never as a job's last step, where the totals are added.

#include "Interactions/InteractionHandler.h"
#include "Interactions/PairedChunkOrder.h"
#include "Parallel/WallClock.h"

#include <algorithm>
#include <functional>

namespace janssen {

template <bool Friction>
void InteractionHandler::computePairedStepsOfRange(ParticleHandler& particles, WallHandler& walls,
                                                   const SpeciesHandler& species, const Vec3& gravity,
                                                   double timeStep, unsigned team,
                                                   const ThreadStepEnds& ends) {
    const double workStart = wallClockSeconds();
    const std::vector<std::int64_t>& ranges = balancer_.currentRanges();
    const std::int64_t split = ranges[1];
    const std::int64_t count = ranges[2];
    const std::uint64_t firstPass = forcePass_;
    const std::uint64_t secondPass = forcePass_ + 1;
    const auto reach = static_cast<std::int64_t>(pairs_.longestReach);
    const auto chunk = static_cast<std::int64_t>(forceChunk_);
    const std::int64_t lag = pairedStepsLag(reach, chunk);
    const ParticleRangeMove& kickAndMoveAhead = *ends.kickAndMoveAhead;
    DisplacementCheck movedSecond; // the second step's move, done in the first step's pass
    DisplacementCheck movedThird;  // the move of the step after the pair
    double waited = 0.0;
    auto waitFor = [&](const PassSignal& signal, std::uint64_t pass) {
        const double waitStart = wallClockSeconds();
        signal.waitFor(pass);
        waited += wallClockSeconds() - waitStart;
    };
    const std::function<void()> noWait = [] {};
    // One chunk of one step: its rows (partners from bufferedFrom on from the buffers), its walls,
    // its kick and the next step's move. Both steps start moved ahead, with every m g set.
    auto stepChunk = [&](std::int64_t chunkBegin, std::int64_t chunkEnd, std::int64_t bufferedFrom,
                         std::int64_t waitRow, const std::function<void()>& wait, DisplacementCheck& moved) {
        std::int64_t withGravity = bufferedFrom;
        computeChunkOfRange<Friction>(particles, walls, species, gravity, timeStep, team, chunkBegin,
                                      chunkEnd, bufferedFrom, waitRow, withGravity, wait);
        moved.include(kickAndMoveAhead(static_cast<std::size_t>(chunkBegin),
                                       static_cast<std::size_t>(chunkEnd), nullptr));
    };
    // The two steps of [begin, end) in one pass, the second trailing the first by lag chunks (as
    // on one thread). afterFirstStep runs right after the first step's last chunk, beforeSecondStep
    // right before the second step's first chunk, each once, also for an empty range.
    auto pairedRange = [&](std::int64_t begin, std::int64_t end, std::int64_t bufferedFrom,
                           const std::function<void()>& afterFirstStep,
                           const std::function<void()>& beforeSecondStep) {
        const std::int64_t chunks = (end - begin + chunk - 1) / chunk;
        const std::int64_t waitRow = std::max(begin, bufferedFrom - reach);
        bool firstDone = false;
        bool secondStarted = false;
        forEachChunkOfPairedSteps(chunks, lag, [&](int step, std::int64_t index) {
            if (step == 1 && !secondStarted) {
                beforeSecondStep();
                secondStarted = true;
            }
            const std::int64_t chunkBegin = begin + index * chunk;
            stepChunk(chunkBegin, std::min(end, chunkBegin + chunk), bufferedFrom, waitRow, noWait,
                      step == 0 ? movedSecond : movedThird);
            if (step == 0 && index + 1 == chunks) {
                afterFirstStep();
                firstDone = true;
            }
        });
        if (!firstDone) {
            afterFirstStep();
        }
        if (!secondStarted) {
            beforeSecondStep();
        }
    };

    PairContactBlock& block = scratch_[team].pairs;
    if (team == 0) {
        const std::int64_t top = std::max<std::int64_t>(0, split - reach) / ThreadRangeBalancer::alignment *
                                 ThreadRangeBalancer::alignment;
        // One step of T: m g and R's buffered pairs, its rows (the worker's crossing pairs from
        // the buffers, waited for before the first row that can have any), walls, kick.
        auto stepOfTop = [&](std::uint64_t pass, DisplacementCheck& moved) {
            startForcesWithCrossingPairs<Friction>(particles, gravity, top,
                                                   top == 0 ? top : std::min(split, top + reach));
            const std::int64_t waitRow = std::max(top, split - reach);
            const std::function<void()> waitForWorker = [&] { waitFor(crossingReady_[1], pass); };
            for (std::int64_t chunkBegin = top; chunkBegin < split; chunkBegin += chunk) {
                stepChunk(chunkBegin, std::min(split, chunkBegin + chunk), split, waitRow, waitForWorker,
                          moved);
            }
            if (waitRow == split) {
                waitForWorker(); // T is empty: its buffers must still be read before they change
            }
        };
        storeCrossingPairs<Friction>(particles, species, timeStep, top, split, block);
        stepOfTop(firstPass, movedSecond);
        boundaryRowsMoved_.raise(firstPass);
        pairedRange(
            0, top, top,
            [&] { storeCrossingPairs<Friction>(particles, species, timeStep, top, split, block); }, noWait);
        stepOfTop(secondPass, movedThird);
    } else {
        const std::int64_t incomingEnd = split == 0 ? split : std::min(count, split + reach);
        storeCrossingPairs<Friction>(particles, species, timeStep, split, count, block);
        crossingReady_[1].raise(firstPass);
        startForcesWithCrossingPairs<Friction>(particles, gravity, split, incomingEnd);
        pairedRange(split, count, count, noWait, [&] {
            waitFor(boundaryRowsMoved_, firstPass);
            storeCrossingPairs<Friction>(particles, species, timeStep, split, count, block);
            crossingReady_[1].raise(secondPass);
            startForcesWithCrossingPairs<Friction>(particles, gravity, split, incomingEnd);
        });
    }
    scratch_[team].moved[2] = movedSecond;
    scratch_[team].moved[ends.parity] = movedThird;
    // Half the pair's work for each of its steps (the balancer takes a speed per step).
    const double perStep = 0.5 * (wallClockSeconds() - workStart - waited);
    balancer_.record(team, perStep);
    balancer_.record(team, perStep);
}

template void InteractionHandler::computePairedStepsOfRange<true>(ParticleHandler&, WallHandler&,
                                                                  const SpeciesHandler&, const Vec3&, double,
                                                                  unsigned, const ThreadStepEnds&);
template void InteractionHandler::computePairedStepsOfRange<false>(ParticleHandler&, WallHandler&,
                                                                   const SpeciesHandler&, const Vec3&, double,
                                                                   unsigned, const ThreadStepEnds&);

} // namespace janssen
