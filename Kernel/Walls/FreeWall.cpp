#include "Walls/FreeWall.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace janssen {

FreeWall::FreeWall(std::string name, SpeciesIndex species, const Vec3& outwardNormal, const Vec3& origin,
                   double mass, double supportFriction, const Vec3& gravity)
    : InfiniteWall(std::move(name), species, outwardNormal, origin), mass_(mass),
      supportFriction_(supportFriction), gravity_(gravity) {
    if (!(mass > 0.0) || !std::isfinite(mass)) {
        std::ostringstream message;
        message << "free wall '" << this->name() << "': mass " << mass
                << " is outside its allowed range (0, inf) kg";
        throw std::invalid_argument(message.str());
    }
    if (!(supportFriction >= 0.0) || !std::isfinite(supportFriction)) {
        std::ostringstream message;
        message << "free wall '" << this->name() << "': support friction " << supportFriction
                << " is outside its allowed range [0, inf)";
        throw std::invalid_argument(message.str());
    }
}

void FreeWall::setMass(double mass) {
    if (!(mass > 0.0) || !std::isfinite(mass)) {
        std::ostringstream message;
        message << "free wall '" << name() << "': mass " << mass
                << " is outside its allowed range (0, inf) kg";
        throw std::invalid_argument(message.str());
    }
    mass_ = mass;
}

void FreeWall::setHeld(bool held) {
    held_ = held;
    if (held) {
        velocity_.setZero();
    }
}

void FreeWall::setExtraState(const std::vector<double>& state) {
    if (state.size() != 2 && state.size() != 3) {
        throw std::invalid_argument(
            "free wall '" + name() +
            "': expected 3 extra state values (mass, held, time last moved) or 2, got " +
            std::to_string(state.size()));
    }
    setMass(state[0]);
    setHeld(state[1] != 0.0);
    timeLastMoved_ = state.size() == 3 ? state[2] : 0.0;
}

double FreeWall::supportLoad() const {
    const double g = gravity_.norm();
    if (g == 0.0) {
        return 0.0;
    }
    const double downward = force().dot(gravity_) / g; // particles' force along gravity
    return std::max(0.0, mass_ * g + downward);
}

void FreeWall::kick(double halfTimeStep) {
    if (held_) {
        return;
    }
    const double friction = supportFriction_ * supportLoad();
    const double speed = normalSpeed();
    const double drive = push();
    double newSpeed = speed;
    if (speed == 0.0) {
        // Static friction holds the wall unless the push exceeds it.
        if (std::abs(drive) > friction) {
            const double net = drive - std::copysign(friction, drive);
            newSpeed = halfTimeStep * net / mass_;
        }
    } else {
        newSpeed = speed + halfTimeStep * (drive - std::copysign(friction, speed)) / mass_;
        if (newSpeed * speed < 0.0) {
            newSpeed = 0.0; // friction stopped it within this half step: it sticks
        }
    }
    velocity_ = newSpeed * normal();
}

void FreeWall::drift(double newTime, double timeStep) {
    if (isMoving()) {
        timeLastMoved_ = newTime;
    }
    setState(origin() + timeStep * velocity(), velocity());
}

} // namespace janssen
