#pragma once
/// \file VelocityVerlet.h
/// The two halves of a velocity-Verlet step for the particles: kick (velocities by half a step of
/// acceleration) and drift (positions by a full step of velocity). A step is kick, drift, new
/// forces, kick. Forces that depend on velocity (the dashpots) see the half-step velocity, as in
/// MercuryDPM and LAMMPS.

#include "Particles/ParticleHandler.h"

#include <cstdint>
#include <vector>

namespace janssen {

/// The half kick v += h F / m and, if rotation is on, omega += h T / I, for the particles
/// [begin, end), on the calling thread (each particle on its own, so any split among threads gives
/// the same result).
void kickParticleRange(ParticleHandler& particles, double halfTimeStep, bool rotation, std::size_t begin,
                       std::size_t end);

/// How far the particles have moved from a reference (the neighbour list's build positions).
struct DisplacementCheck {
    double maxSquared = 0.0; ///< the largest |x - x_reference|^2 [m^2]
    bool nonFinite = false;  ///< some position is NaN or infinite
};

/// The first half kick (kickParticleRange) and the drift x += dt v, in one parallel loop over the
/// particles: on one OpenMP thread per range, thread t taking [rangeStart[t], rangeStart[t + 1])
/// (empty: all particles on the calling thread). If `reference` is not null, also measures the
/// displacements from it (for the neighbour list's skin).
DisplacementCheck kickAndDriftParticles(ParticleHandler& particles, double halfTimeStep, double timeStep,
                                        bool rotation, const std::vector<std::int64_t>& rangeStart = {},
                                        const Vec3* reference = nullptr);

} // namespace janssen
