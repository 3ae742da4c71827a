#pragma once
/// \file ParticleHandler.h
/// The particles, stored as a struct of arrays: one array per property, indexed by particle
/// number, contiguous but for a gap at the two threads' range boundary while two threads run
/// (Math/GappedArray.h). The hot loops read and write these arrays directly, through one side's
/// pointers (ParticleSide.h); there is no per-particle object, virtual function or allocation.

#include "Math/GappedArray.h"
#include "Math/Vec3.h"
#include "Species/SpeciesHandler.h"

#include <cstddef>
#include <vector>

namespace janssen {

/// The index of a particle in its ParticleHandler (its position in every array). It changes when
/// the particles are renumbered (permute, DPMBase::setSortInterval); the id does not.
using ParticleIndex = std::uint32_t;

/// A particle's persistent identity: given at add(), kept through renumbering and restart files,
/// written to the output files, so that a particle can be followed through a run.
using ParticleId = std::uint64_t;

/// The particles as a struct of arrays (see the file comment).
class ParticleHandler {
public:
    /// Adds a sphere of the given radius and species density; mass = rho 4/3 pi r^3 and moment of
    /// inertia 2/5 m r^2. Throws std::invalid_argument for a non-positive radius or density.
    ParticleIndex add(const Vec3& position, double radius, SpeciesIndex species, double density,
                      const Vec3& velocity = Vec3::Zero(), const Vec3& angularVelocity = Vec3::Zero());

    /// The number of particles.
    std::size_t size() const { return radius.size(); }
    /// True if there is no particle.
    bool empty() const { return radius.empty(); }
    /// Removes every particle.
    void clear();
    /// Reserves room for `n` particles in every array.
    void reserve(std::size_t n);

    /// Stores every array with a gap before particle `split` (GappedArray.h): the boundary of two
    /// threads' ranges. `split` = size() closes it. Particle numbers and values do not change.
    void moveGapTo(std::size_t split);

    /// Reorders the particles: the particle now at index k is the one that was at newToOld[k].
    void permute(const std::vector<std::uint32_t>& newToOld);

    /// The id the next add() gives: one more than the largest given or restored so far.
    ParticleId nextId() const { return nextId_; }
    /// Sets the ids (one per particle, all different; for restart files), and the next id to one
    /// more than the largest. Throws std::invalid_argument if the count is wrong or an id repeats.
    void restoreIds(std::vector<ParticleId> ids);

    /// The sum of the masses [kg].
    double totalMass() const;
    /// The largest radius [m] (0 without particles).
    double maxRadius() const;
    /// The smallest radius [m].
    double minRadius() const;
    /// sum 1/2 m v^2 [J].
    double translationalKineticEnergy() const;
    /// sum 1/2 I w^2 [J], with I = 2/5 m r^2.
    double rotationalKineticEnergy() const;
    /// Translational plus rotational kinetic energy [J].
    double kineticEnergy() const { return translationalKineticEnergy() + rotationalKineticEnergy(); }
    /// sum m v [kg m/s].
    Vec3 totalMomentum() const;
    /// The mass-weighted mean position [m].
    Vec3 centreOfMass() const;

    // The arrays. All have size(); force and torque hold the last computed step's sums. The
    // GappedArrays share their gap (moveGapTo).
    /// Centre positions [m].
    GappedArray<Vec3> position;
    /// Velocities [m/s].
    GappedArray<Vec3> velocity;
    /// Angular velocities [rad/s].
    GappedArray<Vec3> angularVelocity;
    /// Total force of the last force evaluation, gravity included [N].
    GappedArray<Vec3> force;
    /// Total torque of the last force evaluation, about the centre [N m].
    GappedArray<Vec3> torque;
    /// Radii [m].
    GappedArray<double> radius;
    /// Masses, rho 4/3 pi r^3 [kg].
    GappedArray<double> mass;
    /// 1 / mass [1/kg], for the integrator.
    GappedArray<double> inverseMass;
    /// 1 / (2/5 m r^2) [1/(kg m^2)], for the integrator.
    GappedArray<double> inverseInertia;
    /// Each particle's species.
    std::vector<SpeciesIndex> species;
    /// Each particle's persistent id (see ParticleId).
    std::vector<ParticleId> id;

private:
    ParticleId nextId_ = 0;
};

} // namespace janssen
