#pragma once
/// \file ParticleSide.h
/// The particle arrays as one side of their gap sees them (Math/GappedArray.h): plain pointers
/// with which particle i of every array is at [i], for the particles on that side. A thread's own
/// rows, wall contacts, moves and kicks touch only particles of its own range, hence of one side
/// (the lists hold each pair in the row of its lower particle, and the partners beyond the range
/// come from the buffers), so its hot loops index these pointers and map nothing; only the
/// crossing pairs read two sides, each through its own ParticleSide.

#include "Particles/ParticleHandler.h"

#include <cstddef>

namespace janssen {

/// Pointers to the particle arrays for the particles of one side of the gap (see the file comment).
struct ParticleSide {
    const Vec3* position;        ///< centre positions [m]
    const Vec3* velocity;        ///< velocities [m/s]
    const Vec3* angularVelocity; ///< angular velocities [rad/s]
    Vec3* force;                 ///< forces [N]
    Vec3* torque;                ///< torques [N m]
    const double* radius;        ///< radii [m]
    const double* mass;          ///< masses [kg]
    const SpeciesIndex* species; ///< species (kept without a gap)
};

/// The side of the particles [begin, end), which must not straddle the gap (GappedArray::segment
/// throws std::logic_error if it does).
inline ParticleSide particleSide(ParticleHandler& particles, std::size_t begin, std::size_t end) {
    return {particles.position.segment(begin, end),
            particles.velocity.segment(begin, end),
            particles.angularVelocity.segment(begin, end),
            particles.force.segment(begin, end),
            particles.torque.segment(begin, end),
            particles.radius.segment(begin, end),
            particles.mass.segment(begin, end),
            particles.species.data()};
}

} // namespace janssen
