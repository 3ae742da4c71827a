#pragma once
/// \file FreeWall.h
/// A rigid flat wall with mass that translates only along its own normal, pushed by the particles
/// and held by Coulomb friction against the support it stands on (the paper's "free wall").
///
/// The support's normal load is N = M g + F_down, with F_down the part of the particles' force on
/// the wall along gravity (grains sliding down the wall drag it onto its support). At rest, static
/// friction holds the wall while the push along the normal stays within mu_support N; once moving,
/// kinetic friction mu_support N opposes the motion, and the wall stops (and sticks again) when its
/// velocity would change sign.

#include "Walls/InfiniteWall.h"

namespace janssen {

/// The paper's free wall: a plane with mass, pushed along its normal by the grains and held by
/// Coulomb friction on its support (see the file comment).
class FreeWall : public InfiniteWall {
public:
    /// `mass` [kg] > 0, `supportFriction` >= 0, `gravity` the acceleration vector [m/s^2].
    FreeWall(std::string name, SpeciesIndex species, const Vec3& outwardNormal, const Vec3& origin,
             double mass, double supportFriction, const Vec3& gravity);

    /// The wall's mass M [kg].
    double mass() const { return mass_; }
    /// Changes the mass [kg] > 0 (e.g. once the bed it holds is known).
    void setMass(double mass);
    /// A held wall does not move whatever the push (e.g. while the bed is being poured).
    void setHeld(bool held);
    /// True while setHeld(true) keeps the wall still.
    bool isHeld() const { return held_; }
    /// The Coulomb coefficient mu_support between the wall and its support.
    double supportFriction() const { return supportFriction_; }
    /// Speed along the outward normal [m/s] (positive: moving away from the particles).
    double normalSpeed() const { return normal().dot(velocity()); }
    /// True while the wall slides (its normal speed is not zero).
    bool isMoving() const { return normalSpeed() != 0.0; }
    /// The end of the last step in which the wall moved [s] (0 until it first moves): how long it
    /// has stood still, for a driver that does not watch it step by step (quiet stretches).
    double timeLastMoved() const { return timeLastMoved_; }
    /// The particles' push along the outward normal and the support's normal load, from the last
    /// force evaluation [N].
    double push() const { return normal().dot(force()); }
    /// See push().
    double supportLoad() const;

    /// Half-step velocity update from the push, the support friction and the mass (velocity Verlet's kick);
    /// a wall that stops within the half step sticks.
    void kick(double halfTimeStep) override;
    /// Moves the origin by the current velocity over `timeStep`, and notes `newTime` if it moved.
    void drift(double newTime, double timeStep) override;
    /// A free wall moves with the forces on it.
    bool movesWithTime() const override { return true; }
    /// Its kick uses the push.
    bool movedByItsForce() const override { return true; }

    /// Restart support: {mass, held, timeLastMoved}.
    std::vector<double> extraState() const override { return {mass_, held_ ? 1.0 : 0.0, timeLastMoved_}; }
    /// Restores {mass, held, timeLastMoved}, or {mass, held} (files written before timeLastMoved
    /// was stored; it is then 0); throws std::invalid_argument for any other count.
    void setExtraState(const std::vector<double>& state) override;

private:
    double mass_;
    double supportFriction_;
    Vec3 gravity_;
    bool held_ = false;
    double timeLastMoved_ = 0.0;
};

} // namespace janssen
