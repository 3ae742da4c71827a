#pragma once
/// \file RandomInsertion.h
/// Places spheres at random, without overlap, in a box: the first step of pouring a bed.

#include "Math/AxisAlignedBox.h"
#include "Math/RandomGenerator.h"
#include "Particles/ParticleHandler.h"

namespace janssen {

/// What insertRandomSpheres inserts: how many spheres, their sizes, species, density and velocity.
struct RandomInsertionSettings {
    /// The number of spheres to insert.
    std::size_t count = 0;
    double meanDiameter = 5e-3;   ///< [m]
    double polydispersity = 0.05; ///< diameters uniform in meanDiameter (1 -+ polydispersity), in [0, 1)
    /// The species of the inserted spheres.
    SpeciesIndex species = 0;
    double density = 2500.0;                   ///< [kg/m^3]
    Vec3 initialVelocity = Vec3::Zero();       ///< [m/s]
    std::size_t maxAttemptsPerParticle = 2000; ///< random trial positions before giving up
};

/// Inserts settings.count spheres whose centres lie in `region` shrunk by their radius (so each
/// sphere lies inside the region), overlapping neither each other nor any particle already in the
/// handler. Diameters are drawn first, then positions, all from `random`, so a seed fixes the
/// result. Throws std::runtime_error naming how many fitted if a sphere finds no free place.
void insertRandomSpheres(ParticleHandler& particles, const AxisAlignedBox& region,
                         const RandomInsertionSettings& settings, RandomGenerator& random);

} // namespace janssen
