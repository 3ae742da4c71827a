#pragma once
/// \file VelocityVerlet.h
/// The two halves of a velocity-Verlet step for the particles: kick (velocities by half a step of
/// acceleration) and drift (positions by a full step of velocity). A step is kick, drift, new
/// forces, kick. Forces that depend on velocity (the dashpots) see the half-step velocity, as in
/// MercuryDPM and LAMMPS.

#include "Particles/ParticleHandler.h"

namespace janssen {

/// v += h F / m, and (if rotation is on) omega += h T / I.
void kickParticles(ParticleHandler& particles, double halfTimeStep, bool rotation);
/// x += dt v.
void driftParticles(ParticleHandler& particles, double timeStep);

} // namespace janssen
