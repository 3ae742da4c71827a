// Paired steps: two time steps in one pass over the particles (one thread, quiet stretches).
//
// In a quiet stretch each step's force loop ends every chunk with that step's second half kick,
// the next step's first half kick and drift and the next step's m g (computeForcesInChunks). A
// row adds forces only to its own particle and to higher-numbered partners, at most the lists'
// reach beyond it. So once the first step has finished chunk c, every particle up to the end of
// chunk c is ready for the next step, and the next step can already take the rows of chunk
// c - lag, lag chunks covering the reach: their partners lie in finished chunks, and no later row
// of the first step reads them, since its partners lie above it. The second step trails the first
// by those few chunks and finds their data still in the cache, so a wide bed streams its data
// from main memory once per two steps (PerformanceLog.md, seventh session).
//
// Every force is the same sum in the same order as in single steps, and every spring advances in
// the same order, so the bits are the same, provided the second step uses the lists single steps
// would: no renumbering, no wall motion (the caller's nextStepStill) and no rebuild. Single steps
// decide on a rebuild after the move, from the displacement bound grown by the drift's largest
// speed, which here is known only once the first step's pass is over. The steps are therefore
// paired only where the lists hold by a wide margin (listsHoldForNextStep), and the second step's
// decision is checked afterwards: were the lists stale, single steps would have measured and
// perhaps rebuilt, which the pair can no longer do, so it throws NumericalInstability.

#include "Interactions/InteractionHandler.h"
#include "Interactions/NumericalInstability.h"
#include "Interactions/PairedChunkOrder.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace janssen {

bool InteractionHandler::listsHoldForNextStep(const ParticleHandler& particles, const WallHandler& walls,
                                              const DisplacementBound& bound, const DisplacementCheck& moved,
                                              double timeStep) const {
    // The bound as it stands for this step, plus a next drift pairedSpeedFactor_ times as far as
    // this one and a share of the skin besides.
    const double lastDrift = timeStep * std::sqrt(moved.maxSpeedSquared);
    const double expected =
        std::sqrt(bound.squared()) + pairedSpeedFactor_ * lastDrift + pairedSkinFraction_ * skin_;
    return std::isfinite(expected) && !listsStale(particles, walls, expected * expected);
}

void InteractionHandler::computePairedSteps(ParticleHandler& particles, WallHandler& walls,
                                            const SpeciesHandler& species, double timeStep,
                                            const ParticleRangeMove& kickAndMoveAhead) {
    DisplacementCheck movedSecond; // the second step's move, done in the first step's pass
    DisplacementCheck movedThird;  // the move of the step after the pair, done in the second's
    if (species.anyFriction()) {
        computePairedStepsInChunks<true>(particles, walls, species, timeStep, kickAndMoveAhead, movedSecond,
                                         movedThird);
    } else {
        computePairedStepsInChunks<false>(particles, walls, species, timeStep, kickAndMoveAhead, movedSecond,
                                          movedThird);
    }
    ++pairedStepCount_;
    movedAhead_ = movedThird;
    gravitySetAhead_ = true;
    decideOnSecondStepOfPair(particles, walls, scratch_.front().displacementBound, movedSecond, timeStep);
}

void InteractionHandler::decideOnSecondStepOfPair(const ParticleHandler& particles, const WallHandler& walls,
                                                  DisplacementBound& bound,
                                                  const DisplacementCheck& movedSecond,
                                                  double timeStep) const {
    // As single steps decide (moveAndUpdateLists), but a pair can no longer rebuild.
    if (movedSecond.nonFinite) {
        throw NumericalInstability("a particle position became non-finite (NaN or infinite)");
    }
    if (listsStale(particles, walls, displacementToDecideOn(bound, movedSecond, false, timeStep))) {
        std::ostringstream message;
        message << "paired quiet steps: the neighbour lists went stale for the second step of a pair (a "
                   "particle drifted "
                << timeStep * std::sqrt(movedSecond.maxSpeedSquared)
                << " m in one step, beyond the margin of " << pairedSpeedFactor_
                << " times the step before plus " << pairedSkinFraction_
                << " of the skin); its contacts cannot be trusted. Take single steps (DPMBase::timeStep) or "
                   "switch paired steps off for such a scene";
        throw NumericalInstability(message.str());
    }
}

template <bool Friction>
void InteractionHandler::computePairedStepsInChunks(ParticleHandler& particles, WallHandler& walls,
                                                    const SpeciesHandler& species, double timeStep,
                                                    const ParticleRangeMove& kickAndMoveAhead,
                                                    DisplacementCheck& movedSecond,
                                                    DisplacementCheck& movedThird) {
    const auto n = static_cast<std::uint32_t>(particles.size());
    wallSums_.resize(walls.size());
    for (WallBlockSums& sums : wallSums_) {
        sums.resize(n);
    }
    // The last loop moved ahead, so the first step's m g is set (the pair's caller requires it).
    gravitySetAhead_ = false;
    const std::int64_t chunks = (std::int64_t{n} + forceChunk_ - 1) / forceChunk_;
    // Each chunk's wall sums are those of the step that did it last, so the second step's at the end.
    forEachChunkOfPairedSteps(
        chunks, pairedStepsLag(pairs_.longestReach, forceChunk_), [&](int step, std::int64_t chunk) {
            const auto begin = static_cast<std::uint32_t>(chunk * forceChunk_);
            const std::uint32_t end = std::min(n, begin + forceChunk_);
            computeChunkForces<Friction>(particles, walls, species, timeStep, begin, end);
            (step == 0 ? movedSecond : movedThird).include(kickAndMoveAhead(begin, end, nullptr));
        });
    sumWallForces(walls);
}

} // namespace janssen
