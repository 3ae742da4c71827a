#pragma once
/// \file ContactKernels.h
/// The force of one contact, particle-particle or particle-wall: the physics of
/// Documentation/Physics.md in one place, written for one contact at a time. It is the reference:
/// the force loops run the vectorised copy in ContactBlocks.cpp, which gives the same bits
/// (Tests/Unit/ContactBlocksTest.cpp), and the analysis visitor (forEachContact) runs this one.
/// Friction is a compile-time switch, so a frictionless scene runs no tangential code at all.

#include "Interactions/TangentialSpring.h"
#include "Particles/ParticleHandler.h"
#include "Species/SpeciesHandler.h"
#include "Walls/InfiniteWall.h"

#include <cmath>

namespace janssen {

/// One contact's force on its first particle (the partner feels -force) and the torques.
struct ContactForce {
    /// True if the particles (or particle and wall) overlap; every other member is zero otherwise.
    bool touching = false;
    Vec3 force = Vec3::Zero();          ///< on the first particle i
    Vec3 torqueOnFirst = Vec3::Zero();  ///< on i (zero without friction)
    Vec3 torqueOnSecond = Vec3::Zero(); ///< on j (pairs only; zero without friction)
    Vec3 normal = Vec3::Zero();         ///< unit, from j (or the wall) towards i
    /// The overlap delta > 0 [m].
    double overlap = 0.0;
    double armOfFirst = 0.0; ///< distance from i's centre to the contact point, r_i - overlap/2
};

/// The contact between particles i and j (n from j to i, contact point mid-overlap). Advances the
/// tangential spring by dt, and zeroes it if the pair does not touch.
template <bool Friction>
[[gnu::always_inline]] inline ContactForce pairContactForce(const ParticleHandler& particles, std::uint32_t i,
                                                            std::uint32_t j, Vec3& spring,
                                                            const SpeciesHandler& species, double timeStep) {
    ContactForce contact;
    const Vec3 separation = particles.position[i] - particles.position[j];
    const double distanceSquared = separation.squaredNorm();
    const double touching = particles.radius[i] + particles.radius[j];
    if (distanceSquared >= touching * touching) {
        if constexpr (Friction) {
            spring.setZero();
        }
        return contact;
    }
    contact.touching = true;
    const double distance = std::sqrt(distanceSquared);
    contact.normal = separation / distance;
    contact.overlap = touching - distance;
    const LinearViscoelasticFrictionLaw& law = species.pairLaw(particles.species[i], particles.species[j]);
    const double reducedMass = 1.0 / (particles.inverseMass[i] + particles.inverseMass[j]);
    const double massScale = law.massScale(reducedMass);
    const double stiffness = massScale * law.stiffnessPerMass();
    const double damping = massScale * law.dampingPerMass();
    contact.armOfFirst = particles.radius[i] - 0.5 * contact.overlap;
    const Vec3& n = contact.normal;
    if constexpr (Friction) {
        const double armOfSecond = particles.radius[j] - 0.5 * contact.overlap;
        const Vec3 relativeVelocity =
            particles.velocity[i] - particles.velocity[j] -
            (contact.armOfFirst * particles.angularVelocity[i] + armOfSecond * particles.angularVelocity[j])
                .cross(n);
        const double normalVelocity = relativeVelocity.dot(n);
        const double normalForce = stiffness * contact.overlap - damping * normalVelocity;
        const Vec3 tangentialVelocity = relativeVelocity - normalVelocity * n;
        const Vec3 tangential = tangentialForce(
            spring, n, tangentialVelocity, law.tangentialStiffnessRatio() * stiffness,
            law.tangentialDampingRatio() * damping, law.slidingFriction() * std::abs(normalForce), timeStep);
        contact.force = normalForce * n + tangential;
        const Vec3 lever = n.cross(tangential);
        contact.torqueOnFirst = -(contact.armOfFirst * lever);
        contact.torqueOnSecond = -(armOfSecond * lever);
    } else {
        const double normalVelocity = (particles.velocity[i] - particles.velocity[j]).dot(n);
        contact.force = (stiffness * contact.overlap - damping * normalVelocity) * n;
    }
    return contact;
}

/// The contact between particle i and a planar wall (n from the wall to the particle, the wall's
/// velocity in the relative velocity, the particle's mass as effective mass).
template <bool Friction>
[[gnu::always_inline]] inline ContactForce wallContactForce(const ParticleHandler& particles, std::uint32_t i,
                                                            const InfiniteWall& wall, Vec3& spring,
                                                            const SpeciesHandler& species, double timeStep) {
    ContactForce contact;
    const double radius = particles.radius[i];
    const double overlap = radius - wall.distance(particles.position[i]);
    if (overlap <= 0.0) {
        if constexpr (Friction) {
            spring.setZero();
        }
        return contact;
    }
    contact.touching = true;
    contact.overlap = overlap;
    contact.normal = -wall.normal();
    const Vec3& n = contact.normal;
    const LinearViscoelasticFrictionLaw& law = species.pairLaw(particles.species[i], wall.species());
    const double massScale = law.massScale(particles.mass[i]);
    const double stiffness = massScale * law.stiffnessPerMass();
    const double damping = massScale * law.dampingPerMass();
    contact.armOfFirst = radius - 0.5 * overlap;
    if constexpr (Friction) {
        const Vec3 relativeVelocity = particles.velocity[i] - wall.velocity() -
                                      contact.armOfFirst * particles.angularVelocity[i].cross(n);
        const double normalVelocity = relativeVelocity.dot(n);
        const double normalForce = stiffness * overlap - damping * normalVelocity;
        const Vec3 tangentialVelocity = relativeVelocity - normalVelocity * n;
        const Vec3 tangential = tangentialForce(
            spring, n, tangentialVelocity, law.tangentialStiffnessRatio() * stiffness,
            law.tangentialDampingRatio() * damping, law.slidingFriction() * std::abs(normalForce), timeStep);
        contact.force = normalForce * n + tangential;
        contact.torqueOnFirst = -(contact.armOfFirst * n.cross(tangential));
    } else {
        const double normalVelocity = (particles.velocity[i] - wall.velocity()).dot(n);
        contact.force = (stiffness * overlap - damping * normalVelocity) * n;
    }
    return contact;
}

} // namespace janssen
