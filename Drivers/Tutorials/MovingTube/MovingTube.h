#pragma once
/// \file MovingTube.h
/// The moving tube of Bertho et al. (PRL 90, 144301, 2003), the experiment of Sec. I B of
/// Windows-Yule et al. (2019): grains rest in a vertical tube on a fixed base, the tube's walls are
/// pulled along their own plane at a constant velocity, and the apparent mass F_base / g on the base
/// is recorded. Here the tube is square (side D), its four walls are infinite planes, and a run has
/// one of two stages:
///
///   pour  (tube.bed_file empty): grains fall into the tube and settle; the settled bed is written
///         to <output>/<name>_bed.restart and the run ends.
///   move  (tube.bed_file = that file): the bed is loaded, the four side walls translate vertically
///         at tube.wall_velocity (positive: up) for tube.move_time, the base stays put.
///
///     MovingTube --output runs/tube/bed
///     MovingTube --output runs/tube/up --set tube.bed_file=runs/tube/bed/MovingTube_bed.restart
///                --set tube.wall_velocity=1e-3       (one command line)
///
/// Documentation/WritingADriver.md is a tutorial built on this file.

#include "DPMBase.h"
#include "IO/RestartFile.h"
#include "Particles/RandomInsertion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace janssen {

class MovingTube : public DPMBase {
public:
    enum class Stage { Pour, Move };

    // ---- 1. The config keys: everything a user may change, with unit and allowed range ----
    void declareConfig(ConfigSchema& schema) override {
        DPMBase::declareConfig(schema); // [time], [output], [random], [parallel]
        schema.setDefault("output.name", std::string("MovingTube"));
        schema.setDefault("time.max", 10.0); // a safety net: both stages end by themselves
        schema.setDefault("output.csv_interval", 0.005);
        schema.setDefault("output.vtk_interval", 0.01); // frames for ParaView

        schema.addDouble("tube.width", 0.025, "m", "side D of the square tube", Range::positive());
        schema.addString(
            "tube.bed_file", "",
            "empty: pour a bed and save it as <output>/<name>_bed.restart; otherwise the settled "
            "bed to start from, whose side walls then move");
        schema.addDouble("tube.wall_velocity", 1e-3, "m/s",
                         "vertical velocity of the four side walls (positive: up; only with a bed file)");
        schema.addDouble("tube.move_time", 0.3, "s", "how long the walls move", Range::positive());

        schema.addInteger("particles.count", 1200, "", "number of grains", Range::atLeast(1));
        schema.addDouble("particles.diameter", 5e-3, "m", "mean grain diameter d", Range::positive());
        schema.addDouble("particles.polydispersity", 0.05, "", "diameters uniform in d (1 -+ polydispersity)",
                         Range::rightOpen(0.0, 1.0));
        schema.addDouble("particles.density", 2500.0, "kg/m^3", "grain density", Range::positive());

        schema.addDouble("species.contact_time", 1e-4, "s", "contact time tc of every contact",
                         Range::positive());
        schema.addDouble("species.restitution", 0.8, "", "normal restitution", Range::leftOpen(0.0, 1.0));
        schema.addDouble("species.friction", 0.5, "", "grain-grain sliding friction mu",
                         Range::nonNegative());
        schema.addDouble("species.wall_friction", 0.5, "", "grain-wall sliding friction mu_w",
                         Range::nonNegative());

        schema.addDouble("pour.insertion_fraction", 0.3, "",
                         "solid fraction of the column the grains are inserted in",
                         Range::leftOpen(0.0, 0.5));
        schema.addDouble("pour.rest_energy", 1e-6, "",
                         "the bed is at rest while its kinetic energy / (M g d) stays below this",
                         Range::positive());
        schema.addDouble("pour.rest_time", 0.05, "s", "how long the bed must stay at rest",
                         Range::positive());
    }

    // ---- 2. The scene: species, walls, grains, output columns ----
    void setupInitialConditions() override {
        width_ = config().get<double>("tube.width");
        diameter_ = config().get<double>("particles.diameter");
        buildSpeciesAndWalls();

        const std::string bedFile = config().get<std::string>("tube.bed_file");
        if (bedFile.empty()) {
            pourGrains();
        } else {
            loadBed(bedFile);
        }
        // VTK draws the infinite walls clipped to this box; the top is the insertion column's top.
        setDomain({Vec3(0, 0, 0), Vec3(width_, width_, std::max(pourTop_, bedTop()))});
        addCsvColumns();
    }

    // ---- 3. What happens during the run ----
    void actionsAfterTimeStep() override {
        if (stage_ == Stage::Pour && !finished_ && bedIsAtRest()) {
            printForceBalance("settled");
            const auto path = std::filesystem::path(outputDirectory()) / (name() + "_bed.restart");
            writeRestartFile(path.string(), *this, config().toIni());
            std::printf("settled bed written to %s\n", path.string().c_str());
            finished_ = true;
        }
        if (stage_ == Stage::Move && time() >= moveStart_ + config().get<double>("tube.move_time")) {
            finished_ = true;
        }
    }

    bool continueSolve() const override { return !finished_; }

    // The steps in which the hook above has nothing to do: the time loop takes them as one quiet
    // stretch (DPMBase::quietTimeSteps), the same bits and faster.
    std::uint64_t stepsWithoutActions() override {
        if (finished_) {
            return 0;
        }
        if (stage_ == Stage::Pour) {
            return stepsBeforeMultipleOf(restCheckInterval());
        }
        // The move ends at a set time.
        return stepsSurelyBefore(moveStart_ + config().get<double>("tube.move_time"));
    }

    void actionsAfterSolve() override {
        if (!finished_) {
            std::printf("stopped at t = %.4f s before the %s stage was over\n", time(),
                        stage_ == Stage::Pour ? "pour" : "move");
        }
        if (stage_ == Stage::Move) {
            std::printf("the side walls moved %.4g m at %.4g m/s\n", wallShift(), wallVelocity_);
            printForceBalance("end");
        }
    }

    // ---- Measurements (public, so that tests can read them) ----
    Stage stage() const { return stage_; }
    /// F_base: the vertical force of the grains on the base [N].
    double baseForce() const { return -base_->force().z(); }
    /// The vertical force of the four side walls on the grains [N] (positive: they hold grains up).
    double sideWallForce() const {
        double sum = 0.0;
        for (const InfiniteWall* wall : sideWalls_) {
            sum -= wall->force().z();
        }
        return sum;
    }
    /// The grains' total mass M [kg]. No grain is added or removed once the run steps, so it is
    /// summed at the first call (after a --restart has put its grains in), not at every step that
    /// reads the apparent_mass_over_mass column.
    double mass() const {
        if (!mass_) {
            mass_ = particles().totalMass();
        }
        return *mass_;
    }
    double weight() const { return mass() * gravity().norm(); }
    /// The apparent mass F_base / g that a balance under the base would show [kg].
    double apparentMass() const { return baseForce() / gravity().norm(); }
    /// How far the side walls have moved since the move began [m].
    double wallShift() const { return sideWalls_[0]->origin().z() - wallStartHeight_; }
    /// Twice the mass-weighted mean height of the grain centres: the height of a uniform bed [m].
    double bedHeight() const {
        double sum = 0.0;
        for (std::size_t i = 0; i < particles().size(); ++i) {
            sum += particles().mass[i] * particles().position[i].z();
        }
        return 2.0 * sum / mass();
    }

private:
    void buildSpeciesAndWalls() {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = config().get<double>("species.contact_time");
        law.restitution = config().get<double>("species.restitution");
        law.slidingFriction = config().get<double>("species.friction");
        grains_ = species().add(
            {"grain", config().get<double>("particles.density"), LinearViscoelasticFrictionLaw(law)});
        // Walls have no mass of their own; the grain-wall pair gets its own friction mu_w.
        law.slidingFriction = config().get<double>("species.wall_friction");
        const SpeciesIndex wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        species().setPairLaw(grains_, wall, LinearViscoelasticFrictionLaw(law));

        // Each wall is a plane through `origin` with its normal pointing out of the tube.
        base_ = &walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        sideWalls_[0] = &walls().emplace<InfiniteWall>("x0", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        sideWalls_[1] = &walls().emplace<InfiniteWall>("x1", wall, Vec3(1, 0, 0), Vec3(width_, 0, 0));
        sideWalls_[2] = &walls().emplace<InfiniteWall>("y0", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        sideWalls_[3] = &walls().emplace<InfiniteWall>("y1", wall, Vec3(0, 1, 0), Vec3(0, width_, 0));
    }

    void pourGrains() {
        RandomInsertionSettings insertion;
        insertion.count = config().get<std::size_t>("particles.count");
        insertion.meanDiameter = diameter_;
        insertion.polydispersity = config().get<double>("particles.polydispersity");
        insertion.species = grains_;
        insertion.density = config().get<double>("particles.density");
        // A column tall enough to hold every grain at the insertion fraction; centres keep half a
        // diameter from the walls, so the fraction refers to the area they can reach.
        const double grainVolume = std::numbers::pi / 6.0 * std::pow(diameter_, 3);
        const double reachableArea = std::pow(width_ - diameter_, 2);
        pourTop_ = static_cast<double>(insertion.count) * grainVolume /
                       (config().get<double>("pour.insertion_fraction") * reachableArea) +
                   diameter_;
        insertRandomSpheres(particles(), {Vec3(0, 0, 0), Vec3(width_, width_, pourTop_)}, insertion,
                            random());
        stage_ = Stage::Pour;
    }

    void loadBed(const std::string& path) {
        // applyRestart matches the file's walls to ours by name and normal, and puts back the grains,
        // their contact springs and the clock, so time goes on from the moment the bed settled.
        applyRestart(readRestartFile(path), *this);
        if (std::abs(sideWalls_[1]->origin().x() - width_) > 1e-12) {
            throw std::invalid_argument("the bed in '" + path + "' is " +
                                        std::to_string(sideWalls_[1]->origin().x()) +
                                        " m wide, but tube.width = " + std::to_string(width_) + " m");
        }
        wallVelocity_ = config().get<double>("tube.wall_velocity");
        moveStart_ = time();
        for (InfiniteWall* wall : sideWalls_) {
            // An infinite vertical plane moved along itself stays where it is for every grain: only
            // the velocity of its surface changes, and that is what the friction force sees.
            wall->setConstantVelocity(Vec3(0, 0, wallVelocity_), moveStart_);
        }
        wallStartHeight_ = sideWalls_[0]->origin().z();
        stage_ = Stage::Move;
        std::printf(
            "loaded the bed '%s' (%zu grains) at t = %.4f s; the side walls move at %.4g m/s for %.4g s\n",
            path.c_str(), particles().size(), time(), wallVelocity_, config().get<double>("tube.move_time"));
    }

    void addCsvColumns() {
        // Every row of <name>.csv is an average over output.csv_interval (the time column is its middle).
        // These read the walls and the driver's own numbers (the bed's mass among them), never where
        // a grain is or how fast it moves, so they may be read between the steps of a quiet stretch.
        constexpr Sampling wallsOnly = Sampling::EveryStepWalls;
        csv().addColumn(
            "stage", "", [this] { return stage_ == Stage::Pour ? 0.0 : 1.0; }, wallsOnly);
        csv().addColumn(
            "wall_velocity", "m/s", [this] { return sideWalls_[0]->velocity().z(); }, wallsOnly);
        csv().addColumn(
            "wall_shift", "m", [this] { return wallShift(); }, wallsOnly);
        csv().addColumn(
            "F_base", "N", [this] { return baseForce(); }, wallsOnly);
        csv().addColumn(
            "F_side_walls", "N", [this] { return sideWallForce(); }, wallsOnly);
        csv().addColumn(
            "apparent_mass", "kg", [this] { return apparentMass(); }, wallsOnly);
        csv().addColumn(
            "apparent_mass_over_mass", "", [this] { return apparentMass() / mass(); }, wallsOnly);
        // bedHeight() loops over every grain: read it at a few steps per row, not every step.
        csv().addColumn(
            "H_measured", "m", [this] { return bedHeight(); }, Sampling::Spread);
    }

    /// Steps between two checks of bedIsAtRest: summing the kinetic energy costs a loop over the
    /// grains, and once per millisecond is enough.
    std::uint64_t restCheckInterval() const {
        return std::max<std::uint64_t>(1, std::llround(1e-3 / timeStepSize()));
    }

    /// True once the kinetic energy has stayed below pour.rest_energy x M g d for pour.rest_time.
    bool bedIsAtRest() {
        if (step() % restCheckInterval() != 0) {
            return false;
        }
        const double relativeEnergy = particles().kineticEnergy() / (weight() * diameter_);
        if (relativeEnergy >= config().get<double>("pour.rest_energy")) {
            restSince_.reset();
        } else if (!restSince_) {
            restSince_ = time();
        }
        return restSince_ && time() - *restSince_ >= config().get<double>("pour.rest_time");
    }

    double bedTop() const {
        double top = 0.0;
        for (std::size_t i = 0; i < particles().size(); ++i) {
            top = std::max(top, particles().position[i].z() + particles().radius[i]);
        }
        return top;
    }

    void printForceBalance(const char* when) const {
        std::printf("%s at t = %.4f s: M = %.5g kg, M g = %.5g N, F_base = %.5g N, apparent mass = %.5g kg = "
                    "%.4f M, side walls hold %.4f M g, balance error %.1e, bed height %.4g m\n",
                    when, time(), mass(), weight(), baseForce(), apparentMass(), apparentMass() / mass(),
                    sideWallForce() / weight(), (baseForce() + sideWallForce() - weight()) / weight(),
                    bedHeight());
    }

    double width_ = 0.0;
    double diameter_ = 0.0;
    double pourTop_ = 0.0;
    mutable std::optional<double> mass_; ///< see mass()
    SpeciesIndex grains_ = 0;
    InfiniteWall* base_ = nullptr;
    std::array<InfiniteWall*, 4> sideWalls_{};
    Stage stage_ = Stage::Pour;
    double wallVelocity_ = 0.0;
    double moveStart_ = 0.0;
    double wallStartHeight_ = 0.0;
    std::optional<double> restSince_;
    bool finished_ = false;
};

} // namespace janssen
