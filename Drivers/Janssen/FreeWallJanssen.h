#pragma once
/// \file FreeWallJanssen.h
/// The paper's free-wall case (Sec. III C, Fig. 5): the x = W wall is a rigid body of mass M_w that
/// stays vertical, moves only in x, is pushed by the bed and held by Coulomb friction against the
/// base (Kernel/Walls/FreeWall.h). It is held still while the bed is poured and released once the
/// bed has settled; the run ends when the wall has been at rest for free_wall.rest_time or W
/// reaches free_wall.end_width.
///
///     FreeWall --config Drivers/Janssen/configs/fast.ini --set free_wall.mass_ratio=0.0625

#include "JanssenBed.h"
#include "Walls/FreeWall.h"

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
        restSince_ = time();
        std::printf(
            "stroke: the free wall (M_w = %.4g kg, friction %.3g on the base) is released at W = %.4g m\n",
            wall_->mass(), wall_->supportFriction(), width());
        return true;
    }

    bool strokeStep() override {
        if (wall_->isMoving()) {
            restSince_ = time();
        }
        const bool resting = time() - restSince_ >= config().get<double>("free_wall.rest_time");
        return !resting && width() < config().get<double>("free_wall.end_width");
    }

    void strokeFinished() override {
        wall_->setHeld(true);
        printForceBalance("free wall at rest");
    }

private:
    FreeWall* wall_ = nullptr;
    double restSince_ = 0.0;
};

} // namespace janssen
