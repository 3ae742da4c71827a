#pragma once
/// \file MovingWallJanssen.h
/// The paper's main experiment (Sec. III A, Figs. 2-4): from a settled bed, the x = W wall moves
/// outward at a constant velocity v_w until the width reaches wall.end_width; F_base(W) is the
/// result (the F_base and W columns of the CSV).
///
///     MovingWall --config Drivers/Janssen/configs/fast.ini --set wall.velocity=0.05 --output runs/v0.05

#include "JanssenBed.h"

#include <cstdio>

namespace janssen {

class MovingWallJanssen : public JanssenBed {
public:
    void declareConfig(ConfigSchema& schema) override {
        JanssenBed::declareConfig(schema);
        schema.setDefault("output.name", std::string("MovingWall"));
    }

protected:
    bool startStroke() override {
        const double velocity = config().get<double>("wall.velocity");
        std::printf("stroke: the x = W wall moves from W = %.4g m at %.4g m/s to W = %.4g m\n", width(),
                    velocity, config().get<double>("wall.end_width"));
        movingWall().setConstantVelocity(Vec3(velocity, 0, 0), time());
        return true;
    }

    bool strokeStep() override { return width() < config().get<double>("wall.end_width"); }

    std::uint64_t strokeStepsWithoutEvent() override {
        // The wall moves at a constant velocity, so the time at which W passes wall.end_width is
        // known to within round-off.
        const double velocity = movingWall().velocity().x();
        if (!(velocity > 0.0)) {
            return 0;
        }
        return stepsSurelyBefore(time() + (config().get<double>("wall.end_width") - width()) / velocity);
    }

    void strokeFinished() override {
        movingWall().setFixed();
        printForceBalance("end of stroke");
    }
};

} // namespace janssen
