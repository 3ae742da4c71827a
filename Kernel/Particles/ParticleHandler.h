#pragma once
/// \file ParticleHandler.h
/// The particles, stored as a struct of arrays: one contiguous array per property, indexed by
/// particle number. The hot loops read and write these arrays directly; there is no per-particle
/// object, virtual function or allocation.

#include "Math/Vec3.h"
#include "Species/SpeciesHandler.h"

#include <cstddef>
#include <vector>

namespace janssen {

using ParticleIndex = std::uint32_t;

class ParticleHandler {
public:
    /// Adds a sphere of the given radius and species density; mass = rho 4/3 pi r^3 and moment of
    /// inertia 2/5 m r^2. Throws std::invalid_argument for a non-positive radius or density.
    ParticleIndex add(const Vec3& position, double radius, SpeciesIndex species, double density,
                      const Vec3& velocity = Vec3::Zero(), const Vec3& angularVelocity = Vec3::Zero());

    std::size_t size() const { return radius.size(); }
    bool empty() const { return radius.empty(); }
    void clear();
    void reserve(std::size_t n);

    /// Reorders the particles: the particle now at index k is the one that was at newToOld[k].
    void permute(const std::vector<std::uint32_t>& newToOld);

    double totalMass() const;
    double maxRadius() const;
    double minRadius() const;
    double translationalKineticEnergy() const;
    double rotationalKineticEnergy() const;
    double kineticEnergy() const { return translationalKineticEnergy() + rotationalKineticEnergy(); }
    Vec3 totalMomentum() const;
    Vec3 centreOfMass() const;

    // The arrays. All have size(); force and torque hold the last computed step's sums.
    std::vector<Vec3> position;
    std::vector<Vec3> velocity;
    std::vector<Vec3> angularVelocity;
    std::vector<Vec3> force;
    std::vector<Vec3> torque;
    std::vector<double> radius;
    std::vector<double> mass;
    std::vector<double> inverseMass;
    std::vector<double> inverseInertia;
    std::vector<SpeciesIndex> species;
};

} // namespace janssen
