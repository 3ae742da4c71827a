#pragma once
/// \file DPMBase.h
/// The simulation: it owns species, particles, walls and interactions, and runs the time loop.
/// An experiment is a subclass that overrides the hooks (MercuryDPM's driver pattern):
///
///     class Drop : public janssen::DPMBase {
///         void setupInitialConditions() override { /* species, walls, particles */ }
///         void actionsAfterTimeStep() override   { /* measure, move things */ }
///         void writeOutput() override            { /* called every output interval */ }
///     };
///
/// Time integration is velocity Verlet for translation and rotation (kick, drift, forces, kick).
/// The time step is set directly or as a fraction of the smallest contact time of the scene.
///
/// A driver's main() is `Drop run; return run.solve(argc, argv);`: the command line, config files
/// and output files are handled in Kernel/IO (see IO/CommandLine.h and Documentation/Output.md).
/// A driver declares the config keys it reads in declareConfig and reads them with config():
///
///     void declareConfig(ConfigSchema& schema) override {
///         DPMBase::declareConfig(schema);
///         schema.addDouble("column.width", 0.025, "m", "box width", Range::positive());
///     }
///     void setupInitialConditions() override {
///         const double width = config().get<double>("column.width");
///         ... species, walls, particles ...
///         setDomain({Vec3(0, 0, 0), Vec3(width, width, 0.3)}); // where VTK draws the walls
///         csv().addColumn("bed_height", "m", [this] { return bedHeight(); }); // a column of <name>.csv
///     }

#include "IO/Config.h"
#include "IO/CsvColumns.h"
#include "Interactions/InteractionHandler.h"
#include "Math/AxisAlignedBox.h"
#include "Math/RandomGenerator.h"
#include "Particles/ParticleHandler.h"
#include "Species/SpeciesHandler.h"
#include "Walls/WallHandler.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

namespace janssen {

class RunObserver;

/// The simulation: owns species, particles, walls and contact lists, and runs the velocity-Verlet time
/// loop with hooks that drivers override (see the file comment).
class DPMBase {
public:
    DPMBase() = default;
    virtual ~DPMBase() = default;
    DPMBase(const DPMBase&) = delete;
    DPMBase& operator=(const DPMBase&) = delete;

    /// Sets up (unless already initialised), then steps until timeMax or until continueSolve()
    /// returns false. Returns 0 on success and 3 after a numerical blow-up, which it reports on
    /// stderr together with the file it dumped the state to.
    int solve();

    /// Runs as a program: parses the command line (--config, --set, --output, --restart, --help),
    /// resolves the config, applies the standard keys, runs with CSV/VTK/restart output and a
    /// progress line, and returns the exit code: 0 success, 1 runtime error, 2 bad input (command
    /// line, config, restart file; every problem one line on stderr), 3 numerical blow-up, 128 +
    /// signal number after SIGINT/SIGTERM. Defined in IO/SolveFromCommandLine.cpp.
    int solve(int argc, char** argv);

    /// Declares the config keys the simulation reads. Drivers add their own and call the base,
    /// which declares the standard [time], [output] and [random] keys (IO/StandardConfig.h).
    virtual void declareConfig(ConfigSchema& schema);
    /// The resolved config, available from setupInitialConditions on. Without solve(argc, argv) or
    /// setConfig, initialize() fills it with the defaults (and then applies no standard key: the
    /// setters stay in charge).
    const Config& config() const;
    /// Replaces the config (e.g. in tests); applyStandardKeys (IO/StandardConfig.h) applies its keys.
    void setConfig(Config config) { config_ = std::move(config); }
    /// A config with every declared key at its default.
    Config defaultConfig();

    /// The columns a driver adds to the CSV time series, besides the standard ones.
    CsvColumns& csv() { return csvColumns_; }
    /// See csv().
    const CsvColumns& csv() const { return csvColumns_; }
    /// The region the scene lives in; VTK output draws the walls as polygons clipped to it. Unset,
    /// the particles' bounding box padded by one largest diameter is used.
    void setDomain(const AxisAlignedBox& domain) { domain_ = domain; }
    /// The domain set by setDomain, if any.
    const std::optional<AxisAlignedBox>& domain() const { return domain_; }

    /// Calls setupInitialConditions (once), checks the scene, chooses the time step, builds the
    /// contact lists and computes the initial forces. Throws std::invalid_argument on a bad scene.
    void initialize();
    /// True once initialize() (or resumeWithoutForceEvaluation) has run.
    bool isInitialized() const { return initialized_; }
    /// One velocity-Verlet step, with the before/after hooks. Throws NumericalInstability.
    void timeStep();
    /// `count` velocity-Verlet steps with no hook between them (no actionsBeforeTimeStep or
    /// actionsAfterTimeStep, no output): the trajectory is the same bit for bit as `count` calls
    /// of timeStep() in a scene whose hooks do nothing. On one thread each step's force loop
    /// then also does the next step's first half kick and drift, chunk by chunk, instead of a
    /// pass of its own; on several, the steps of a range-balancer window run in one thread-team
    /// job (InteractionHandler::moveAndComputeForcesForSteps). The particles are at a whole step
    /// again when the call returns (and after a NumericalInstability, half a step ahead). The
    /// walls' forces are those of the last step when it returns; between its steps (for the walls'
    /// own kicks) they are sure to be up to date only if a wall is moved by its force
    /// (BaseWall::movedByItsForce; several threads then add them up after every step). Stretches
    /// end at the stability checks. `afterEachStep`, if given, is called at the end of every step,
    /// where a single step's actionsAfterTimeStep would run: it may read the walls (whose forces
    /// are then set after every step, and steps do not pair), the clock and the driver's scalars,
    /// not the particles, which are half a step ahead. Throws NumericalInstability.
    void quietTimeSteps(std::uint64_t count, const std::function<void()>& afterEachStep = {});

    // ---- Hooks for drivers ----
    /// Creates the scene: species, walls and particles (and CSV columns, domain). Called once, by
    /// initialize(); a restart (--restart) calls it too and then replaces the particles and the
    /// walls' states with those of the file.
    virtual void setupInitialConditions() {}
    /// Called at the start of every step, before the first kick (e.g. to change a wall's motion).
    virtual void actionsBeforeTimeStep() {}
    /// Called at the end of every step, after the forces and the second kick (e.g. to measure).
    virtual void actionsAfterTimeStep() {}
    /// Called after initialisation and then every output interval.
    virtual void writeOutput() {}
    /// Return false to end the run early (e.g. once a bed has settled).
    virtual bool continueSolve() const { return true; }
    /// How many of the steps after the current one would run actionsBeforeTimeStep and
    /// actionsAfterTimeStep without doing anything, and leave continueSolve() as it is: the time
    /// loop may take them as one quiet stretch (quietTimeSteps), the same bits as single steps.
    /// The default, 0, runs the hooks every step. Called before every step or stretch.
    virtual std::uint64_t stepsWithoutActions() { return 0; }
    /// Called once after the last step (also when a signal stopped the run), e.g. for a summary.
    virtual void actionsAfterSolve() {}
    /// Writes the state after a blow-up; returns the file it wrote. The default writes a CSV of the
    /// particles to stateDumpPath().
    virtual std::string dumpState(const std::string& reason);

    // ---- Settings ----
    /// The run's name: the stem of its output files (`<name>.csv`, ...).
    void setName(std::string name) { name_ = std::move(name); }
    /// See setName().
    const std::string& name() const { return name_; }
    /// The folder output files go to (default: the current folder).
    void setOutputDirectory(std::string directory) { outputDirectory_ = std::move(directory); }
    /// See setOutputDirectory().
    const std::string& outputDirectory() const { return outputDirectory_; }
    /// The gravitational acceleration [m/s^2] (default (0, 0, -9.81)).
    void setGravity(const Vec3& gravity) { gravity_ = gravity; }
    /// See setGravity().
    const Vec3& gravity() const { return gravity_; }
    /// The simulation time at which solve() stops [s].
    void setTimeMax(double timeMax) { timeMax_ = timeMax; }
    /// See setTimeMax().
    double timeMax() const { return timeMax_; }
    /// Fixes the time step [s]. Overrides any fraction.
    void setTimeStep(double timeStep);
    /// Time step = fraction x smallest contact time of the scene (default 1/50).
    void setTimeStepFraction(double fraction);
    /// Time between writeOutput calls [s]; <= 0 means only at the start.
    void setOutputInterval(double interval) { outputInterval_ = interval; }
    /// See setOutputInterval().
    double outputInterval() const { return outputInterval_; }
    /// Renumbers the particles by linked cell every `steps` steps (0 = never, the default), for
    /// memory locality in large or multi-threaded runs. Particle indices then change during the run.
    void setSortInterval(std::uint64_t steps) { sortInterval_ = steps; }
    /// Steps between blow-up checks of the overlaps (the NaN check runs every step).
    void setStabilityCheckInterval(std::uint64_t steps) { stabilityCheckInterval_ = steps; }
    /// Lets solve() take the steps in which no hook or output has work (stepsWithoutActions,
    /// RunObserver::stepsNeedingOnlyWalls) as quiet stretches (on, the default): the same
    /// trajectory and output bit for bit, and faster. Off: one timeStep() at a time.
    void setQuietStretches(bool on) { quietStretches_ = on; }
    /// See setQuietStretches().
    bool quietStretches() const { return quietStretches_; }
    /// How many of solve()'s steps so far it took in quiet stretches.
    std::uint64_t stepsInQuietStretches() const { return stepsInQuietStretches_; }
    /// Overlap / diameter above which the run is declared blown up (default 0.5).
    void setMaxRelativeOverlap(double limit) { maxRelativeOverlap_ = limit; }
    /// Overlap / diameter above which a warning is printed once (default 0.1).
    void setOverlapWarningThreshold(double threshold) { overlapWarning_ = threshold; }

    // ---- State ----
    /// The simulation time [s].
    double time() const { return time_; }
    /// The number of steps taken.
    std::uint64_t step() const { return step_; }
    /// The steps after the current one before the next whose number is a multiple of `every`
    /// (the largest count for every = 0): the steps in which an action due every `every` steps
    /// does nothing.
    std::uint64_t stepsBeforeMultipleOf(std::uint64_t every) const {
        return every > 0 ? every - step_ % every - 1 : std::numeric_limits<std::uint64_t>::max();
    }
    /// How many more steps surely end before simulated time `time`, whatever the round-off in the
    /// sum of the steps: the whole steps before it less two (0 if that is not positive). The
    /// steps in which an action due at `time` does nothing.
    std::uint64_t stepsSurelyBefore(double time) const;
    /// The time step chosen by initialize() [s] (zero before).
    double timeStepSize() const { return timeStep_; }
    /// Smallest contact time over the species pairs that the scene's particles and walls use.
    double smallestContactTime() const;
    /// Restores time and step counter (restart files).
    void setClock(double time, std::uint64_t step) {
        time_ = time;
        step_ = step;
    }

    /// The species and their pair laws.
    SpeciesHandler& species() { return species_; }
    /// The species and their pair laws.
    const SpeciesHandler& species() const { return species_; }
    /// The particles.
    ParticleHandler& particles() { return particles_; }
    /// The particles.
    const ParticleHandler& particles() const { return particles_; }
    /// The walls.
    WallHandler& walls() { return walls_; }
    /// The walls.
    const WallHandler& walls() const { return walls_; }
    /// The contact lists and force loops.
    InteractionHandler& interactions() { return interactions_; }
    /// The contact lists and force loops.
    const InteractionHandler& interactions() const { return interactions_; }
    /// The simulation's random generator (seeded by random.seed).
    RandomGenerator& random() { return random_; }
    /// The simulation's random generator.
    const RandomGenerator& random() const { return random_; }

    /// Contact counts, overlaps and elastic energy of the current contacts.
    ContactStatistics contactStatistics() const {
        return interactions_.statistics(particles_, walls_, species_);
    }
    /// Kinetic plus elastic energy plus potential energy in gravity (zero at the origin).
    double totalEnergy() const;

    /// After particles or walls were added or moved by hand: recompute lists and forces.
    void refreshForces();

    // ---- Restart files (see IO/RestartFile.h) ----
    /// Marks the simulation initialised with this time step (setupInitialConditions is not called
    /// again) and rebuilds the contact lists, taking in any springs given to restoreSprings, but
    /// computes no forces: the restored particles and walls already hold the forces of the step they
    /// were saved at, and a force evaluation would advance the restored springs a second time.
    void resumeWithoutForceEvaluation(double timeStep);

protected:
    /// The path a blow-up dump goes to: `<outputDirectory>/<name>_blowup.csv`.
    std::string stateDumpPath() const;

private:
    /// The time loop of both solve()s; `observer` (may be null) sees every step.
    int runTimeLoop(RunObserver* observer);
    /// How many steps the time loop may take next as one quiet stretch (0: a single step next).
    std::uint64_t quietStretchLength(std::uint64_t outputEvery, const RunObserver* observer);
    /// One step without the hooks.
    void advanceOneStep();
    /// A step's start: the walls' first half kick and drift, the clock. True if it renumbers.
    bool startStep();
    /// A step's end after the forces: the walls' second half kick.
    void finishStep();
    /// True if the next startStep will move no wall and renumber nothing (paired quiet steps).
    bool nextStepStill() const;
    /// The time loop's first half kick and drift of a range of particles, and its second half kick.
    InteractionHandler::ParticleRangeMove particleMove();
    InteractionHandler::ParticleRangeAction particleKick();
    /// The second half kick and the next step's move and m g (kickAndStartNextStepParticleRange).
    InteractionHandler::ParticleRangeMove particleKickAndMoveAhead();
    void checkStabilityIfDue();
    void checkStability();

    std::optional<Config> config_;
    CsvColumns csvColumns_;
    std::optional<AxisAlignedBox> domain_;
    std::string name_ = "simulation";
    std::string outputDirectory_ = ".";
    SpeciesHandler species_;
    ParticleHandler particles_;
    WallHandler walls_;
    InteractionHandler interactions_;
    RandomGenerator random_;
    Vec3 gravity_ = Vec3(0.0, 0.0, -9.81);
    double time_ = 0.0;
    std::uint64_t step_ = 0;
    double timeStep_ = 0.0;
    double requestedTimeStep_ = 0.0;
    double timeStepFraction_ = 1.0 / 50.0;
    double timeMax_ = 0.0;
    double outputInterval_ = 0.0;
    std::uint64_t stabilityCheckInterval_ = 1000;
    std::uint64_t sortInterval_ = 0;
    double maxRelativeOverlap_ = 0.5;
    bool quietStretches_ = true;
    std::uint64_t stepsInQuietStretches_ = 0;
    double overlapWarning_ = 0.1;
    bool overlapWarned_ = false;
    bool rotation_ = true;
    bool initialized_ = false;
};

} // namespace janssen
