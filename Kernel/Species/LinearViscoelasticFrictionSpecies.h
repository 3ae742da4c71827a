#pragma once
/// \file LinearViscoelasticFrictionSpecies.h
/// A species: a named material (density) whose grains touch each other with a
/// LinearViscoelasticFrictionLaw. Walls are species too; their density is not used.

#include "Species/LinearViscoelasticFrictionLaw.h"

#include <string>

namespace janssen {

/// A species: name, density and the contact law between two of its grains.
struct LinearViscoelasticFrictionSpecies {
    /// A name, for messages and restart files.
    std::string name;
    double density = 2500.0;                   ///< [kg/m^3]; > 0 for species that particles use
    LinearViscoelasticFrictionLaw selfContact; ///< the law between two grains of this species
};

} // namespace janssen
