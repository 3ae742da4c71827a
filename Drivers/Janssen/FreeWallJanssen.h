#pragma once
/// \file FreeWallJanssen.h
/// The paper's free-wall case (Sec. III C, Fig. 5): the x = W wall is a rigid body of mass M_w that
/// stays vertical, moves only in x, is pushed by the bed and held by Coulomb friction against the
/// base (Kernel/Walls/FreeWall.h). It is held still while the bed is poured and released once the
/// bed has settled; the run ends when the wall has been at rest for free_wall.rest_time or W
/// reaches free_wall.end_width (checked once per millisecond of simulated time).
///
///     FreeWall --config Drivers/Janssen/configs/fast.ini --set free_wall.mass_ratio=0.0625

#include "JanssenBed.h"
#include "Walls/FreeWall.h"

#include <algorithm>
#include <cstdio>

namespace janssen {

class FreeWallJanssen : public JanssenBed {
public:
    void declareConfig(ConfigSchema& schema) override {
        JanssenBed::declareConfig(schema);
        schema.setDefault("output.name", std::string("FreeWall"));
    }

    InfiniteWall& makeMovingWall(SpeciesIndex wallSpecies, double w) override {
        // The mass is set when the bed (and so M_p) is known; until then the wall is held.
        wall_ = &walls().emplace<FreeWall>("x1", wallSpecies, Vec3(1, 0, 0), Vec3(w, 0, 0), 1.0,
                                           config().get<double>("free_wall.base_friction"), gravity());
        wall_->setHeld(true);
        csv().addColumn(
            "wall_velocity", "m/s", [this] { return wall_->normalSpeed(); }, Sampling::EveryStepWalls);
        csv().addColumn(
            "wall_push", "N", [this] { return wall_->push(); }, Sampling::EveryStepWalls);
        csv().addColumn(
            "wall_support_load", "N", [this] { return wall_->supportLoad(); }, Sampling::EveryStepWalls);
        return *wall_;
    }

    const FreeWall& freeWall() const { return *wall_; }

protected:
    bool startStroke() override {
        wall_->setMass(config().get<double>("free_wall.mass_ratio") * particles().totalMass());
        wall_->setHeld(false);
        releaseTime_ = time();
        std::printf(
            "stroke: the free wall (M_w = %.4g kg, friction %.3g on the base) is released at W = %.4g m\n",
            wall_->mass(), wall_->supportFriction(), width());
        return true;
    }

    bool strokeStep() override {
        if (time() - stillSince() >= config().get<double>("free_wall.rest_time")) {
            return false;
        }
        // Where the wall will be cannot be foretold (the bed's push changes its speed), so W is
        // compared with the end only at the stroke's checks, which quiet stretches stop at.
        return step() % settlingCheckInterval() != 0 || width() < config().get<double>("free_wall.end_width");
    }

    std::uint64_t strokeStepsWithoutEvent() override {
        // The rest can end no sooner than rest_time after the wall last moved; a move in between
        // puts the end later, and the wall notes it (FreeWall::timeLastMoved) in every step.
        const std::uint64_t beforeRest =
            stepsSurelyBefore(stillSince() + config().get<double>("free_wall.rest_time"));
        return std::min(beforeRest, stepsBeforeMultipleOf(settlingCheckInterval()));
    }

    void strokeFinished() override {
        wall_->setHeld(true);
        printForceBalance(width() < config().get<double>("free_wall.end_width")
                              ? "free wall at rest"
                              : "free wall at the end width");
    }

private:
    /// Since when the released wall has stood still [s].
    double stillSince() const { return std::max(releaseTime_, wall_->timeLastMoved()); }

    FreeWall* wall_ = nullptr;
    double releaseTime_ = 0.0;
};

} // namespace janssen
