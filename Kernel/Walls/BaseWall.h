#pragma once
/// \file BaseWall.h
/// What every wall has, whatever its shape: a name (used for output columns), a species (for the
/// particle-wall contact law), its velocity, and the force and torque that particles exerted on it
/// in the last force evaluation. Motion is a per-step virtual hook (kick/drift), never per contact.

#include "Math/Vec3.h"
#include "Species/SpeciesHandler.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace janssen {

/// The interface every wall implements (see the file comment); the kernel's walls are InfiniteWall and
/// its subclasses.
class BaseWall {
public:
    /// A wall called `name` (it names the wall's CSV columns and VTK cells) whose contacts with particles
    /// use the law between the particle's species and `species`.
    BaseWall(std::string name, SpeciesIndex species) : name_(std::move(name)), species_(species) {}
    virtual ~BaseWall() = default;
    BaseWall(const BaseWall&) = delete;
    BaseWall& operator=(const BaseWall&) = delete;

    /// The wall's name, unique within a simulation.
    const std::string& name() const { return name_; }
    /// The species whose pair laws govern the wall's contacts.
    SpeciesIndex species() const { return species_; }

    /// Velocity of the wall's material (a translating wall: the same everywhere).
    const Vec3& velocity() const { return velocity_; }

    /// Sum of the forces particles exert on the wall, and their torque about the wall's origin,
    /// from the last force evaluation (the particles feel the opposite).
    const Vec3& force() const { return force_; }
    /// See force().
    const Vec3& torque() const { return torque_; }
    /// Zeroes force and torque; the force loop calls it before summing the contacts of a step.
    void resetForce() {
        force_.setZero();
        torque_.setZero();
    }
    /// Adds one contact's force (on the wall) and its torque about the wall's origin.
    void addForce(const Vec3& force, const Vec3& torque) {
        force_ += force;
        torque_ += torque;
    }

    /// Time-integration hooks, called once per step by the integrator. A prescribed wall sets its
    /// state from its motion law in drift; a free wall integrates its own equation of motion.
    virtual void kick(double /*halfTimeStep*/) {}
    /// Moves the wall to its state at `newTime`, one `timeStep` after the current time (see kick).
    virtual void drift(double /*newTime*/, double /*timeStep*/) {}
    /// True if kick or drift can change the wall (a motion law, or a free wall's own motion).
    /// While no wall can, quiet steps on one thread may start a step before the last one's
    /// boundary (InteractionHandler, "paired steps").
    virtual bool movesWithTime() const { return false; }
    /// True if the wall's kick uses the force on it (a free wall), so that its force must be set
    /// after every step; a wall that only reports its force needs it only where it is read.
    virtual bool movedByItsForce() const { return false; }

    /// State beyond origin and velocity that a wall type needs to continue a run exactly (e.g. a
    /// free wall's mass and friction state), as stored in restart files. Plain walls have none.
    virtual std::vector<double> extraState() const { return {}; }
    /// Restores what extraState() returned. Throws std::invalid_argument if the values do not fit
    /// this wall type (here: any values at all, since a plain wall has no extra state).
    virtual void setExtraState(const std::vector<double>& state) {
        if (!state.empty()) {
            throw std::invalid_argument("wall '" + name_ + "' has no extra state, but " +
                                        std::to_string(state.size()) + " values were given");
        }
    }

protected:
    /// The wall's velocity, set by the subclasses' motion.
    Vec3 velocity_ = Vec3::Zero();

private:
    std::string name_;
    SpeciesIndex species_;
    Vec3 force_ = Vec3::Zero();
    Vec3 torque_ = Vec3::Zero();
};

} // namespace janssen
