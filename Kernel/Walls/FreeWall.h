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

class FreeWall : public InfiniteWall {
public:
    /// `mass` [kg] > 0, `supportFriction` >= 0, `gravity` the acceleration vector [m/s^2].
    FreeWall(std::string name, SpeciesIndex species, const Vec3& outwardNormal, const Vec3& origin,
             double mass, double supportFriction, const Vec3& gravity);

    double mass() const { return mass_; }
    /// Changes the mass [kg] > 0 (e.g. once the bed it holds is known).
    void setMass(double mass);
    /// A held wall does not move whatever the push (e.g. while the bed is being poured).
    void setHeld(bool held);
    bool isHeld() const { return held_; }
    double supportFriction() const { return supportFriction_; }
    /// Speed along the outward normal [m/s] (positive: moving away from the particles).
    double normalSpeed() const { return normal().dot(velocity()); }
    bool isMoving() const { return normalSpeed() != 0.0; }
    /// The particles' push along the outward normal and the support's normal load, from the last
    /// force evaluation [N].
    double push() const { return normal().dot(force()); }
    double supportLoad() const;

    void kick(double halfTimeStep) override;
    void drift(double newTime, double timeStep) override;

    /// Restart support: {mass, held}.
    std::vector<double> extraState() const override { return {mass_, held_ ? 1.0 : 0.0}; }
    void setExtraState(const std::vector<double>& state) override;

private:
    double mass_;
    double supportFriction_;
    Vec3 gravity_;
    bool held_ = false;
};

} // namespace janssen
