#pragma once
/// \file InteractionHandler.h
/// Finds the contacts and computes their forces. It owns the contact lists (and with them the
/// tangential springs) and rebuilds them from linked cells when the skin criterion asks for it;
/// springs survive every rebuild and vanish when their contact opens.

#include "Interactions/ContactBlocks.h"
#include "Interactions/ContactKernels.h"
#include "Interactions/ContactLists.h"
#include "Interactions/DisplacementBound.h"
#include "Interactions/LinkedCellGrid.h"
#include "Interactions/PairLoopChooser.h"
#include "Interactions/ThreadRangeBalancer.h"
#include "Interactions/WallBlockSums.h"
#include "Parallel/PassSignal.h"
#include "Parallel/RaisedFlag.h"
#include "Parallel/ThreadTeam.h"
#include "Particles/ParticleHandler.h"
#include "Species/SpeciesHandler.h"
#include "Walls/WallHandler.h"

#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace janssen {

/// One contact as seen by analysis code (coarse-graining, statistics): the force on `first`
/// (the particle, for wall contacts), where it acts, and the branch data.
struct ContactView {
    std::uint32_t first = 0;  ///< particle i
    std::uint32_t second = 0; ///< particle j, or the wall index when isWallContact
    /// True for a particle-wall contact.
    bool isWallContact = false;
    Vec3 normal = Vec3::Zero();       ///< unit vector from j (or the wall) towards i
    Vec3 contactPoint = Vec3::Zero(); ///< middle of the overlap
    double overlap = 0.0;             ///< [m]
    Vec3 force = Vec3::Zero();        ///< force on i [N]; j (or the wall) feels -force
};

/// Quantities that describe the current contact network; computed on demand, never in the force loop.
struct ContactStatistics {
    /// The number of touching particle pairs.
    std::size_t particleContacts = 0;
    /// The number of touching particle-wall contacts.
    std::size_t wallContacts = 0;
    double maxOverlap = 0.0;          ///< [m]
    double maxRelativeOverlap = 0.0;  ///< overlap / diameter of the smaller partner
    double meanRelativeOverlap = 0.0; ///< over all contacts
    double elasticEnergy = 0.0;       ///< [J], normal and tangential springs
};

/// Finds the contacts and computes their forces (see the file comment).
class InteractionHandler {
public:
    /// The Verlet skin [m]: extra distance beyond contact that the lists include. Non-positive
    /// means "choose": skinFraction() times the largest particle diameter, set at the next rebuild.
    void setSkin(double skin) { requestedSkin_ = skin; }
    /// The skin fraction the lists use unless told otherwise.
    static constexpr double defaultSkinFraction = 0.1;
    /// Particles per chunk of the force loops (rows, wall contacts and kick of a chunk
    /// in turn; PerformanceLog.md, "One pass over a wide bed"): 2048 was as fast as 512 on the wide
    /// beds and 1.5-2.5 % faster on the paper's, whose data fit the cache whole.
    static constexpr std::uint32_t defaultForceChunk = 2048;
    /// Sets the chunk of the force loops: a positive multiple of wallSumBlock, else
    /// std::invalid_argument. The chunk changes no bit of the trajectory, only what stays cached.
    void setForceChunk(std::uint32_t particles);
    /// Which pair loop runs (PairLoopChooser.h): automatic (the default) times both now and then
    /// and runs the faster; rows or branchFree fix one. Any choice gives the same bits.
    void setPairLoop(PairLoop loop) { pairLoop_.set(loop); }
    /// The pair loop of the last force computation.
    PairLoop pairLoopInUse() const { return activePairLoop_; }
    /// The skin as a fraction of the largest particle diameter, used unless setSkin gave one in
    /// metres (default defaultSkinFraction). A thinner skin gives shorter lists and more rebuilds;
    /// the trajectory is the same bit for bit (sortParticlesByCell numbers the particles by cells
    /// of the default skin's width, whatever the skin). Marks the lists stale. Throws
    /// std::invalid_argument unless positive and finite.
    void setSkinFraction(double fraction);
    /// See setSkinFraction.
    double skinFraction() const { return skinFraction_; }
    /// The skin in use [m].
    double skin() const { return skin_; }

    /// Threads of the force loops (a ThreadTeam; 1 = the serial loops). Any thread count gives the
    /// same forces bit for bit: the parallel loops store each pair's force and add them to the
    /// particles in the serial loop's order (ParallelForces.cpp).
    void setThreadCount(unsigned threads) { threads_ = threads > 0 ? threads : 1; }
    /// The number of threads of the force loops.
    unsigned threadCount() const { return threads_; }
    /// Lets the force loops' worker threads sleep at once until the next force evaluation,
    /// instead of spinning and then yielding their cores for up to 2 ms (ThreadTeam::rest): for a
    /// program that runs several simulations in turn, each with its own threads, or that knows a
    /// long pause comes. The next evaluation pays for their wake-up unless wakeThreads() did.
    void restThreads() { threadTeam_.rest(); }
    /// Wakes resting worker threads now (an empty job), ahead of the next force evaluation.
    void wakeThreads() { threadTeam_.wake(); }
    /// How often a worker thread started a job on the core of the calling thread and moved off it
    /// (ThreadTeam::movesOffMemberZerosCore).
    std::uint64_t threadMovesOffCallersCore() const { return threadTeam_.movesOffMemberZerosCore(); }
    /// The particle ranges of the threads for the next force loop (ThreadRangeBalancer.h): thread t
    /// owns [ranges[t], ranges[t + 1]); moveAndComputeForces kicks and drifts by the same split.
    const std::vector<std::int64_t>& threadRanges(std::size_t particleCount) {
        return balancer_.ranges(particleCount, threads_);
    }
    /// Fixes the threads' shares of the particles instead of balancing them by measured speed (for
    /// tests: any split gives the same forces); empty to balance again.
    void fixThreadShares(std::vector<double> shares) { balancer_.fixShares(std::move(shares)); }
    /// The threads' current shares of the particles.
    const std::vector<double>& threadShares() const { return balancer_.shares(); }
    /// Steps between the balancer's updates of the shares (ThreadRangeBalancer::setWindow); a quiet
    /// job on several threads lasts at most one window.
    void setBalancerWindow(unsigned steps) { balancer_.setWindow(steps); }

    /// Renumbers the particles in the order of their linked cell (particles close in space become
    /// close in memory, and each thread's index range a compact region), keeping every spring and
    /// id, and marks the lists stale. Particles in one cell keep their relative order, so a bed
    /// at rest is already sorted: then nothing changes and the lists stay valid.
    void sortParticlesByCell(ParticleHandler& particles);

    /// Marks the lists stale (particles were added, removed or moved by hand).
    void invalidate() { valid_ = false; }
    /// Rebuilds the lists if they are stale, a particle moved more than half the skin since the last
    /// build, or a wall's plane moved so far that a particle could have reached it unseen.
    /// Returns true if it rebuilt. Throws NumericalInstability on a non-finite position.
    bool rebuildIfNeeded(const ParticleHandler& particles, const WallHandler& walls);
    /// The same, with the largest squared displacement since the last build already known (the
    /// time loop measures it while it moves the particles); the caller has checked it is finite.
    bool rebuildIfNeeded(const ParticleHandler& particles, const WallHandler& walls,
                         double maxDisplacementSquared);
    /// The positions at the last build, or null if the lists are stale or the particle count
    /// changed since (then the next rebuildIfNeeded rebuilds whatever the displacements).
    const GappedArray<Vec3>* positionsAtLastBuild(std::size_t particleCount) const {
        return valid_ && positionAtBuild_.size() == particleCount ? &positionAtBuild_ : nullptr;
    }
    /// Rebuilds the lists now from linked cells, carrying over every non-zero spring and any given to
    /// restoreSprings. Throws NumericalInstability on a non-finite position.
    void rebuild(const ParticleHandler& particles, const WallHandler& walls);

    /// Something to do with a range [begin, end) of particles once their forces are final.
    using ParticleRangeAction = std::function<void(std::size_t begin, std::size_t end)>;

    /// Sets every particle's force to m g plus its contact forces and its torque to the contact
    /// torques, sets each wall's force and torque, and advances the tangential springs by dt.
    /// If given, `afterForces` is called on ranges that cover every particle once, each as soon as
    /// its forces are final, on the thread that computed them (the time loop's second half kick
    /// goes there, saving a parallel loop); it may touch only the particles of its range.
    void computeForces(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                       const Vec3& gravity, double timeStep, const ParticleRangeAction& afterForces = {});

    /// What the time loop does to a range [begin, end) of particles before the forces (the first
    /// half kick and the drift); it returns how far they moved from `reference` if that is not
    /// null (the handler passes positionsAtLastBuild() when it wants them measured), else their
    /// largest speed. A move that also sets its range's force to m g and its torque to zero says
    /// so in the result (DisplacementCheck::forcesStarted; DPMBase's move does), and the force
    /// loops then skip their own pass that sets them.
    using ParticleRangeMove = std::function<DisplacementCheck(std::size_t begin, std::size_t end,
                                                              const GappedArray<Vec3>* reference)>;

    /// A time step's particle work, in one parallel region when there are several threads (one
    /// region instead of two saves a start and an end of a thread team, about 3 us of a 100 us
    /// step here): `move` on each thread's range of this step; once all have moved, renumbering
    /// by cell if `renumber` (sortParticlesByCell) and a rebuild if rebuildIfNeeded asks for one,
    /// on one thread; then computeForces' work with `afterForces`. The walls must have moved
    /// already. Throws NumericalInstability, computing no forces, if a position is not finite.
    ///
    /// `kickAndMoveAhead` (one thread only here; on several, moveAndComputeForcesForSteps uses it
    /// within each thread-team job): if given, the force loop applies
    /// it to each chunk instead of `afterForces`, while the chunk is in the cache: this step's
    /// second half kick, the next step's first half kick and drift, and the next step's force
    /// and torque set to m g and zero (kickAndStartNextStepParticleRange); the next call then
    /// skips its move and its m g. The particles are then between steps (positions of the next
    /// step, half-step velocities, forces already reset) until that call, so nothing may read or
    /// change them in between (DPMBase::quietTimeSteps).
    void moveAndComputeForces(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                              const Vec3& gravity, double timeStep, bool renumber,
                              const ParticleRangeMove& move, const ParticleRangeAction& afterForces,
                              const ParticleRangeMove* kickAndMoveAhead = nullptr);
    /// True while the particles have been moved ahead for the next step (see moveAndComputeForces).
    bool movedAhead() const { return movedAhead_.has_value(); }
    /// How many steps measured the displacements against the positions at the last build. Single
    /// steps and the first of a stretch of moveAndComputeForcesForSteps all do; the stretch's
    /// later steps bound the displacements from the particles' speeds (DisplacementBound.h) and
    /// measure only where the bound alone would make the lists stale.
    std::size_t displacementMeasurements() const { return displacementMeasurements_; }

    /// Bytes of the arrays the handler keeps from one rebuild to the next.
    struct ArrayBytes {
        std::size_t used = 0; ///< by their elements (and the positions' gap, if open)
        std::size_t held = 0; ///< by their capacity
    };
    /// The per-pair and per-particle arrays kept between steps: the pair and wall lists with their
    /// springs, the positions at the last build, and on two threads and more the per-pair buffers
    /// and the transposed pair index. Rebuilt arrays hold at most an eighth more than they use
    /// (Math/Headroom.h).
    ArrayBytes arrayBytes() const;

    /// What the time loop does between two steps of moveAndComputeForcesForSteps, on the calling
    /// thread: `finishStep` after a step's forces (the walls' second half kick; their forces are
    /// set), then `startStep` before the next step's move (the walls' first half kick and drift,
    /// the clock), which returns whether that step renumbers. Neither may touch the particles.
    struct StepBoundary {
        std::function<void()> finishStep; ///< the end of a step, after its forces
        std::function<bool()> startStep;  ///< the start of the next one; true: it renumbers
        /// True if the next startStep will neither move a wall nor renumber: that step may then
        /// begin before this one's boundary (paired steps, below). Empty: never.
        std::function<bool()> nextStepStill;
        /// False if neither finishStep nor startStep reads the walls' forces (no wall is moved by
        /// its force): the walls' forces and torques are then set after the last step only, and
        /// several threads skip the work of adding them up in the steps before it.
        bool readsWallForces = true;
    };

    /// `steps` time steps of moveAndComputeForces, the first started by the caller (`renumber`
    /// is its flag) and the last finished by the caller, with `boundary` between each two. On
    /// several threads the steps run in as few thread-team jobs as the range balancer allows (its
    /// ranges hold for 64 steps): between two steps member 0 waits only for the other members'
    /// forces and does the boundary's work, and the members meet at the barrier of the next step's
    /// decision, instead of ending one job and starting the next; each step of a job but its last
    /// does the next step's move in its force loop (`kickAndMoveAhead`), as on one thread.
    /// Same bits as single calls. Throws NumericalInstability as moveAndComputeForces does, the
    /// steps before the failing one done.
    ///
    /// Paired steps (one thread: PairedSteps.cpp; two threads, where nothing reads the walls'
    /// forces between steps: PairedStepsOnTwoThreads.cpp): where `boundary.nextStepStill` allows
    /// and the particles are quiet enough that the lists will certainly still hold for the next
    /// step, two steps share one pass over the particles, the second trailing the first by the
    /// lists' reach, so a wide bed streams its data from main memory once per two steps. The bits are
    /// those of single steps. Should the lists nevertheless turn out stale for the second step
    /// (a particle's speed grew more than the margin allows within one step), the call throws
    /// NumericalInstability: that step's contacts could not be trusted.
    void moveAndComputeForcesForSteps(std::uint64_t steps, ParticleHandler& particles, WallHandler& walls,
                                      const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                                      bool renumber, const ParticleRangeMove& move,
                                      const ParticleRangeAction& afterForces,
                                      const ParticleRangeMove& kickAndMoveAhead,
                                      const StepBoundary& boundary);

    /// Switches paired steps (see moveAndComputeForcesForSteps) on (the default) or off.
    void setPairedSteps(bool on) { pairedSteps_ = on; }
    /// True if paired steps are on.
    bool pairedSteps() const { return pairedSteps_; }
    /// How many pairs of steps shared a pass so far (for tests and benchmarks).
    std::size_t pairedStepCount() const { return pairedStepCount_; }
    /// The margin by which the lists must hold before two steps are paired: the displacement bound
    /// plus `speedFactor` times the last drift plus `skinFraction` of the skin must stay within
    /// what keeps the lists valid (defaults 16 and 1/64). Throws std::invalid_argument unless
    /// speedFactor >= 1 and 0 <= skinFraction < 0.5. Smaller margins are for tests of the
    /// failure, which a particle then reaches by accelerating less.
    void setPairedStepsMargin(double speedFactor, double skinFraction);
    /// The default margin of paired steps (see setPairedStepsMargin).
    static constexpr double defaultPairedSpeedFactor = 16.0;
    /// A sixty-fourth of the skin: at dt = tc/50 the lists go stale for a pair's second step only
    /// if the fastest particle's speed grows sixteenfold within one step and one particle's net
    /// force besides equals an overlap of 0.4 diameters, near the blow-up limit (Architecture.md).
    /// A sixteenth (until the twelfth session) kept a creeping wide bed's last hundred or so steps
    /// before each rebuild single: a paired share of 0.80 where this gives 0.91 (PerformanceLog.md).
    static constexpr double defaultPairedSkinFraction = 1.0 / 64.0;

    /// The statistics of the current contacts (zero while the lists are stale).
    ContactStatistics statistics(const ParticleHandler& particles, const WallHandler& walls,
                                 const SpeciesHandler& species) const;

    /// Calls visit(const ContactView&) for every touching pair and particle-wall contact, with the
    /// force the last computeForces applied (recomputed from the stored springs, which are not
    /// changed). Velocity-dependent parts use the current velocities.
    template <class Visitor>
    void forEachContact(const ParticleHandler& particles, const WallHandler& walls,
                        const SpeciesHandler& species, Visitor&& visit) const;

    /// The tangential spring between particles i and j (zero if they do not touch).
    Vec3 pairSpring(std::uint32_t i, std::uint32_t j) const;
    /// The tangential spring between wall w and particle i.
    Vec3 wallSpring(std::size_t w, std::uint32_t i) const;

    /// All non-zero springs, for restart files. Pairs have first < second.
    std::vector<StoredSpring> pairSprings() const;
    /// See pairSprings(): the wall springs, first the wall index, second the particle.
    std::vector<StoredSpring> wallSprings() const;
    /// Springs to be put back at the next rebuild (which this call forces). A pair given with first >
    /// second is turned around, its spring negated (a spring is first's displacement relative to second).
    void restoreSprings(std::vector<StoredSpring> pairs, std::vector<StoredSpring> walls);

    /// The Verlet pair list (for tests and tools).
    const PairList& pairList() const { return pairs_; }
    /// The number of list rebuilds so far (for tests and benchmarks).
    std::size_t rebuildCount() const { return rebuildCount_; }

private:
    template <bool Friction>
    void computeForcesInChunks(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                               const Vec3& gravity, double timeStep, const ParticleRangeAction& afterForces,
                               const ParticleRangeMove* kickAndMoveAhead);
    void computeForcesOnOneThread(ParticleHandler& particles, WallHandler& walls,
                                  const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                                  const ParticleRangeAction& afterForces,
                                  const ParticleRangeMove* kickAndMoveAhead);
    template <bool Friction>
    void computePairForcesOfRows(ParticleHandler& particles, const SpeciesHandler& species, double timeStep,
                                 std::uint32_t begin, std::uint32_t end);
    template <bool Friction>
    void computePairForcesBranchFree(ParticleHandler& particles, const SpeciesHandler& species,
                                     double timeStep, std::uint32_t begin, std::uint32_t end,
                                     PairContactBlock& block);
    /// What a timed force computation started with (PairLoopChooser).
    struct PairLoopTiming {
        double start = 0.0;
        std::size_t rebuilds = 0;
    };
    PairLoopTiming startPairLoop();
    /// Records the pair loop's time since `timing`, shared by `steps` force computations.
    void finishPairLoop(const PairLoopTiming& timing, unsigned steps = 1);
    /// Step k's part of moveAndComputeForces before its forces (one thread): the move unless
    /// done ahead, the displacement bound or measurement, a renumbering if asked, a rebuild if the
    /// lists are stale. Returns the move's check.
    DisplacementCheck moveAndUpdateLists(ParticleHandler& particles, const WallHandler& walls,
                                         double timeStep, bool renumber, const ParticleRangeMove& move);
    /// True if the lists will hold for the step after the one just decided on, by the margin of
    /// setPairedStepsMargin, given that step's move `moved` (paired steps).
    bool listsHoldForNextStep(const ParticleHandler& particles, const WallHandler& walls,
                              const DisplacementBound& bound, const DisplacementCheck& moved,
                              double timeStep) const;
    /// The decision on a pair's second step, once its move `movedSecond` is known (growing
    /// `bound` by it): throws NumericalInstability if a position became non-finite or if the lists
    /// went stale, which single steps would have rebuilt and the pair no longer can.
    void decideOnSecondStepOfPair(const ParticleHandler& particles, const WallHandler& walls,
                                  DisplacementBound& bound, const DisplacementCheck& movedSecond,
                                  double timeStep) const;
    /// Two steps in one pass (paired steps): the current one and the next, whose lists must
    /// hold (listsHoldForNextStep); both end with `kickAndMoveAhead`.
    void computePairedSteps(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                            double timeStep, const ParticleRangeMove& kickAndMoveAhead);
    template <bool Friction>
    void computePairedStepsInChunks(ParticleHandler& particles, WallHandler& walls,
                                    const SpeciesHandler& species, double timeStep,
                                    const ParticleRangeMove& kickAndMoveAhead, DisplacementCheck& movedSecond,
                                    DisplacementCheck& movedThird);
    /// A chunk's pair rows (the active pair loop) and wall contacts, the serial loops' order.
    template <bool Friction>
    void computeChunkForces(ParticleHandler& particles, const WallHandler& walls,
                            const SpeciesHandler& species, double timeStep, std::uint32_t begin,
                            std::uint32_t end);
    template <bool Friction>
    void computeWallForcesOfRange(ParticleHandler& particles, const WallHandler& walls,
                                  const SpeciesHandler& species, double timeStep, std::uint32_t begin,
                                  std::uint32_t end, WallContactBlock& block);
    // The parallel loops with the frictional or the frictionless kernels, as the species need.
    void computeForcesOnThreads(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                                const Vec3& gravity, double timeStep, bool renumber,
                                const ParticleRangeMove* move, const ParticleRangeAction& afterForces,
                                std::uint64_t steps = 1, const StepBoundary* boundary = nullptr,
                                const ParticleRangeMove* kickAndMoveAhead = nullptr);
    template <bool Friction>
    void computeForcesInParallel(ParticleHandler& particles, WallHandler& walls,
                                 const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                                 bool renumber, const ParticleRangeMove* move,
                                 const ParticleRangeAction& afterForces, std::uint64_t steps,
                                 const StepBoundary* boundary, const ParticleRangeMove* kickAndMoveAhead);
    /// How a step of stepOnThread starts and ends: `measure` its move's displacements; `movedAhead`:
    /// the last step did the move already (its check is in the scratch's moved[parity]); and if
    /// `kickAndMoveAhead` is given, each chunk ends with it in place of afterForces, its check
    /// going to moved[1 - parity].
    struct ThreadStepEnds {
        unsigned parity = 0;
        bool measure = false;
        bool movedAhead = false;
        bool forcesStarted = false; ///< the step's m g is set already (moved ahead, or by its move)
        bool sumWallTotals = true;  ///< the step's wall totals are read (StepBoundary::readsWallForces)
        /// The last step of the job was the second of a pair: its move's check is in moved[2]
        /// and is decided on before this step's.
        bool afterPair = false;
        const ParticleRangeMove* kickAndMoveAhead = nullptr;
    };
    template <bool Friction>
    bool stepOnThread(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                      const Vec3& gravity, double timeStep, const bool& renumber,
                      const ParticleRangeMove* move, const ParticleRangeAction& afterForces,
                      ThreadTeam& threadTeam, unsigned team, const ThreadStepEnds& ends, const bool& mayPair,
                      bool& paired);
    /// Sets each wall's force and torque from its block sums (the serial loops).
    void sumWallForces(WallHandler& walls) const;
    /// Sets each wall's force and torque from the last range's running totals (the parallel loops).
    void setWallForcesFromRunningTotals(WallHandler& walls) const;
    /// 3. of ParallelForces.cpp: adds range `team`'s block sums to the lower ranges' running wall
    /// totals, in block order, once those are ready, and raises wallTotalsReady_[team].
    void addWallBlocksToRunningTotals(unsigned team, std::int64_t begin, std::int64_t end,
                                      std::uint64_t pass);
    void prepareParallelBuffers(const ParticleHandler& particles, const WallHandler& walls, bool friction);
    bool listsStale(const ParticleHandler& particles, const WallHandler& walls,
                    double maxDisplacementSquared) const;
    /// The largest squared displacement since the last build to decide with after a move: the
    /// move's own measurement if it was `measured` (bound restarts from it), else `bound` grown
    /// by the move's drift. Where the bound would make the lists stale, the caller measures.
    double displacementToDecideOn(DisplacementBound& bound, const DisplacementCheck& moved, bool measured,
                                  double timeStep) const;
    /// The largest squared displacement since the last build, measured against the positions at
    /// the build (counted in displacementMeasurements). Throws NumericalInstability on a
    /// non-finite position.
    double measureDisplacementSquared(const ParticleHandler& particles);
    template <bool Friction>
    void computeForcesOfRange(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                              const Vec3& gravity, double timeStep, unsigned team,
                              const ParticleRangeAction& afterForces, const ThreadStepEnds& ends);
    /// 1. of ParallelForces.cpp: the pairs from rows below `begin` into [begin, end), into the buffers.
    template <bool Friction>
    void storeCrossingPairs(ParticleHandler& particles, const SpeciesHandler& species, double timeStep,
                            std::int64_t begin, std::int64_t end, PairContactBlock& block);
    /// 2a. of ParallelForces.cpp: m g plus the buffered pairs from below `begin` for [begin, incomingEnd).
    template <bool Friction>
    void startForcesWithCrossingPairs(ParticleHandler& particles, const Vec3& gravity, std::int64_t begin,
                                      std::int64_t incomingEnd);
    /// 2b.-2c. of ParallelForces.cpp: one chunk's rows and wall contacts, pairs with partners from
    /// `bufferedFrom` on taken from the buffers, `waitForBuffers()` called before row `waitRow`.
    template <bool Friction>
    void computeChunkOfRange(ParticleHandler& particles, const WallHandler& walls,
                             const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                             unsigned team, std::int64_t chunkBegin, std::int64_t chunkEnd,
                             std::int64_t bufferedFrom, std::int64_t waitRow, std::int64_t& withGravity,
                             const std::function<void()>& waitForBuffers);
    /// Two steps of a quiet job in one pass over each of two threads' ranges (PairedStepsOnTwoThreads.cpp):
    /// the step `ends` describes, whose lists hold for the next by the margin, and the next.
    template <bool Friction>
    void computePairedStepsOfRange(ParticleHandler& particles, WallHandler& walls,
                                   const SpeciesHandler& species, const Vec3& gravity, double timeStep,
                                   unsigned team, const ThreadStepEnds& ends);
    void buildIncomingIndex(std::size_t particleCount);
    /// Moves the gap of the particle arrays, of the positions at the last build and of the walls'
    /// block sums to particle `split` (size() closes it): two threads' ranges meet there
    /// (Math/GappedArray.h). The one-thread loops walk the arrays whole and close it first.
    void moveParticleGapTo(ParticleHandler& particles, std::size_t split) {
        particles.moveGapTo(split);
        if (positionAtBuild_.size() == particles.size()) {
            positionAtBuild_.moveGapTo(split);
        }
        const bool open = split < particles.size();
        for (WallBlockSums& sums : wallSums_) {
            sums.block.moveGapTo(open ? split / wallSumBlock : sums.block.size());
        }
    }
    void rebuildPairs(const ParticleHandler& particles, std::vector<StoredSpring>& carried);
    /// What a loop over list rows reads, as pointers its caller keeps in locals: stores into the
    /// contact blocks then do not make the compiler reload them for every pair.
    /// (The particles' arrays come from their side: Particles/ParticleSide.h.)
    struct RowLoopArrays {
        const std::uint32_t* rowStart;
        const std::uint32_t* partner;
        Vec3* spring;
        const double* reducedMass;
        const LinearViscoelasticFrictionLaw* commonLaw; ///< see commonPairLaw
    };
    RowLoopArrays rowLoopArrays(const SpeciesHandler& species) {
        return {pairs_.rowStart.data(), pairs_.partner.data(), pairs_.spring.data(),
                pairs_.reducedMass.data(), commonPairLaw(species)};
    }
    /// The law of every particle pair if all particles are of one species (commonSpecies_), else null.
    const LinearViscoelasticFrictionLaw* commonPairLaw(const SpeciesHandler& species) const {
        return commonSpecies_ ? &species.pairLaw(*commonSpecies_, *commonSpecies_) : nullptr;
    }
    /// The law of every particle with `wall` if all particles are of one species, else null.
    const LinearViscoelasticFrictionLaw* commonWallLaw(const SpeciesHandler& species,
                                                       const InfiniteWall& wall) const {
        return commonSpecies_ ? &species.pairLaw(*commonSpecies_, wall.species()) : nullptr;
    }
    void rebuildWalls(const ParticleHandler& particles, const WallHandler& walls,
                      std::vector<StoredSpring>& carried);

    unsigned threads_ = 1;
    std::uint32_t forceChunk_ = defaultForceChunk;
    PairLoopChooser pairLoop_;
    PairLoop activePairLoop_ = PairLoop::rows; ///< the loop of the force computation under way
    // Buffers of the parallel force loops, sized at each rebuild: each pair's force on i and the
    // torques on i and j, and for each particle the pairs in which it is the partner j.
    std::vector<Vec3> pairForce_;
    std::vector<std::uint8_t> pairTouching_;

    std::vector<Vec3> pairTorqueOnFirst_;
    std::vector<Vec3> pairTorqueOnSecond_;
    std::vector<std::uint32_t> incomingStart_;
    std::vector<std::uint32_t> incomingPair_;
    std::vector<std::uint32_t> incomingRow_; ///< the row i of each incoming pair
    ThreadRangeBalancer balancer_;           ///< the threads' particle ranges, sized by their speeds
    /// Each thread's signal that the crossing pairs into its range are in the buffers, raised
    /// for pass forcePass_ (one pass per parallel force computation).
    std::vector<PassSignal> crossingReady_;
    /// Each thread's signal that its range's forces (and second half kicks) are done, raised for
    /// pass forcePass_; member 0 waits for them between the steps of one job.
    std::vector<PassSignal> forcesDone_;
    /// Each thread's signal that its running wall totals (ForceScratch::wallTotals) are set,
    /// raised for pass forcePass_; the next range adds its blocks to them.
    std::vector<PassSignal> wallTotalsReady_;
    /// Member 0's signal, in paired steps on two threads, that its rows within the lists' reach of
    /// the worker's range have taken the pair's first step (PairedStepsOnTwoThreads.cpp).
    PassSignal boundaryRowsMoved_;
    std::uint64_t forcePass_ = 0;
    LazyThreadTeam threadTeam_;           ///< the threads of the parallel loops, started on first use
    std::vector<WallBlockSums> wallSums_; ///< each wall's per-block sums (WallBlockSums.h)

    // Each thread's scratch blocks of the force loops (ContactBlocks.h), on the heap (about 40 KiB),
    // so that the handler stays copyable. The padding keeps one thread's blocks off the cache lines
    // of the next one's, including lines the hardware prefetches in pairs (PerformanceLog.md, "Two
    // threads", for what was measured). Each starts a page: where the blocks fell within their
    // pages, which any other allocation's size could move, changed the single-step figure by
    // 3-5 % (PerformanceLog.md, sixth session).
    struct alignas(4096) ForceScratch {
        PairContactBlock pairs;
        WallContactBlock walls;
        /// How far this thread's particles moved, in the job's even and odd steps: a thread may move
        /// for the next step while member 0 still reads this one's (ParallelForces.cpp); [2]: in
        /// the second step of a pair (PairedStepsOnTwoThreads.cpp).
        DisplacementCheck moved[3];
        /// This thread's copy of the bound on the displacements since the build: every thread
        /// grows its own from the same values, so all take the same decisions without a write
        /// that the others would have to wait for.
        DisplacementBound displacementBound;
        /// Each wall's force and torque summed over the blocks of this range and all lower ones,
        /// in block order (WallBlockSums.h); the last range's are the walls' totals.
        std::vector<WallSum> wallTotals;
        /// What this thread's part of the job threw, read once the job is over.
        std::exception_ptr failure;
        /// Raised with `failure`: what the other threads read during the job (none may pass a
        /// barrier once it is raised).
        RaisedFlag failed;
        /// Keeps `error` for after the job and tells the other threads.
        void fail(std::exception_ptr error) {
            failure = std::move(error);
            failed.raise();
        }
        alignas(64) unsigned char padding[256];
    };
    std::vector<ForceScratch> scratch_ = std::vector<ForceScratch>(1);

    double requestedSkin_ = 0.0;
    double skinFraction_ = defaultSkinFraction;
    double skin_ = 0.0;
    bool valid_ = false;
    std::size_t rebuildCount_ = 0;
    LinkedCellGrid grid_;
    PairList pairs_;
    std::vector<WallCandidateList> wallLists_;
    GappedArray<Vec3> positionAtBuild_;
    /// What the rounding of one drift may add to a displacement: a few ulps of the largest
    /// coordinate at the build (DisplacementBound::reset).
    double driftRounding_ = 0.0;
    std::size_t displacementMeasurements_ = 0; ///< see displacementMeasurements()
    /// The displacement the bounds restart from after a decision that member 0 took alone
    /// (ParallelForces.cpp): measured, or zero after a rebuild.
    double decidedDisplacementSquared_ = 0.0;
    /// The species of every particle at the last build, if they all have the same one (a single
    /// grain species, the usual case): the force loops then know each block's law in advance.
    std::optional<SpeciesIndex> commonSpecies_;
    std::vector<double> wallOffsetAtBuild_; ///< n . origin of each wall at the last build
    std::vector<StoredSpring> pendingPairSprings_;
    std::vector<StoredSpring> pendingWallSprings_;
    /// How far the particles moved in the next step's move, done ahead by the last force loop.
    std::optional<DisplacementCheck> movedAhead_;
    /// Every particle's force is m g and its torque zero for the next force loop already: set by
    /// the last force loop, moving ahead (computeForcesInChunks), or by this step's move
    /// (DisplacementCheck::forcesStarted).
    bool gravitySetAhead_ = false;
    bool pairedSteps_ = true;                             ///< see setPairedSteps
    std::size_t pairedStepCount_ = 0;                     ///< see pairedStepCount
    double pairedSpeedFactor_ = defaultPairedSpeedFactor; ///< see setPairedStepsMargin
    double pairedSkinFraction_ = defaultPairedSkinFraction;
};

template <class Visitor>
void InteractionHandler::forEachContact(const ParticleHandler& particles, const WallHandler& walls,
                                        const SpeciesHandler& species, Visitor&& visit) const {
    if (!valid_) {
        return;
    }
    // The kernels advance the spring they are given by dt; a copy and dt = 0 leave the state alone.
    const bool friction = species.anyFriction();
    auto contactOf = [&](auto kernel, Vec3 spring) {
        return friction ? kernel.template operator()<true>(spring)
                        : kernel.template operator()<false>(spring);
    };
    auto report = [&](const ContactForce& contact, std::uint32_t i, std::uint32_t second, bool isWall) {
        if (!contact.touching) {
            return;
        }
        ContactView view;
        view.first = i;
        view.second = second;
        view.isWallContact = isWall;
        view.normal = contact.normal;
        view.overlap = contact.overlap;
        view.contactPoint = particles.position[i] - contact.armOfFirst * contact.normal;
        view.force = contact.force;
        visit(static_cast<const ContactView&>(view));
    };
    for (std::uint32_t i = 0; i + 1 < pairs_.rowStart.size(); ++i) {
        for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
            const std::uint32_t j = pairs_.partner[e];
            const ContactForce contact = contactOf(
                [&]<bool Friction>(Vec3& spring) {
                    return pairContactForce<Friction>(particles, i, j, spring, species, 0.0);
                },
                pairs_.spring[e]);
            report(contact, i, j, false);
        }
    }
    for (std::size_t w = 0; w < walls.size() && w < wallLists_.size(); ++w) {
        const auto& list = wallLists_[w];
        for (std::size_t c = 0; c < list.particle.size(); ++c) {
            const std::uint32_t i = list.particle[c];
            const ContactForce contact = contactOf(
                [&]<bool Friction>(Vec3& spring) {
                    return wallContactForce<Friction>(particles, i, walls[w], spring, species, 0.0);
                },
                list.spring[c]);
            report(contact, i, static_cast<std::uint32_t>(w), true);
        }
    }
}

} // namespace janssen
