#include "Walls/InfiniteWall.h"

#include <stdexcept>

namespace janssen {

InfiniteWall::InfiniteWall(std::string name, SpeciesIndex species, const Vec3& outwardNormal,
                           const Vec3& origin)
    : BaseWall(std::move(name), species), origin_(origin) {
    const double length = outwardNormal.norm();
    if (!(length > 0.0) || !outwardNormal.allFinite() || !origin.allFinite()) {
        throw std::invalid_argument("wall '" + this->name() + "': normal must be finite and non-zero");
    }
    normal_ = outwardNormal / length;
}

void InfiniteWall::setFixed() {
    position_ = {};
    velocityFunction_ = {};
    velocity_.setZero();
}

void InfiniteWall::setConstantVelocity(const Vec3& velocity, double startTime) {
    const Vec3 start = origin_;
    position_ = [start, velocity, startTime](double t) -> Vec3 {
        return t > startTime ? Vec3(start + (t - startTime) * velocity) : start;
    };
    velocityFunction_ = [velocity, startTime](double t) -> Vec3 {
        return t >= startTime ? velocity : Vec3(Vec3::Zero());
    };
    velocity_ = velocity;
}

void InfiniteWall::setPrescribedMotion(PositionFunction position, PositionFunction velocity) {
    position_ = std::move(position);
    velocityFunction_ = std::move(velocity);
}

void InfiniteWall::setState(const Vec3& origin, const Vec3& velocity) {
    origin_ = origin;
    velocity_ = velocity;
}

void InfiniteWall::drift(double newTime, double timeStep) {
    if (!position_) {
        return;
    }
    origin_ = position_(newTime);
    if (velocityFunction_) {
        velocity_ = velocityFunction_(newTime);
    } else {
        const double h = 0.5 * timeStep;
        velocity_ = (position_(newTime + h) - position_(newTime - h)) / timeStep;
    }
}

} // namespace janssen
