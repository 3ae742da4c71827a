#pragma once
/// \file VelocityVerlet.h
/// The two halves of a velocity-Verlet step for the particles: kick (velocities by half a step of
/// acceleration) and drift (positions by a full step of velocity). A step is kick, drift, new
/// forces, kick. Forces that depend on velocity (the dashpots) see the half-step velocity, as in
/// MercuryDPM and LAMMPS.

#include "Particles/ParticleHandler.h"

namespace janssen {

/// v += h F / m, and (if rotation is on) omega += h T / I, on `threads` OpenMP threads (each
/// particle on its own, so the result does not depend on the thread count).
void kickParticles(ParticleHandler& particles, double halfTimeStep, bool rotation, unsigned threads = 1);
/// kickParticles for the particles [begin, end) only, on the calling thread.
void kickParticleRange(ParticleHandler& particles, double halfTimeStep, bool rotation, std::size_t begin,
                       std::size_t end);
/// x += dt v.
void driftParticles(ParticleHandler& particles, double timeStep, unsigned threads = 1);
/// How far the particles have moved from a reference (the neighbour list's build positions).
struct DisplacementCheck {
    double maxSquared = 0.0; ///< the largest |x - x_reference|^2 [m^2]
    bool nonFinite = false;  ///< some position is NaN or infinite
};

/// kickParticles then driftParticles in one pass over the particles (one parallel loop instead of
/// two; each particle's arithmetic, and so the result, is the same). If `reference` is not null,
/// also measures the displacements from it (for the neighbour list's skin).
DisplacementCheck kickAndDriftParticles(ParticleHandler& particles, double halfTimeStep, double timeStep,
                                        bool rotation, unsigned threads = 1, const Vec3* reference = nullptr);

} // namespace janssen
