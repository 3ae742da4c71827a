#include "DPMBase.h"

#include "IO/RunObserver.h"
#include "IO/StandardConfig.h"
#include "IO/StateDump.h"
#include "Integration/VelocityVerlet.h"
#include "Interactions/NumericalInstability.h"
#include "Math/FloatingPoint.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace janssen {

void DPMBase::setTimeStep(double timeStep) {
    if (!(timeStep > 0.0) || !std::isfinite(timeStep)) {
        std::ostringstream message;
        message << "time step " << timeStep << " is outside its allowed range (0, inf) s";
        throw std::invalid_argument(message.str());
    }
    requestedTimeStep_ = timeStep;
}

void DPMBase::setTimeStepFraction(double fraction) {
    if (!(fraction > 0.0 && fraction <= 0.2)) {
        std::ostringstream message;
        message << "time step fraction " << fraction << " is outside its allowed range (0, 0.2] (dt <= tc/5)";
        throw std::invalid_argument(message.str());
    }
    timeStepFraction_ = fraction;
    requestedTimeStep_ = 0.0;
}

namespace {

/// The largest time step at which this code's velocity-Verlet step is linearly stable for one
/// isolated contact of effective mass m. The overlap obeys delta'' = -w^2 delta - c delta' with
/// w^2 = k/m and c = gamma/m; the force of step n+1 uses the half-step velocity v_{n+1/2}, so one
/// step maps (delta, v) by the matrix [[1 - w^2 dt^2, (1 - c dt) dt], [-w^2 dt, 1 - c dt]]. Its
/// determinant is 1 - c dt and its trace 2 - w^2 dt^2 - c dt; both eigenvalues lie inside the unit
/// circle iff w^2 dt^2 + 2 c dt < 4, i.e. dt < (sqrt(c^2 + 4 w^2) - c) / w^2. Undamped this is
/// 2/w = (2/pi) tc; with damping it is shorter (at e = 0.01 it is 0.17 tc), and it stays finite
/// for an overdamped pair, which has no contact time at all.
double stableTimeStep(const LinearViscoelasticFrictionLaw& law, double reducedMass) {
    const double scale = law.massScale(reducedMass) / reducedMass;
    const double omegaSquared = scale * law.stiffnessPerMass();
    const double damping = scale * law.dampingPerMass();
    return (std::sqrt(damping * damping + 4.0 * omegaSquared) - damping) / omegaSquared;
}

/// The smallest stable time step (see stableTimeStep) over the species pairs the scene uses, with
/// the names of the pair that sets it.
struct StabilityLimit {
    double timeStep = std::numeric_limits<double>::infinity();
    std::string pair;
};

StabilityLimit smallestStableTimeStep(const SpeciesHandler& species, const ParticleHandler& particles,
                                      const WallHandler& walls) {
    std::vector<double> lightest(species.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < particles.size(); ++i) {
        auto& m = lightest.at(particles.species[i]);
        m = std::min(m, particles.mass[i]);
    }
    StabilityLimit limit;
    auto consider = [&](SpeciesIndex a, SpeciesIndex b, double reducedMass) {
        const double dt = stableTimeStep(species.pairLaw(a, b), reducedMass);
        if (dt < limit.timeStep) {
            limit.timeStep = dt;
            limit.pair = "'" + species[a].name + "'-'" + species[b].name + "'";
        }
    };
    for (SpeciesIndex a = 0; a < species.size(); ++a) {
        if (!std::isfinite(lightest[a])) {
            continue;
        }
        for (SpeciesIndex b = a; b < species.size(); ++b) {
            if (std::isfinite(lightest[b])) {
                consider(a, b, lightest[a] * lightest[b] / (lightest[a] + lightest[b]));
            }
        }
        for (std::size_t w = 0; w < walls.size(); ++w) {
            consider(a, walls[w].species(), lightest[a]);
        }
    }
    return limit;
}

} // namespace

double DPMBase::smallestContactTime() const {
    // The lightest particle of each species gives that species' shortest contact.
    std::vector<double> lightest(species_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        auto& m = lightest.at(particles_.species[i]);
        m = std::min(m, particles_.mass[i]);
    }
    double smallest = std::numeric_limits<double>::infinity();
    for (SpeciesIndex a = 0; a < species_.size(); ++a) {
        if (!std::isfinite(lightest[a])) {
            continue;
        }
        for (SpeciesIndex b = a; b < species_.size(); ++b) {
            if (std::isfinite(lightest[b])) {
                const double reducedMass = lightest[a] * lightest[b] / (lightest[a] + lightest[b]);
                smallest = std::min(smallest, species_.pairLaw(a, b).contactTime(reducedMass));
            }
        }
        for (std::size_t w = 0; w < walls_.size(); ++w) {
            smallest = std::min(smallest, species_.pairLaw(a, walls_[w].species()).contactTime(lightest[a]));
        }
    }
    return smallest;
}

void DPMBase::declareConfig(ConfigSchema& schema) {
    declareStandardKeys(schema);
}

const Config& DPMBase::config() const {
    if (!config_) {
        throw std::logic_error("config() was read before initialize() or solve() resolved the config");
    }
    return *config_;
}

Config DPMBase::defaultConfig() {
    ConfigSchema schema;
    declareConfig(schema);
    return Config(std::move(schema));
}

void DPMBase::initialize() {
    if (!config_) {
        config_ = defaultConfig();
    }
    if (!initialized_) {
        setupInitialConditions();
    }
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        if (particles_.species[i] >= species_.size()) {
            throw std::invalid_argument("particle " + std::to_string(i) + " has species " +
                                        std::to_string(particles_.species[i]) + ", but only " +
                                        std::to_string(species_.size()) + " species exist");
        }
    }
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        if (walls_[w].species() >= species_.size()) {
            throw std::invalid_argument("wall '" + walls_[w].name() + "' has a species that does not exist");
        }
    }
    const double contactTime = smallestContactTime();
    if (requestedTimeStep_ > 0.0) {
        timeStep_ = requestedTimeStep_;
    } else if (std::isfinite(contactTime)) {
        timeStep_ = timeStepFraction_ * contactTime;
    } else {
        throw std::invalid_argument(
            "time step: no contact time to derive it from (no particles?); set it directly");
    }
    if (std::isfinite(contactTime)) {
        const double ratio = timeStep_ / contactTime;
        std::ostringstream detail;
        detail << "time step dt = " << timeStep_ << " s is tc/" << 1.0 / ratio
               << " (smallest contact time tc = " << contactTime << " s)";
        if (ratio > 0.2 + 1e-12) {
            throw std::invalid_argument(detail.str() + "; allowed: dt <= tc/5");
        }
        if (ratio > 0.05 + 1e-12) {
            std::cerr << "warning: " << detail.str() << "; above tc/20 collisions lose accuracy\n";
        }
    }
    // Strong damping (small e) and overdamped pairs (stiffness mode, light particles) make the
    // explicit step unstable below tc/5. A packing's highest frequency exceeds one pair's, so half
    // the single-contact limit is allowed.
    const StabilityLimit stability = smallestStableTimeStep(species_, particles_, walls_);
    if (timeStep_ > 0.5 * stability.timeStep) {
        std::ostringstream message;
        message << "time step dt = " << timeStep_ << " s is above half the stability limit "
                << stability.timeStep << " s of the velocity-Verlet step for the contacts of species pair "
                << stability.pair
                << " (damping or stiffness too large for dt); allowed: dt <= " << 0.5 * stability.timeStep
                << " s";
        throw std::invalid_argument(message.str());
    }
    rotation_ = species_.anyFriction();
    interactions_.rebuild(particles_, walls_);
    interactions_.computeForces(particles_, walls_, species_, gravity_, timeStep_);
    initialized_ = true;
}

void DPMBase::refreshForces() {
    interactions_.rebuild(particles_, walls_);
    interactions_.computeForces(particles_, walls_, species_, gravity_, 0.0);
}

void DPMBase::resumeWithoutForceEvaluation(double timeStep) {
    if (!(timeStep > 0.0) || !std::isfinite(timeStep)) {
        throw std::invalid_argument("resume: time step " + std::to_string(timeStep) + " s is not positive");
    }
    timeStep_ = timeStep;
    rotation_ = species_.anyFriction();
    interactions_.rebuild(particles_, walls_);
    initialized_ = true;
}

void DPMBase::timeStep() {
    if (!initialized_) {
        initialize();
    }
    flushSubnormalsToZero();
    actionsBeforeTimeStep();
    advanceOneStep();
    actionsAfterTimeStep();
}

void DPMBase::quietTimeSteps(std::uint64_t count, const std::function<void()>& afterEachStep) {
    if (!initialized_) {
        initialize();
    }
    flushSubnormalsToZero();
    InteractionHandler::StepBoundary boundary{[this, &afterEachStep] {
                                                  finishStep();
                                                  if (afterEachStep) {
                                                      afterEachStep();
                                                  }
                                              },
                                              [this] { return startStep(); },
                                              [this] { return nextStepStill(); }};
    // Only a wall moved by its force reads it between two steps (in its kick), and afterEachStep.
    boundary.readsWallForces = static_cast<bool>(afterEachStep);
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        boundary.readsWallForces = boundary.readsWallForces || walls_[w].movedByItsForce();
    }
    if (afterEachStep) {
        // A pair's two steps end together, so the first's end would see the second's wall forces.
        boundary.nextStepStill = nullptr;
    }
    while (count > 0) {
        // A stretch ends at a stability check, which reads whole-step velocities and overlaps.
        const std::uint64_t untilCheck =
            stabilityCheckInterval_ > 0 ? stabilityCheckInterval_ - step_ % stabilityCheckInterval_ : count;
        const std::uint64_t steps = std::min(count, untilCheck);
        const bool renumber = startStep();
        interactions_.moveAndComputeForcesForSteps(steps, particles_, walls_, species_, gravity_, timeStep_,
                                                   renumber, particleMove(), particleKick(),
                                                   particleKickAndMoveAhead(), boundary);
        finishStep();
        count -= steps;
        checkStabilityIfDue();
        if (afterEachStep) {
            afterEachStep();
        }
    }
}

void DPMBase::advanceOneStep() {
    // The particles' first half kick and drift (measuring how far they moved since the neighbour
    // list was built), a renumbering or list rebuild when due, the forces, and the second half
    // kick, which each thread does as soon as its particles' forces are final: one parallel region.
    const bool renumber = startStep();
    interactions_.moveAndComputeForces(particles_, walls_, species_, gravity_, timeStep_, renumber,
                                       particleMove(), particleKick());
    finishStep();
    checkStabilityIfDue();
}

bool DPMBase::startStep() {
    // The walls' half kick and drift first: they do not depend on the particles' drift, and the
    // skin check after it needs both.
    const double half = 0.5 * timeStep_;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        walls_[w].kick(half);
        walls_[w].drift(time_ + timeStep_, timeStep_);
    }
    time_ += timeStep_;
    ++step_;
    return sortInterval_ > 0 && step_ % sortInterval_ == 0;
}

bool DPMBase::nextStepStill() const {
    const bool renumbers = sortInterval_ > 0 && (step_ + 1) % sortInterval_ == 0;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        if (walls_[w].movesWithTime()) {
            return false;
        }
    }
    return !renumbers;
}

void DPMBase::finishStep() {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        walls_[w].kick(0.5 * timeStep_);
    }
}

InteractionHandler::ParticleRangeMove DPMBase::particleMove() {
    // (The lambdas capture one word, which std::function holds without allocating.)
    return [this](std::size_t begin, std::size_t end, const GappedArray<Vec3>* reference) {
        return kickDriftAndStartForcesParticleRange(particles_, 0.5 * timeStep_, timeStep_, rotation_,
                                                    gravity_, begin, end, reference);
    };
}

InteractionHandler::ParticleRangeMove DPMBase::particleKickAndMoveAhead() {
    return [this](std::size_t begin, std::size_t end, const GappedArray<Vec3>*) {
        return kickAndStartNextStepParticleRange(particles_, 0.5 * timeStep_, timeStep_, rotation_, gravity_,
                                                 begin, end);
    };
}

InteractionHandler::ParticleRangeAction DPMBase::particleKick() {
    return [this](std::size_t begin, std::size_t end) {
        kickParticleRange(particles_, 0.5 * timeStep_, rotation_, begin, end);
    };
}

void DPMBase::checkStabilityIfDue() {
    if (stabilityCheckInterval_ > 0 && step_ % stabilityCheckInterval_ == 0) {
        checkStability();
    }
}

void DPMBase::checkStability() {
    // A grain that moves more than its radius in one step passes through contacts unseen. No
    // granular flow at an accepted time step gets near this (a collision at dt = tc/5 would need an
    // overlap of a radius), but an unstable step ejects grains at ever larger speeds, and once they
    // fly free no overlap shows it.
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        const double speed = particles_.velocity[i].norm();
        const double radiiPerStep = speed * timeStep_ / particles_.radius[i];
        if (!(radiiPerStep <= 1.0)) {
            std::ostringstream message;
            message << "runaway speed: particle " << i << " moves " << radiiPerStep
                    << " radii per time step (speed " << speed << " m/s) at t = " << time_
                    << " s; the time step is too large for the contact stiffness or damping";
            throw NumericalInstability(message.str());
        }
    }
    const ContactStatistics stats = contactStatistics();
    if (!(stats.maxRelativeOverlap <= maxRelativeOverlap_)) {
        std::ostringstream message;
        message << "runaway overlap: the largest overlap is " << stats.maxRelativeOverlap
                << " of a particle diameter (limit " << maxRelativeOverlap_ << ") at t = " << time_
                << " s; the time step is too large for the contact stiffness, or the contacts too soft for "
                   "the load";
        throw NumericalInstability(message.str());
    }
    if (!overlapWarned_ && stats.maxRelativeOverlap > overlapWarning_) {
        std::cerr << "warning: the largest overlap is " << stats.maxRelativeOverlap
                  << " of a particle diameter (above " << overlapWarning_ << ") at t = " << time_
                  << " s: contacts are very soft for this load\n";
        overlapWarned_ = true;
    }
}

int DPMBase::solve() {
    return runTimeLoop(nullptr);
}

int DPMBase::runTimeLoop(RunObserver* observer) {
    try {
        if (!initialized_) {
            initialize();
        }
        const std::uint64_t outputEvery =
            outputInterval_ > 0.0 ? std::max<std::uint64_t>(1, std::llround(outputInterval_ / timeStep_)) : 0;
        writeOutput();
        if (observer) {
            observer->started(*this);
        }
        const std::function<void()> observeBetweenSteps = [this, observer] {
            observer->steppedBetweenSteps(*this);
        };
        // Stop within half a step of timeMax, so round-off in the sum of steps does not add a step.
        while (time_ < timeMax_ - 0.5 * timeStep_ && continueSolve()) {
            if (const std::uint64_t quiet = quietStretchLength(outputEvery, observer); quiet > 0) {
                quietTimeSteps(quiet, observer ? observeBetweenSteps : std::function<void()>());
                stepsInQuietStretches_ += quiet;
                if (observer && observer->stopRequested()) {
                    break;
                }
                continue;
            }
            timeStep();
            if (outputEvery > 0 && step_ % outputEvery == 0) {
                writeOutput();
            }
            if (observer) {
                observer->stepped(*this);
                if (observer->stopRequested()) {
                    break;
                }
            }
        }
        if (observer) {
            observer->finished(*this); // before the driver's summary, which may print
        }
        actionsAfterSolve();
        return 0;
    } catch (const NumericalInstability& error) {
        std::cerr << "error: numerical blow-up: " << error.what() << "\n";
        try {
            std::cerr << "state dumped to " << dumpState(error.what()) << "\n";
        } catch (const std::exception& dumpError) {
            std::cerr << "(the state dump failed too: " << dumpError.what() << ")\n";
        }
        return 3;
    }
}

std::uint64_t DPMBase::quietStretchLength(std::uint64_t outputEvery, const RunObserver* observer) {
    if (!quietStretches_) {
        return 0;
    }
    // Short enough that the progress line and a stop signal are seen several times a second.
    constexpr std::uint64_t longestStretch = 1000;
    std::uint64_t steps = std::min(longestStretch, stepsWithoutActions());
    steps = std::min(steps, stepsBeforeMultipleOf(outputEvery));
    if (observer) {
        steps = std::min(steps, observer->stepsNeedingOnlyWalls(*this));
    }
    // The loop's end is a comparison of times, which round-off may move by a step: the last
    // steps before it are single.
    return std::min(steps, stepsSurelyBefore(timeMax_ - 0.5 * timeStep_));
}

std::uint64_t DPMBase::stepsSurelyBefore(double time) const {
    const double whole = std::floor((time - time_) / timeStep_);
    // (Also 0 for a NaN, or a time step of zero before initialize().)
    return whole > 2.0 && std::isfinite(whole) ? static_cast<std::uint64_t>(whole) - 2 : 0;
}

std::string DPMBase::stateDumpPath() const {
    return outputDirectory_ + "/" + name_ + "_blowup.csv";
}

std::string DPMBase::dumpState(const std::string& reason) {
    const std::string path = stateDumpPath();
    writeParticleStateCsv(path, particles_, time_, step_, reason);
    return path;
}

double DPMBase::totalEnergy() const {
    double potential = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        potential -= particles_.mass[i] * gravity_.dot(particles_.position[i]);
    }
    return particles_.kineticEnergy() + contactStatistics().elasticEnergy + potential;
}

} // namespace janssen
