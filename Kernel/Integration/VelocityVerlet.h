#pragma once
/// \file VelocityVerlet.h
/// The two halves of a velocity-Verlet step for the particles: kick (velocities by half a step of
/// acceleration) and drift (positions by a full step of velocity). A step is kick, drift, new
/// forces, kick. Forces that depend on velocity (the dashpots) see the half-step velocity, as in
/// MercuryDPM and LAMMPS.

#include "Interactions/ContactLists.h"
#include "Particles/ParticleHandler.h"

#include <cstddef>

namespace janssen {

/// The half kick v += h F / m and, if rotation is on, omega += h T / I, for the particles
/// [begin, end), on the calling thread (each particle on its own, so any split among threads gives
/// the same result).
void kickParticleRange(ParticleHandler& particles, double halfTimeStep, bool rotation, std::size_t begin,
                       std::size_t end);

/// The first half kick (kickParticleRange) and the drift x += dt v for the particles [begin, end),
/// in one loop on the calling thread. Returns, if `reference` is not null, the largest
/// displacement from it, else the largest speed of the drift (for the neighbour list's skin;
/// DisplacementCheck is in Interactions/ContactLists.h).
DisplacementCheck kickAndDriftParticleRange(ParticleHandler& particles, double halfTimeStep, double timeStep,
                                            bool rotation, std::size_t begin, std::size_t end,
                                            const GappedArray<Vec3>* reference = nullptr);

/// kickAndDriftParticleRange, and then the step's force and torque set to m g and zero, ready for
/// its contacts; the result says so (forcesStarted), and the force loops then skip their own pass
/// that sets them. The same operations as those passes in turn, so the same bits.
DisplacementCheck kickDriftAndStartForcesParticleRange(ParticleHandler& particles, double halfTimeStep,
                                                       double timeStep, bool rotation, const Vec3& gravity,
                                                       std::size_t begin, std::size_t end,
                                                       const GappedArray<Vec3>* reference = nullptr);

/// Where one step's force loop ends and the next step's begins, for the particles [begin, end)
/// in one loop on the calling thread: this step's second half kick (kickParticleRange), the next
/// step's first half kick and drift (kickAndDriftParticleRange without a reference), and the next
/// step's force and torque set to m g and zero, ready for its contacts. The same operations as
/// those passes in turn, so the same bits. Returns the drift's largest speed.
DisplacementCheck kickAndStartNextStepParticleRange(ParticleHandler& particles, double halfTimeStep,
                                                    double timeStep, bool rotation, const Vec3& gravity,
                                                    std::size_t begin, std::size_t end);

} // namespace janssen
