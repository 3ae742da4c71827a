#pragma once
/// \file InfiniteWall.h
/// A flat wall: the plane through `origin` with unit outward normal n, where "outward" points out
/// of the particle region into the wall (MercuryDPM's convention). A particle at x is at distance
/// n . (origin - x) from it and overlaps it by radius - distance.
///
/// The wall is fixed, translates at a constant velocity, or follows a prescribed position function
/// of time (its velocity then given, or taken by a central difference).

#include "Walls/BaseWall.h"

#include <functional>

namespace janssen {

/// A planar wall: fixed, at constant velocity, or on a prescribed path (see the file comment).
class InfiniteWall : public BaseWall {
public:
    /// A position (or velocity) as a function of time [s].
    using PositionFunction = std::function<Vec3(double time)>;

    /// `outwardNormal` need not be normalised; it must be non-zero.
    InfiniteWall(std::string name, SpeciesIndex species, const Vec3& outwardNormal, const Vec3& origin);

    /// The unit outward normal n (pointing from the particles into the wall).
    const Vec3& normal() const { return normal_; }
    /// A point of the plane; moving the wall moves this point.
    const Vec3& origin() const { return origin_; }
    /// Distance of the point x from the plane, positive on the particle side.
    double distance(const Vec3& x) const { return normal_.dot(origin_ - x); }

    /// A fixed wall (the default).
    void setFixed();
    /// Translation at a constant velocity from the current origin, starting at `startTime`.
    void setConstantVelocity(const Vec3& velocity, double startTime = 0.0);
    /// Prescribed motion origin = position(t); `velocity(t)` may be empty (central difference).
    void setPrescribedMotion(PositionFunction position, PositionFunction velocity = {});
    /// Places the wall (origin and velocity), e.g. when restoring a restart file.
    void setState(const Vec3& origin, const Vec3& velocity);

    /// For a prescribed or constant-velocity wall: sets origin (and velocity, given or by central difference)
    /// from the motion law at `newTime`. A fixed wall does nothing.
    void drift(double newTime, double timeStep) override;

    /// True if the wall follows a motion law (setConstantVelocity or setPrescribedMotion).
    bool isPrescribed() const { return static_cast<bool>(position_); }
    /// A wall on a motion law moves; a fixed one does not, whatever velocity setState gave it.
    bool movesWithTime() const override { return isPrescribed(); }

private:
    Vec3 normal_;
    Vec3 origin_;
    PositionFunction position_;
    PositionFunction velocityFunction_;
};

} // namespace janssen
