#include "JanssenBed.h"

#include "CG/StressProfiles.h"
#include "IO/RestartFile.h"
#include "Particles/RandomInsertion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>

namespace janssen {

void JanssenBed::declareConfig(ConfigSchema& schema) {
    DPMBase::declareConfig(schema);
    schema.setDefault("output.name", std::string("janssen"));
    schema.setDefault("time.max", 100.0);

    schema.addDouble("box.width", 0.025, "m", "initial width W0 of the box (x)", Range::positive());
    schema.addDouble("box.depth", 0.025, "m", "depth D0 of the box (y)", Range::positive());
    schema.addDouble("box.model_height", 0.75, "m",
                     "H0 of the model height H = H0 W0 / W (paper: the box height, 0.75 m)",
                     Range::positive());

    schema.addInteger("particles.count", 3183, "", "number of particles N", Range::atLeast(1));
    schema.addDouble("particles.diameter", 5e-3, "m", "mean particle diameter d", Range::positive());
    schema.addDouble("particles.polydispersity", 0.05, "", "diameters uniform in d (1 -+ polydispersity)",
                     Range::rightOpen(0.0, 1.0));
    schema.addDouble("particles.density", 2500.0, "kg/m^3", "particle density rho", Range::positive());

    schema.addDouble("species.contact_time", 1e-4, "s", "contact time tc of every contact (paper: 1e-6 s)",
                     Range::positive());
    schema.addDouble("species.restitution", 0.8, "", "normal restitution e", Range::leftOpen(0.0, 1.0));
    schema.addDouble("species.friction", 0.5, "", "particle-particle sliding friction mu",
                     Range::nonNegative());
    schema.addDouble("species.wall_friction", 0.5, "", "particle-wall sliding friction mu_w",
                     Range::nonNegative());
    schema.addString("species.stiffness_mode", "contact_time",
                     "contact_time: k from each pair's reduced mass (paper); stiffness: k from the mean "
                     "particle's mass for every pair",
                     {"contact_time", "stiffness"});

    schema.addString("fill.protocol", "drop",
                     "drop: all particles inserted at once and dropped; batches: poured in batches, each "
                     "inserted on top of the bed once the previous one has calmed down",
                     {"drop", "batches"});
    schema.addInteger("fill.batches", 10, "", "number of batches of the batches protocol", Range::atLeast(1));
    schema.addDouble("fill.batch_energy", 1e-4, "",
                     "batches: the next batch comes when the kinetic energy / (M g d) is below this",
                     Range::positive());
    schema.addDouble("fill.insertion_fraction", 0.3, "",
                     "solid volume fraction of the region particles are inserted in",
                     Range::leftOpen(0.0, 0.5));
    schema.addDouble("fill.rest_energy", 1e-6, "",
                     "the bed is at rest while its kinetic energy / (M g d) stays below this",
                     Range::positive());
    schema.addDouble("fill.rest_time", 0.05, "s", "how long the bed must stay at rest to count as settled",
                     Range::nonNegative());
    schema.addDouble("fill.max_time", 5.0, "s",
                     "after the last insertion, declare the bed settled (with a warning) after this long",
                     Range::positive());
    schema.addString("fill.bed_file", "",
                     "a settled-bed restart file to start from instead of pouring (written by any Janssen "
                     "driver as <output>/<name>_bed.restart)");
    schema.addBool("fill.save_bed", true, "write the settled bed to <output>/<name>_bed.restart");
    schema.addBool("fill.resettle", false,
                   "let a bed read from fill.bed_file settle again (fill.rest_energy, fill.rest_time) under "
                   "this run's species before the stroke, e.g. after changing species.contact_time; the "
                   "resettled bed is saved if fill.save_bed");

    schema.addBool("cg.profiles", false,
                   "write coarse-grained vertical profiles (sigma_xx, sigma_yy, sigma_zz, K = sigma_xx / "
                   "sigma_zz in the bulk, wall traction ratio, packing fraction) as <name>_profile_<k>.csv, "
                   "and <name>_settled_profile.csv when the bed has settled");
    schema.addDouble("cg.interval", 0.05, "s", "time between profiles", Range::positive());
    schema.addDouble("cg.width", 2.5e-3, "m",
                     "width w of the Gaussian CG kernel (cut off at 3 w; d/2 is usual)", Range::positive());
    schema.addInteger("cg.points", 200, "", "points of each profile along z", Range::atLeast(2));
    schema.addDouble("cg.bulk_margin", 5e-3, "m",
                     "the bulk profiles and K leave out this much next to each side wall",
                     Range::nonNegative());

    // The stroke keys of both dynamic drivers live here too, so that one config file serves all
    // three drivers (StaticBed ignores them, MovingWall reads [wall], FreeWall [free_wall]).
    schema.addDouble("wall.velocity", 0.1, "m/s",
                     "MovingWall: outward velocity v_w of the x = W wall (paper: 5e-4 .. 0.5)",
                     Range::positive());
    schema.addDouble("wall.end_width", 0.125, "m",
                     "MovingWall: the stroke ends when W reaches this (paper: ~0.25)", Range::positive());
    schema.addDouble("free_wall.mass_ratio", 0.25, "",
                     "FreeWall: wall mass M_w / bed mass M_p (paper: 1/16 .. 1)", Range::positive());
    schema.addDouble("free_wall.base_friction", 0.5, "",
                     "FreeWall: Coulomb friction between the wall and the base", Range::nonNegative());
    schema.addDouble("free_wall.rest_time", 0.05, "s",
                     "FreeWall: the run ends once the released wall stood still this long",
                     Range::positive());
    schema.addDouble("free_wall.end_width", 0.25, "m",
                     "FreeWall: the run ends when W reaches this (compared once per ms)", Range::positive());
}

void JanssenBed::setupInitialConditions() {
    initialWidth_ = config().get<double>("box.width");
    depth_ = config().get<double>("box.depth");
    initialHeight_ = config().get<double>("box.model_height");
    diameter_ = config().get<double>("particles.diameter");
    buildSpecies();
    buildWalls();

    const std::string bedFile = config().get<std::string>("fill.bed_file");
    const auto count = config().get<std::size_t>("particles.count");
    if (!bedFile.empty()) {
        loadSettledBed(bedFile);
        mustSettle_ = config().get<bool>("fill.resettle");
        particlesToInsert_ = 0;
    } else if (config().get<std::string>("fill.protocol") == "drop") {
        insertBatch(count, 0.0);
        particlesToInsert_ = 0;
    } else {
        const auto batches = config().get<std::size_t>("fill.batches");
        batchSize_ = (count + batches - 1) / batches;
        particlesToInsert_ = count;
        const std::size_t first = std::min(batchSize_, particlesToInsert_);
        insertBatch(first, 0.0);
        particlesToInsert_ -= first;
    }
    const double top = std::max(bedTop(), initialHeight_);
    setDomain({Vec3(0, 0, 0), Vec3(std::max(initialWidth_, width()), depth_, top)});
    registerColumns();
}

void JanssenBed::buildSpecies() {
    const double density = config().get<double>("particles.density");
    LinearViscoelasticFrictionLaw::Parameters law;
    law.contactTime = config().get<double>("species.contact_time");
    law.restitution = config().get<double>("species.restitution");
    law.slidingFriction = config().get<double>("species.friction");
    if (config().get<std::string>("species.stiffness_mode") == "stiffness") {
        law.stiffnessMode = StiffnessMode::ConstantStiffness;
        // The reduced mass of two mean particles; a wall contact of a mean particle then lasts sqrt(2) tc.
        law.referenceMass = 0.5 * density * std::numbers::pi / 6.0 * std::pow(diameter_, 3);
    }
    particleSpecies_ = species().add({"particle", density, LinearViscoelasticFrictionLaw(law)});
    law.slidingFriction = config().get<double>("species.wall_friction");
    wallSpecies_ = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
    species().setPairLaw(particleSpecies_, wallSpecies_, LinearViscoelasticFrictionLaw(law));
}

void JanssenBed::buildWalls() {
    // Outward normals point out of the box, away from the particles.
    base_ = &walls().emplace<InfiniteWall>("base", wallSpecies_, Vec3(0, 0, -1), Vec3(0, 0, 0));
    walls().emplace<InfiniteWall>("x0", wallSpecies_, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    movingWall_ = &makeMovingWall(wallSpecies_, initialWidth_);
    walls().emplace<InfiniteWall>("y0", wallSpecies_, Vec3(0, -1, 0), Vec3(0, 0, 0));
    walls().emplace<InfiniteWall>("y1", wallSpecies_, Vec3(0, 1, 0), Vec3(0, depth_, 0));
}

InfiniteWall& JanssenBed::makeMovingWall(SpeciesIndex wallSpecies, double w) {
    return walls().emplace<InfiniteWall>("x1", wallSpecies, Vec3(1, 0, 0), Vec3(w, 0, 0));
}

void JanssenBed::insertBatch(std::size_t count, double bottom) {
    RandomInsertionSettings insertion;
    insertion.count = count;
    insertion.meanDiameter = diameter_;
    insertion.polydispersity = config().get<double>("particles.polydispersity");
    insertion.species = particleSpecies_;
    insertion.density = config().get<double>("particles.density");
    const double meanVolume = std::numbers::pi / 6.0 * std::pow(diameter_, 3);
    const double fraction = config().get<double>("fill.insertion_fraction");
    const double w = width();
    // Centres stay half a diameter from the side walls, so the fraction refers to that smaller area.
    const double accessibleArea = (w - diameter_) * (depth_ - diameter_);
    const double height = static_cast<double>(count) * meanVolume / (fraction * accessibleArea) + diameter_;
    insertRandomSpheres(particles(), {Vec3(0, 0, bottom), Vec3(w, depth_, bottom + height)}, insertion,
                        random());
    interactions().invalidate();
    batchStartTime_ = time();
}

void JanssenBed::loadSettledBed(const std::string& path) {
    const RestartData bed = readRestartFile(path);
    particles() = bed.particles;
    std::vector<StoredSpring> wallSprings;
    for (std::size_t k = 0; k < bed.walls.size(); ++k) {
        InfiniteWall* wall = walls().find(bed.walls[k].name);
        if (wall == nullptr) {
            throw RestartError("settled bed '" + path + "' has a wall '" + bed.walls[k].name +
                               "' that a Janssen box does not have");
        }
        wall->setState(bed.walls[k].origin, Vec3::Zero());
        std::size_t index = 0;
        while (&walls()[index] != wall) {
            ++index;
        }
        for (const StoredSpring& spring : bed.wallSprings) {
            if (spring.first == k) {
                wallSprings.push_back({static_cast<std::uint32_t>(index), spring.second, spring.spring});
            }
        }
    }
    interactions().restoreSprings(bed.pairSprings, std::move(wallSprings));
    initialWidth_ = width();
    const double fileDepth = walls().find("y1")->origin().y();
    if (std::abs(fileDepth - depth_) > 1e-12) {
        std::cerr << "note: the settled bed has depth " << fileDepth << " m; box.depth = " << depth_
                  << " m is ignored\n";
        depth_ = fileDepth;
    }
    std::printf("loaded settled bed '%s': %zu particles, W = %.4g m, D = %.4g m\n", path.c_str(),
                particles().size(), initialWidth_, depth_);
}

void JanssenBed::registerColumns() {
    // All but H_measured read the walls and the driver's scalars only (the weight is a sum of masses).
    constexpr Sampling wallsOnly = Sampling::EveryStepWalls;
    csv().addColumn(
        "W", "m", [this] { return width(); }, wallsOnly);
    csv().addColumn(
        "H_model", "m", [this] { return modelHeight(); }, wallsOnly);
    csv().addColumn(
        "H_measured", "m", [this] { return measuredHeight(); }, Sampling::Spread);
    csv().addColumn(
        "F_base", "N", [this] { return baseForce(); }, wallsOnly);
    csv().addColumn(
        "F_side_vertical", "N", [this] { return sideWallVerticalForce(); }, wallsOnly);
    csv().addColumn(
        "F_base_over_weight", "", [this] { return baseForce() / weight(); }, wallsOnly);
    for (std::size_t w = 1; w < walls().size(); ++w) {
        const InfiniteWall* wall = &walls()[w];
        csv().addColumn(
            wall->name() + "_normal", "N", [wall] { return wall->normal().dot(wall->force()); }, wallsOnly);
    }
    csv().addColumn(
        "phase", "", [this] { return static_cast<double>(phase_); }, wallsOnly);
}

double JanssenBed::width() const {
    return movingWall_->origin().x();
}

double JanssenBed::baseForce() const {
    return -base_->force().z();
}

double JanssenBed::sideWallVerticalForce() const {
    double sum = 0.0;
    for (std::size_t w = 0; w < walls().size(); ++w) {
        if (&walls()[w] != base_) {
            sum -= walls()[w].force().z();
        }
    }
    return sum;
}

double JanssenBed::weight() const {
    // The sum over the particles is kept until a batch is inserted: the CSV reads it every step.
    if (weightParticleCount_ != particles().size()) {
        weight_ = particles().totalMass() * gravity().norm();
        weightParticleCount_ = particles().size();
    }
    return weight_;
}

double JanssenBed::modelHeight() const {
    return initialHeight_ * initialWidth_ / width();
}

double JanssenBed::measuredHeight() const {
    double massTimesHeight = 0.0;
    for (std::size_t i = 0; i < particles().size(); ++i) {
        massTimesHeight += particles().mass[i] * particles().position[i].z();
    }
    return 2.0 * massTimesHeight / particles().totalMass();
}

double JanssenBed::relativeKineticEnergy() const {
    return particles().kineticEnergy() / (weight() * diameter_);
}

double JanssenBed::bedTop() const {
    double top = 0.0;
    for (std::size_t i = 0; i < particles().size(); ++i) {
        top = std::max(top, particles().position[i].z() + particles().radius[i]);
    }
    return top;
}

void JanssenBed::writeStressProfile(const std::string& path) const {
    StressProfileSettings settings;
    settings.container = {Vec3(0, 0, 0), Vec3(width(), depth_, std::max(bedTop(), 2.0 * diameter_))};
    settings.function = GaussianFunction(config().get<double>("cg.width"));
    settings.points = config().get<std::size_t>("cg.points");
    settings.bulkMargin = config().get<double>("cg.bulk_margin");
    writeCsv(measureStressProfile(*this, settings), path);
}

std::uint64_t JanssenBed::profileInterval() {
    if (!profileEvery_) {
        // Read once: the hooks run every step.
        profileEvery_ = config().get<bool>("cg.profiles")
                            ? std::max<std::uint64_t>(
                                  1, std::llround(config().get<double>("cg.interval") / timeStepSize()))
                            : 0;
    }
    return *profileEvery_;
}

std::uint64_t JanssenBed::settlingCheckInterval() const {
    // Checking the kinetic energy is O(N): do it once per millisecond of simulated time.
    return std::max<std::uint64_t>(1, std::llround(1e-3 / timeStepSize()));
}

std::uint64_t JanssenBed::stepsWithoutActions() {
    std::uint64_t steps = 0;
    if (phase_ == Phase::Filling && mustSettle_) {
        steps = stepsBeforeMultipleOf(settlingCheckInterval());
    } else if (phase_ == Phase::Stroke) {
        steps = strokeStepsWithoutEvent();
    }
    return std::min(steps, stepsBeforeMultipleOf(profileInterval()));
}

void JanssenBed::actionsAfterTimeStep() {
    if (const std::uint64_t every = profileInterval(); every > 0) {
        if (step() % every == 0) {
            const std::string file = name() + "_profile_" + std::to_string(step() / every) + ".csv";
            writeStressProfile((std::filesystem::path(outputDirectory()) / file).string());
        }
    }
    if (phase_ == Phase::Filling) {
        fillingStep();
    } else if (phase_ == Phase::Stroke && !strokeStep()) {
        phase_ = Phase::Done;
        strokeFinished();
    }
}

void JanssenBed::fillingStep() {
    if (mustSettle_ && !bedHasSettled()) {
        return;
    }
    settledTime_ = time();
    printForceBalance("settled");
    if (config().get<bool>("cg.profiles")) {
        writeStressProfile(
            (std::filesystem::path(outputDirectory()) / (name() + "_settled_profile.csv")).string());
    }
    if (mustSettle_ && config().get<bool>("fill.save_bed")) {
        const auto path = std::filesystem::path(outputDirectory()) / (name() + "_bed.restart");
        writeRestartFile(path.string(), *this, config().toIni());
        std::printf("settled bed written to %s\n", path.string().c_str());
    }
    phase_ = startStroke() ? Phase::Stroke : Phase::Done;
}

bool JanssenBed::bedHasSettled() {
    if (step() % settlingCheckInterval() != 0) {
        return false;
    }
    const double energy = relativeKineticEnergy();
    if (particlesToInsert_ > 0) {
        const bool calm = energy < config().get<double>("fill.batch_energy");
        const bool tooLong = time() - batchStartTime_ > 1.0;
        if (calm || tooLong) {
            const std::size_t next = std::min(batchSize_, particlesToInsert_);
            insertBatch(next, bedTop() + 0.5 * diameter_);
            particlesToInsert_ -= next;
        }
        return false;
    }
    if (energy >= config().get<double>("fill.rest_energy")) {
        restSince_.reset();
    } else if (!restSince_) {
        restSince_ = time();
    }
    if (restSince_ && time() - *restSince_ >= config().get<double>("fill.rest_time")) {
        return true;
    }
    if (time() - batchStartTime_ > config().get<double>("fill.max_time")) {
        std::cerr << "warning: the bed did not come to rest within fill.max_time = "
                  << config().get<double>("fill.max_time")
                  << " s after the last insertion (kinetic energy / (M g d) = " << energy
                  << "); going on with it as it is\n";
        return true;
    }
    return false;
}

void JanssenBed::printForceBalance(const std::string& when) const {
    const double mg = weight();
    const double base = baseForce();
    const double side = sideWallVerticalForce();
    std::printf(
        "%s at t = %.4f s: N = %zu, W = %.4g m, M g = %.5g N, F_base = %.5g N (%.4f M g), side walls "
        "carry %.5g N (%.4f M g), balance error (F_base + side - M g) / M g = %.2e, H_measured = %.4g m\n",
        when.c_str(), time(), particles().size(), width(), mg, base, base / mg, side, side / mg,
        (base + side - mg) / mg, measuredHeight());
}

void JanssenBed::actionsAfterSolve() {
    if (phase_ != Phase::Done) {
        std::printf("run ended in the %s phase at t = %.4f s\n",
                    phase_ == Phase::Filling ? "filling" : "stroke", time());
    }
    printForceBalance("end");
}

} // namespace janssen
