#include "Interactions/InteractionHandler.h"

#include "Interactions/ContactBlocks.h"
#include "Interactions/NumericalInstability.h"
#include "Math/Headroom.h"
#include "Parallel/WallClock.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace janssen {

namespace {

bool bySpringKey(const StoredSpring& a, const StoredSpring& b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
}

/// Walks a sorted list of stored springs alongside a list being built in the same order and hands
/// out the spring of each key that is found (zero otherwise).
class SpringMerger {
public:
    explicit SpringMerger(const std::vector<StoredSpring>& sorted) : sorted_(sorted) {}
    Vec3 take(std::uint32_t first, std::uint32_t second) {
        const StoredSpring key{first, second, Vec3::Zero()};
        while (next_ < sorted_.size() && bySpringKey(sorted_[next_], key)) {
            ++next_;
        }
        if (next_ < sorted_.size() && sorted_[next_].first == first && sorted_[next_].second == second) {
            return sorted_[next_++].spring;
        }
        return Vec3::Zero();
    }

private:
    const std::vector<StoredSpring>& sorted_;
    std::size_t next_ = 0;
};

/// Evaluates and adds a block of touching pairs (ContactBlocks.h), then empties it. `commonLaw`:
/// as for evaluatePairBlock.
template <bool Friction>
void evaluatePairs(PairContactBlock& block, const LinearViscoelasticFrictionLaw* commonLaw,
                   const ParticleSide& side, double timeStep, Vec3* springs) {
    if (block.count == 0) {
        return;
    }
    evaluatePairBlock(block, commonLaw, Friction, timeStep);
    addPairBlock<Friction>(block, side, springs);
}

} // namespace

void InteractionHandler::setSkinFraction(double fraction) {
    if (!(fraction > 0.0) || !std::isfinite(fraction)) {
        throw std::invalid_argument("the Verlet skin fraction must be positive and finite, got " +
                                    std::to_string(fraction));
    }
    skinFraction_ = fraction;
    valid_ = false;
}

void InteractionHandler::sortParticlesByCell(ParticleHandler& particles) {
    if (particles.empty()) {
        return;
    }
    // Cells of the default skin's width whatever skin the lists use, so that the skin changes no
    // particle's number and hence no bit of the trajectory (the order of the force sums).
    const double maxDiameter = 2.0 * particles.maxRadius();
    LinkedCellGrid grid;
    grid.build(particles.position, maxDiameter + defaultSkinFraction * maxDiameter + 1e-12);
    const std::vector<std::uint32_t> newToOld = grid.particlesByCell();
    // A bed at rest keeps its order: then there is nothing to renumber and the lists stay valid.
    bool unchanged = true;
    for (std::size_t k = 0; k < newToOld.size() && unchanged; ++k) {
        unchanged = newToOld[k] == k;
    }
    if (unchanged) {
        return;
    }
    std::vector<StoredSpring> pairs = pairSprings();
    std::vector<StoredSpring> wallContacts = wallSprings();
    pairs.insert(pairs.end(), pendingPairSprings_.begin(), pendingPairSprings_.end());
    wallContacts.insert(wallContacts.end(), pendingWallSprings_.begin(), pendingWallSprings_.end());

    std::vector<std::uint32_t> oldToNew(newToOld.size());
    for (std::size_t k = 0; k < newToOld.size(); ++k) {
        oldToNew[newToOld[k]] = static_cast<std::uint32_t>(k);
    }
    particles.permute(newToOld);
    for (StoredSpring& spring : pairs) {
        spring.first = oldToNew[spring.first];
        spring.second = oldToNew[spring.second];
    }
    for (StoredSpring& spring : wallContacts) {
        spring.second = oldToNew[spring.second];
    }
    restoreSprings(std::move(pairs), std::move(wallContacts));
}

bool InteractionHandler::rebuildIfNeeded(const ParticleHandler& particles, const WallHandler& walls) {
    if (positionsAtLastBuild(particles.size()) == nullptr) {
        rebuild(particles, walls);
        return true;
    }
    return rebuildIfNeeded(particles, walls, measureDisplacementSquared(particles));
}

double InteractionHandler::measureDisplacementSquared(const ParticleHandler& particles) {
    // Outside the moves (which measure the displacements while they drift), so one thread.
    const GappedArray<Vec3>* const positionAtBuild = positionsAtLastBuild(particles.size());
    if (positionAtBuild == nullptr) {
        return 0.0; // the lists are stale whatever the displacements
    }
    ++displacementMeasurements_;
    double maxDisplacementSquared = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double displacementSquared = (particles.position[i] - (*positionAtBuild)[i]).squaredNorm();
        // NaN fails every comparison, so test for "not below" rather than "above", and test each
        // value: std::max(a, NaN) returns a, so the maximum would drop a NaN.
        if (!(displacementSquared < 1e300)) {
            throw NumericalInstability("a particle position became non-finite (NaN or infinite)");
        }
        maxDisplacementSquared = std::max(maxDisplacementSquared, displacementSquared);
    }
    return maxDisplacementSquared;
}

double InteractionHandler::displacementToDecideOn(DisplacementBound& bound, const DisplacementCheck& moved,
                                                  bool measured, double timeStep) const {
    if (measured) {
        bound.reset(moved.maxSquared, driftRounding_);
        return moved.maxSquared;
    }
    bound.grow(moved.maxSpeedSquared, timeStep);
    return bound.squared();
}

bool InteractionHandler::listsStale(const ParticleHandler& particles, const WallHandler& walls,
                                    double maxDisplacementSquared) const {
    if (positionsAtLastBuild(particles.size()) == nullptr || wallOffsetAtBuild_.size() != walls.size()) {
        return true;
    }
    const double halfSkin = 0.5 * skin_;
    if (maxDisplacementSquared > halfSkin * halfSkin) {
        return true;
    }
    const double maxDisplacement = std::sqrt(maxDisplacementSquared);
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const double offset = walls[w].normal().dot(walls[w].origin());
        if (std::abs(offset - wallOffsetAtBuild_[w]) + maxDisplacement > skin_) {
            return true;
        }
    }
    return false;
}

bool InteractionHandler::rebuildIfNeeded(const ParticleHandler& particles, const WallHandler& walls,
                                         double maxDisplacementSquared) {
    const bool stale = listsStale(particles, walls, maxDisplacementSquared);
    if (stale) {
        rebuild(particles, walls);
    }
    return stale;
}

void InteractionHandler::rebuild(const ParticleHandler& particles, const WallHandler& walls) {
    double largestCoordinate = 0.0;
    for (const Vec3& x : particles.position) {
        if (!x.allFinite()) {
            throw NumericalInstability("a particle position became non-finite (NaN or infinite)");
        }
        largestCoordinate = std::max(largestCoordinate, x.cwiseAbs().maxCoeff());
    }
    const double maxDiameter = 2.0 * particles.maxRadius();
    skin_ = requestedSkin_ > 0.0 ? requestedSkin_ : skinFraction_ * (maxDiameter > 0.0 ? maxDiameter : 1.0);

    // Collect every spring that must survive: those in the current lists (particles are only ever
    // appended, so their indices stay valid) and any restored from a file.
    std::vector<StoredSpring> carriedPairs = pairSprings();
    std::vector<StoredSpring> carriedWalls = wallSprings();
    carriedPairs.insert(carriedPairs.end(), pendingPairSprings_.begin(), pendingPairSprings_.end());
    carriedWalls.insert(carriedWalls.end(), pendingWallSprings_.begin(), pendingWallSprings_.end());
    pendingPairSprings_.clear();
    pendingWallSprings_.clear();
    std::sort(carriedPairs.begin(), carriedPairs.end(), bySpringKey);
    std::sort(carriedWalls.begin(), carriedWalls.end(), bySpringKey);

    rebuildPairs(particles, carriedPairs);
    rebuildWalls(particles, walls, carriedWalls);
    if (threads_ > 1) {
        buildIncomingIndex(particles.size());
    }

    positionAtBuild_ = particles.position;
    // x + dt v is rounded to half an ulp of each coordinate, which stays below the largest one
    // at the build plus the skin until the next build: four epsilons of that are ample.
    driftRounding_ = 4.0 * std::numeric_limits<double>::epsilon() * (largestCoordinate + skin_);
    wallOffsetAtBuild_.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        wallOffsetAtBuild_[w] = walls[w].normal().dot(walls[w].origin());
    }
    valid_ = true;
    ++rebuildCount_;
}

void InteractionHandler::rebuildPairs(const ParticleHandler& particles, std::vector<StoredSpring>& carried) {
    const std::size_t n = particles.size();
    const double maxDiameter = 2.0 * particles.maxRadius();
    grid_.build(particles.position, std::max(maxDiameter + skin_, 1e-12));

    pairs_.rowStart.assign(n + 1, 0);
    pairs_.partner.clear();
    pairs_.owner.clear();
    pairs_.spring.clear();
    pairs_.reducedMass.clear();
    pairs_.longestReach = 0;
    commonSpecies_.reset();
    if (!particles.species.empty() &&
        std::all_of(particles.species.begin(), particles.species.end(),
                    [&](SpeciesIndex s) { return s == particles.species.front(); })) {
        commonSpecies_ = particles.species.front();
    }
    SpringMerger merger(carried);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& xi = particles.position[i];
        const double ri = particles.radius[i];
        const std::size_t rowBegin = pairs_.partner.size();
        grid_.forEachNearby(xi, [&](std::uint32_t j) {
            if (j <= i) {
                return;
            }
            const double reach = ri + particles.radius[j] + skin_;
            if ((xi - particles.position[j]).squaredNorm() < reach * reach) {
                pairs_.partner.push_back(j);
            }
        });
        std::sort(pairs_.partner.begin() + static_cast<std::ptrdiff_t>(rowBegin), pairs_.partner.end());
        if (pairs_.partner.size() > rowBegin) {
            pairs_.longestReach =
                std::max(pairs_.longestReach, pairs_.partner.back() - static_cast<std::uint32_t>(i));
        }
        for (std::size_t e = rowBegin; e < pairs_.partner.size(); ++e) {
            const std::uint32_t j = pairs_.partner[e];
            pairs_.spring.push_back(merger.take(static_cast<std::uint32_t>(i), j));
            pairs_.reducedMass.push_back(1.0 / (particles.inverseMass[i] + particles.inverseMass[j]));
        }
        pairs_.rowStart[i + 1] = static_cast<std::uint32_t>(pairs_.partner.size());
        pairs_.owner.resize(pairs_.partner.size(), static_cast<std::uint32_t>(i));
    }
    // push_back doubled the arrays' room as they grew; keep an eighth (Math/Headroom.h).
    trimToHeadroom(pairs_.partner);
    trimToHeadroom(pairs_.owner);
    trimToHeadroom(pairs_.spring);
    trimToHeadroom(pairs_.reducedMass);
}

void InteractionHandler::rebuildWalls(const ParticleHandler& particles, const WallHandler& walls,
                                      std::vector<StoredSpring>& carried) {
    wallLists_.resize(walls.size());
    SpringMerger merger(carried);
    for (std::size_t w = 0; w < walls.size(); ++w) {
        WallCandidateList& list = wallLists_[w];
        list.particle.clear();
        list.spring.clear();
        for (std::size_t i = 0; i < particles.size(); ++i) {
            if (walls[w].distance(particles.position[i]) < particles.radius[i] + skin_) {
                list.particle.push_back(static_cast<std::uint32_t>(i));
                list.spring.push_back(
                    merger.take(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(i)));
            }
        }
        trimToHeadroom(list.particle);
        trimToHeadroom(list.spring);
    }
}

namespace {
template <class Vector>
void countArray(InteractionHandler::ArrayBytes& bytes, const Vector& array) {
    bytes.used += array.size() * sizeof(typename Vector::value_type);
    bytes.held += array.capacity() * sizeof(typename Vector::value_type);
}
// An open gap counts as used: it is there by design (Math/GappedArray.h), not room to grow.
template <class T>
void countArray(InteractionHandler::ArrayBytes& bytes, const GappedArray<T>& array) {
    bytes.used += array.storedBytes();
    bytes.held += array.capacityBytes();
}
} // namespace

InteractionHandler::ArrayBytes InteractionHandler::arrayBytes() const {
    ArrayBytes bytes;
    countArray(bytes, pairs_.rowStart);
    countArray(bytes, pairs_.partner);
    countArray(bytes, pairs_.owner);
    countArray(bytes, pairs_.spring);
    countArray(bytes, pairs_.reducedMass);
    for (const WallCandidateList& list : wallLists_) {
        countArray(bytes, list.particle);
        countArray(bytes, list.spring);
    }
    countArray(bytes, positionAtBuild_);
    countArray(bytes, pairForce_);
    countArray(bytes, pairTouching_);
    countArray(bytes, pairTorqueOnFirst_);
    countArray(bytes, pairTorqueOnSecond_);
    countArray(bytes, incomingStart_);
    countArray(bytes, incomingPair_);
    countArray(bytes, incomingRow_);
    return bytes;
}

InteractionHandler::PairLoopTiming InteractionHandler::startPairLoop() {
    activePairLoop_ = pairLoop_.next();
    const double now = wallClockSeconds();
    return {now, rebuildCount_};
}

void InteractionHandler::finishPairLoop(const PairLoopTiming& timing, unsigned steps) {
    const double now = wallClockSeconds();
    for (unsigned k = 0; k < steps; ++k) {
        pairLoop_.record((now - timing.start) / steps, rebuildCount_ != timing.rebuilds);
    }
}

void InteractionHandler::sumWallForces(WallHandler& walls) const {
    // Each wall's total from its block sums (WallBlockSums.h), in block order whatever the threads.
    for (std::size_t w = 0; w < walls.size(); ++w) {
        walls[w].resetForce();
        const WallSum total = wallSums_[w].total();
        walls[w].addForce(total.force, total.torque);
    }
}

void InteractionHandler::computeForces(ParticleHandler& particles, WallHandler& walls,
                                       const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                                       const ParticleRangeAction& afterForces) {
    if (threads_ > 1) {
        computeForcesOnThreads(particles, walls, species, gravity, timeStep, false, nullptr, afterForces);
        return;
    }
    gravitySetAhead_ = false; // no move came first: this loop sets m g itself
    const PairLoopTiming timing = startPairLoop();
    computeForcesOnOneThread(particles, walls, species, gravity, timeStep, afterForces, nullptr);
    finishPairLoop(timing);
}

void InteractionHandler::computeForcesOnOneThread(ParticleHandler& particles, WallHandler& walls,
                                                  const SpeciesHandler& species, const Vec3& gravity,
                                                  double timeStep, const ParticleRangeAction& afterForces,
                                                  const ParticleRangeMove* kickAndMoveAhead) {
    moveParticleGapTo(particles, particles.size());
    if (species.anyFriction()) {
        computeForcesInChunks<true>(particles, walls, species, gravity, timeStep, afterForces,
                                    kickAndMoveAhead);
    } else {
        computeForcesInChunks<false>(particles, walls, species, gravity, timeStep, afterForces,
                                     kickAndMoveAhead);
    }
}

void InteractionHandler::computeForcesOnThreads(ParticleHandler& particles, WallHandler& walls,
                                                const SpeciesHandler& species, const Vec3& gravity,
                                                double timeStep, bool renumber, const ParticleRangeMove* move,
                                                const ParticleRangeAction& afterForces, std::uint64_t steps,
                                                const StepBoundary* boundary,
                                                const ParticleRangeMove* kickAndMoveAhead) {
    gravitySetAhead_ = false; // the parallel loops set m g themselves
    if (species.anyFriction()) {
        computeForcesInParallel<true>(particles, walls, species, gravity, timeStep, renumber, move,
                                      afterForces, steps, boundary, kickAndMoveAhead);
    } else {
        computeForcesInParallel<false>(particles, walls, species, gravity, timeStep, renumber, move,
                                       afterForces, steps, boundary, kickAndMoveAhead);
    }
}

void InteractionHandler::moveAndComputeForces(ParticleHandler& particles, WallHandler& walls,
                                              const SpeciesHandler& species, const Vec3& gravity,
                                              double timeStep, bool renumber, const ParticleRangeMove& move,
                                              const ParticleRangeAction& afterForces,
                                              const ParticleRangeMove* kickAndMoveAhead) {
    if (threads_ > 1) {
        // The step's move and rebuild run in the same job as the forces.
        computeForcesOnThreads(particles, walls, species, gravity, timeStep, renumber, &move, afterForces);
        return;
    }
    moveAndUpdateLists(particles, walls, timeStep, renumber, move);
    const PairLoopTiming timing = startPairLoop();
    computeForcesOnOneThread(particles, walls, species, gravity, timeStep, afterForces, kickAndMoveAhead);
    finishPairLoop(timing);
}

DisplacementCheck InteractionHandler::moveAndUpdateLists(ParticleHandler& particles, const WallHandler& walls,
                                                         double timeStep, bool renumber,
                                                         const ParticleRangeMove& move) {
    moveParticleGapTo(particles, particles.size()); // one thread walks the arrays whole
    // A move done ahead, by the last step's force loop, bounds the displacements from the speeds;
    // a move done here measures them.
    const bool measured = !movedAhead_;
    const DisplacementCheck moved =
        measured ? move(0, particles.size(), positionsAtLastBuild(particles.size())) : *movedAhead_;
    movedAhead_.reset();
    if (moved.nonFinite) {
        throw NumericalInstability("a particle position became non-finite (NaN or infinite)");
    }
    if (measured && moved.forcesStarted) {
        gravitySetAhead_ = true; // the move set m g (a renumbering below carries it along)
    }
    DisplacementBound& bound = scratch_.front().displacementBound;
    double maxDisplacementSquared = displacementToDecideOn(bound, moved, measured, timeStep);
    if (measured) {
        ++displacementMeasurements_;
    } else if (listsStale(particles, walls, maxDisplacementSquared)) {
        maxDisplacementSquared = measureDisplacementSquared(particles);
        bound.reset(maxDisplacementSquared, driftRounding_);
    }
    if (renumber) {
        sortParticlesByCell(particles);
    }
    if (rebuildIfNeeded(particles, walls, maxDisplacementSquared)) {
        bound.reset(0.0, driftRounding_);
    }
    return moved;
}

void InteractionHandler::moveAndComputeForcesForSteps(std::uint64_t steps, ParticleHandler& particles,
                                                      WallHandler& walls, const SpeciesHandler& species,
                                                      const Vec3& gravity, double timeStep, bool renumber,
                                                      const ParticleRangeMove& move,
                                                      const ParticleRangeAction& afterForces,
                                                      const ParticleRangeMove& kickAndMoveAhead,
                                                      const StepBoundary& boundary) {
    if (steps == 0) {
        return;
    }
    if (threads_ > 1) {
        computeForcesOnThreads(particles, walls, species, gravity, timeStep, renumber, &move, afterForces,
                               steps, &boundary, &kickAndMoveAhead);
        return;
    }
    for (std::uint64_t k = 0; k < steps; ++k) {
        if (k > 0) {
            boundary.finishStep();
            renumber = boundary.startStep();
        }
        // Paired steps (PairedSteps.cpp): steps k and k + 1 in one pass. Both must end moved
        // ahead, the next step must leave walls and numbering alone, both must run one loop, and
        // the lists must hold for the next step by the margin.
        const bool mayPair = pairedSteps_ && k + 2 < steps && movedAhead_ && gravitySetAhead_ &&
                             boundary.nextStepStill && boundary.nextStepStill() && pairLoop_.sameLoopFor(2);
        const DisplacementCheck moved = moveAndUpdateLists(particles, walls, timeStep, renumber, move);
        const PairLoopTiming timing = startPairLoop();
        if (mayPair &&
            listsHoldForNextStep(particles, walls, scratch_.front().displacementBound, moved, timeStep)) {
            computePairedSteps(particles, walls, species, timeStep, kickAndMoveAhead);
            finishPairLoop(timing, 2);
            boundary.finishStep();
            boundary.startStep(); // renumbers nothing, as nextStepStill said
            ++k;
        } else {
            computeForcesOnOneThread(particles, walls, species, gravity, timeStep, afterForces,
                                     k + 1 < steps ? &kickAndMoveAhead : nullptr);
            finishPairLoop(timing);
        }
    }
}

void InteractionHandler::setPairedStepsMargin(double speedFactor, double skinFraction) {
    if (!(speedFactor >= 1.0) || !std::isfinite(speedFactor)) {
        throw std::invalid_argument("paired steps: speed factor must be >= 1 and finite, got " +
                                    std::to_string(speedFactor));
    }
    if (!(skinFraction >= 0.0 && skinFraction < 0.5)) {
        throw std::invalid_argument("paired steps: skin fraction must be in [0, 0.5), got " +
                                    std::to_string(skinFraction));
    }
    pairedSpeedFactor_ = speedFactor;
    pairedSkinFraction_ = skinFraction;
}

static_assert(InteractionHandler::defaultForceChunk % wallSumBlock == 0,
              "a chunk's wall contacts fill whole blocks of the wall sums");

void InteractionHandler::setForceChunk(std::uint32_t particles) {
    if (particles == 0 || particles % wallSumBlock != 0) {
        throw std::invalid_argument("the force-loop chunk must be a positive multiple of " +
                                    std::to_string(wallSumBlock) + " particles, got " +
                                    std::to_string(particles));
    }
    forceChunk_ = particles;
}

// The serial force loops. Each particle's force is the sum, in this order, of m g, its contacts as
// the partner j of lower-numbered particles, its own row of partners, then its wall contacts; the
// parallel loops (ParallelForces.cpp) add the same terms in the same order.
//
// One thread walks the particles in chunks: a chunk's rows, then its wall contacts, then its
// kick (afterForces), while the chunk's particles are still in the cache. Once a chunk's rows are
// done its forces are final, since a row adds only to its own particle and to higher-numbered
// partners. Gravity is set just ahead of the rows, up to the list's longest reach beyond the
// chunk. A wide bed no longer streams its particles from memory once for the pairs, once per wall
// and once for the kick (PerformanceLog.md, "One pass over a wide bed"). In quiet steps the kick is
// kickAndMoveAhead, which also does the next step's first half kick and drift and sets its m g,
// chunk by chunk: no later row reads the chunk's particles, the skin check needs all of them
// only before the next step's forces (PerformanceLog.md, "The next step's drift in this step's
// loop"), and the chunk's forces are used up by then; the next loop sets no m g ahead of its
// rows (PerformanceLog.md, sixth session).
template <bool Friction>
void InteractionHandler::computeForcesInChunks(ParticleHandler& particles, WallHandler& walls,
                                               const SpeciesHandler& species, const Vec3& gravity,
                                               double timeStep, const ParticleRangeAction& afterForces,
                                               const ParticleRangeMove* kickAndMoveAhead) {
    const auto n = static_cast<std::uint32_t>(particles.size());
    DisplacementCheck movedAhead;
    wallSums_.resize(walls.size());
    for (WallBlockSums& sums : wallSums_) {
        sums.resize(n);
    }
    const std::uint64_t reach = pairs_.longestReach;
    // Moved ahead, the last loop also set every particle's m g for this one.
    std::uint32_t withGravity = gravitySetAhead_ ? n : 0;
    gravitySetAhead_ = false;
    for (std::uint32_t begin = 0; begin < n; begin += forceChunk_) {
        const std::uint32_t end = std::min(n, begin + forceChunk_);
        const auto reached = static_cast<std::uint32_t>(std::min<std::uint64_t>(n, end + reach));
        for (; withGravity < reached; ++withGravity) {
            particles.force[withGravity] = particles.mass[withGravity] * gravity;
            particles.torque[withGravity].setZero();
        }
        computeChunkForces<Friction>(particles, walls, species, timeStep, begin, end);
        if (kickAndMoveAhead) {
            movedAhead.include((*kickAndMoveAhead)(begin, end, nullptr));
        } else if (afterForces) {
            afterForces(begin, end);
        }
    }
    sumWallForces(walls);
    if (kickAndMoveAhead) {
        movedAhead_ = movedAhead;
        gravitySetAhead_ = true;
    }
}

template <bool Friction>
void InteractionHandler::computeChunkForces(ParticleHandler& particles, const WallHandler& walls,
                                            const SpeciesHandler& species, double timeStep,
                                            std::uint32_t begin, std::uint32_t end) {
    if (activePairLoop_ == PairLoop::branchFree) {
        computePairForcesBranchFree<Friction>(particles, species, timeStep, begin, end,
                                              scratch_.front().pairs);
    } else {
        computePairForcesOfRows<Friction>(particles, species, timeStep, begin, end);
    }
    computeWallForcesOfRange<Friction>(particles, walls, species, timeStep, begin, end,
                                       scratch_.front().walls);
}

// The pairs of the rows [begin, end) with a branch per touch test: the touching pairs are collected
// into blocks, evaluated by the vector kernel and added in list order (ContactBlocks.h); the others
// only have their springs cleared.
template <bool Friction>
void InteractionHandler::computePairForcesOfRows(ParticleHandler& particles, const SpeciesHandler& species,
                                                 double timeStep, std::uint32_t begin, std::uint32_t end) {
    PairContactBlock& block = scratch_.front().pairs;
    block.count = 0;
    // Local pointers: the block's stores cannot then make the compiler reload them every pair.
    const auto [rowStart, partner, spring, reducedMass, commonLaw] = rowLoopArrays(species);
    // The rows' partners lie above them, within the arrays' side of the rows (ParticleSide.h).
    const ParticleSide side = particleSide(particles, begin, end);
    const Vec3* const position = side.position;
    const double* const radius = side.radius;
    for (std::uint32_t i = begin; i < end; ++i) {
        const Vec3 xi = position[i];
        const RowParticle row(side, i);
        for (std::uint32_t e = rowStart[i]; e < rowStart[i + 1]; ++e) {
            const std::uint32_t j = partner[e];
            const Vec3 separation = xi - position[j];
            const double distanceSquared = separation.squaredNorm();
            const double radiusSum = row.radius + radius[j];
            if (distanceSquared >= radiusSum * radiusSum) {
                if constexpr (Friction) {
                    forgetSpring(spring[e]); // an open contact forgets
                }
                continue;
            }
            appendPair<Friction>(block, side, species, commonLaw, row, j, e, separation, reducedMass[e],
                                 spring[e]);
            if (block.full()) {
                evaluatePairs<Friction>(block, commonLaw, side, timeStep, spring);
            }
        }
    }
    evaluatePairs<Friction>(block, commonLaw, side, timeStep, spring);
}

// The pairs of the rows [begin, end), without a branch on the data: a settled bed presents the
// same touching and open pairs every step, and the branch predictor learns that sequence for
// some 2e4 branches (the paper's bed: 9581 list pairs), but not for a wider bed, whose touch
// tests it then misses about half the time. So the loop walks the list's entries (no branch
// where a row ends), stages every pair and keeps it by adding the touch test's outcome to the
// block's count, clears the open ones' springs by a mask, then gathers the rest of the inputs of
// the touching pairs only, and adds the forces contact by contact in list order, as before. It
// does more work per pair than the row loop above, which wins where the predictor guesses right
// (the paper's bed, a sliding column); PairLoopChooser times the two and runs the faster
// (PerformanceLog.md, "Branches the predictor cannot learn").
template <bool Friction>
void InteractionHandler::computePairForcesBranchFree(ParticleHandler& particles,
                                                     const SpeciesHandler& species, double timeStep,
                                                     std::uint32_t begin, std::uint32_t end,
                                                     PairContactBlock& block) {
    block.count = 0;
    // Local pointers: the block's stores cannot then make the compiler reload them every pair.
    // The rows' partners lie above them, within the arrays' side of the rows (ParticleSide.h).
    const ParticleSide side = particleSide(particles, begin, end);
    const Vec3* const position = side.position;
    const double* const radius = side.radius;
    const std::uint32_t* const owner = pairs_.owner.data();
    const std::uint32_t* const partner = pairs_.partner.data();
    Vec3* const spring = pairs_.spring.data();
    const LinearViscoelasticFrictionLaw* const commonLaw = commonPairLaw(species);
    // The count lives in a register while pairs are staged: kept in the block, each pair's
    // store and the next pair's load of it would chain the loop's iterations through memory.
    std::size_t staged = 0;
    auto evaluateBlock = [&] {
        block.count = staged;
        gatherPairInputs<Friction>(block, side, species, commonLaw, pairs_.reducedMass.data(), spring);
        evaluatePairBlock(block, commonLaw, Friction, timeStep);
        addPairBlockContactByContact<Friction>(block, side, spring);
        staged = 0;
    };
    const std::uint32_t last = pairs_.rowStart[end];
    for (std::uint32_t e = pairs_.rowStart[begin]; e < last; ++e) {
        const std::uint32_t i = owner[e];
        const std::uint32_t j = partner[e];
        const Vec3 separation = position[i] - position[j];
        const double distanceSquared = separation.squaredNorm();
        const double radiusSum = radius[i] + radius[j];
        const bool touching = !(distanceSquared >= radiusSum * radiusSum);
        stagePairAt(block, staged, i, j, e, separation);
        if constexpr (Friction) {
            spring[e] = keptOrZero(touching, spring[e]); // an open contact forgets
        }
        staged += static_cast<std::size_t>(touching);
        if (staged == PairContactBlock::capacity) {
            evaluateBlock();
        }
    }
    if (staged > 0) {
        evaluateBlock();
    }
}

// The wall contacts of the particles [begin, end), wall by wall (begin a multiple of
// wallSumBlock); the walls' shares go to their block sums (WallBlockSums.h).
template <bool Friction>
void InteractionHandler::computeWallForcesOfRange(ParticleHandler& particles, const WallHandler& walls,
                                                  const SpeciesHandler& species, double timeStep,
                                                  std::uint32_t begin, std::uint32_t end,
                                                  WallContactBlock& block) {
    const ParticleSide side = particleSide(particles, begin, end);
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
        const InfiniteWall& wall = walls[wi];
        WallCandidateList& list = wallLists_[wi];
        WallBlockAccumulator wallSums(wallSums_[wi], begin, end);
        const LinearViscoelasticFrictionLaw* const commonLaw = commonWallLaw(species, wall);
        const auto first = static_cast<std::size_t>(
            std::lower_bound(list.particle.begin(), list.particle.end(), begin) - list.particle.begin());
        block.count = 0;
        for (std::size_t k = first; k < list.particle.size() && list.particle[k] < end; ++k) {
            const std::uint32_t i = list.particle[k];
            const double overlap = side.radius[i] - wall.distance(side.position[i]);
            if (overlap <= 0.0) {
                if constexpr (Friction) {
                    forgetSpring(list.spring[k]);
                }
                continue;
            }
            appendWallContact<Friction>(block, side, species, wall, commonLaw, i,
                                        static_cast<std::uint32_t>(k), overlap, list.spring[k]);
            if (block.full()) {
                evaluateAndAddWallBlock<Friction>(block, side, wall, commonLaw, list.spring.data(), wallSums,
                                                  timeStep);
            }
        }
        evaluateAndAddWallBlock<Friction>(block, side, wall, commonLaw, list.spring.data(), wallSums,
                                          timeStep);
        wallSums.finish();
    }
}

template void InteractionHandler::computePairForcesBranchFree<true>(ParticleHandler&, const SpeciesHandler&,
                                                                    double, std::uint32_t, std::uint32_t,
                                                                    PairContactBlock&);
template void InteractionHandler::computePairForcesBranchFree<false>(ParticleHandler&, const SpeciesHandler&,
                                                                     double, std::uint32_t, std::uint32_t,
                                                                     PairContactBlock&);
template void InteractionHandler::computeWallForcesOfRange<true>(ParticleHandler&, const WallHandler&,
                                                                 const SpeciesHandler&, double, std::uint32_t,
                                                                 std::uint32_t, WallContactBlock&);
template void InteractionHandler::computeWallForcesOfRange<false>(ParticleHandler&, const WallHandler&,
                                                                  const SpeciesHandler&, double,
                                                                  std::uint32_t, std::uint32_t,
                                                                  WallContactBlock&);

ContactStatistics InteractionHandler::statistics(const ParticleHandler& particles, const WallHandler& walls,
                                                 const SpeciesHandler& species) const {
    ContactStatistics stats;
    if (!valid_) {
        return stats;
    }
    double relativeOverlapSum = 0.0;
    auto record = [&](double overlap, double diameter, double stiffness, double tangentialStiffness,
                      const Vec3& spring) {
        stats.maxOverlap = std::max(stats.maxOverlap, overlap);
        stats.maxRelativeOverlap = std::max(stats.maxRelativeOverlap, overlap / diameter);
        relativeOverlapSum += overlap / diameter;
        stats.elasticEnergy +=
            0.5 * stiffness * overlap * overlap + 0.5 * tangentialStiffness * spring.squaredNorm();
    };
    for (std::size_t i = 0; i < particles.size(); ++i) {
        for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
            const std::uint32_t j = pairs_.partner[e];
            const double overlap = particles.radius[i] + particles.radius[j] -
                                   (particles.position[i] - particles.position[j]).norm();
            if (overlap <= 0.0) {
                continue;
            }
            const auto& law = species.pairLaw(particles.species[i], particles.species[j]);
            const double reducedMass = 1.0 / (particles.inverseMass[i] + particles.inverseMass[j]);
            ++stats.particleContacts;
            record(overlap, 2.0 * std::min(particles.radius[i], particles.radius[j]),
                   law.normalStiffness(reducedMass), law.tangentialStiffness(reducedMass), pairs_.spring[e]);
        }
    }
    for (std::size_t w = 0; w < walls.size() && w < wallLists_.size(); ++w) {
        const auto& list = wallLists_[w];
        for (std::size_t k = 0; k < list.particle.size(); ++k) {
            const std::uint32_t i = list.particle[k];
            const double overlap = particles.radius[i] - walls[w].distance(particles.position[i]);
            if (overlap <= 0.0) {
                continue;
            }
            const auto& law = species.pairLaw(particles.species[i], walls[w].species());
            ++stats.wallContacts;
            record(overlap, 2.0 * particles.radius[i], law.normalStiffness(particles.mass[i]),
                   law.tangentialStiffness(particles.mass[i]), list.spring[k]);
        }
    }
    const std::size_t contacts = stats.particleContacts + stats.wallContacts;
    stats.meanRelativeOverlap = contacts > 0 ? relativeOverlapSum / static_cast<double>(contacts) : 0.0;
    return stats;
}

Vec3 InteractionHandler::pairSpring(std::uint32_t i, std::uint32_t j) const {
    if (i > j) {
        std::swap(i, j);
    }
    if (!valid_ || i + 1 >= pairs_.rowStart.size()) {
        return Vec3::Zero();
    }
    const auto begin = pairs_.partner.begin() + pairs_.rowStart[i];
    const auto end = pairs_.partner.begin() + pairs_.rowStart[i + 1];
    const auto found = std::lower_bound(begin, end, j);
    if (found == end || *found != j) {
        return Vec3::Zero();
    }
    return pairs_.spring[static_cast<std::size_t>(found - pairs_.partner.begin())];
}

Vec3 InteractionHandler::wallSpring(std::size_t w, std::uint32_t i) const {
    if (!valid_ || w >= wallLists_.size()) {
        return Vec3::Zero();
    }
    const auto& list = wallLists_[w];
    const auto found = std::lower_bound(list.particle.begin(), list.particle.end(), i);
    if (found == list.particle.end() || *found != i) {
        return Vec3::Zero();
    }
    return list.spring[static_cast<std::size_t>(found - list.particle.begin())];
}

std::vector<StoredSpring> InteractionHandler::pairSprings() const {
    std::vector<StoredSpring> springs;
    for (std::size_t i = 0; i + 1 < pairs_.rowStart.size(); ++i) {
        for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
            if (!pairs_.spring[e].isZero(0.0)) {
                springs.push_back({static_cast<std::uint32_t>(i), pairs_.partner[e], pairs_.spring[e]});
            }
        }
    }
    return springs;
}

std::vector<StoredSpring> InteractionHandler::wallSprings() const {
    std::vector<StoredSpring> springs;
    for (std::size_t w = 0; w < wallLists_.size(); ++w) {
        for (std::size_t k = 0; k < wallLists_[w].particle.size(); ++k) {
            if (!wallLists_[w].spring[k].isZero(0.0)) {
                springs.push_back(
                    {static_cast<std::uint32_t>(w), wallLists_[w].particle[k], wallLists_[w].spring[k]});
            }
        }
    }
    return springs;
}

void InteractionHandler::restoreSprings(std::vector<StoredSpring> pairs, std::vector<StoredSpring> walls) {
    for (auto& spring : pairs) {
        if (spring.first > spring.second) {
            // The spring is first's tangential displacement relative to second: turning the pair
            // around turns it around too.
            std::swap(spring.first, spring.second);
            spring.spring = -spring.spring;
        }
    }
    pendingPairSprings_ = std::move(pairs);
    pendingWallSprings_ = std::move(walls);
    // The current lists' springs are replaced, not merged: a restore describes the whole state.
    pairs_ = PairList{};
    wallLists_.clear();
    valid_ = false;
}

// The paired steps (PairedSteps.cpp) use it too.
template void InteractionHandler::computeChunkForces<true>(ParticleHandler&, const WallHandler&,
                                                           const SpeciesHandler&, double, std::uint32_t,
                                                           std::uint32_t);
template void InteractionHandler::computeChunkForces<false>(ParticleHandler&, const WallHandler&,
                                                            const SpeciesHandler&, double, std::uint32_t,
                                                            std::uint32_t);

} // namespace janssen
