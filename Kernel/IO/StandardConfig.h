#pragma once
/// \file StandardConfig.h
/// The config keys every simulation has, declared by DPMBase::declareConfig and applied by
/// solve(argc, argv) before setupInitialConditions runs:
///
///     [time]   max, step, step_fraction
///     [output] name, csv_interval, vtk_interval, vtk_compress, restart_interval, progress
///     [random] seed
///     [parallel] threads, sort_interval
///     [neighbours] skin

#include "IO/Config.h"

#include <cstdint>
#include <string>

namespace janssen {

class DPMBase;

/// Declares the [time], [output], [random], [parallel] and [neighbours] keys listed in the file comment.
void declareStandardKeys(ConfigSchema& schema);

/// Sets the simulation's name, end time, time step (or fraction), random seed, threads, renumbering
/// interval and Verlet skin from the config.
void applyStandardKeys(const Config& config, DPMBase& simulation);

/// What the output layer writes and how often, from the [output] section.
struct OutputSettings {
    double csvInterval = 0.0;          ///< [s]; 0 = no CSV
    double vtkInterval = 0.0;          ///< [s]; 0 = no VTK
    bool vtkCompress = true;           ///< zlib-compress the VTK appended data
    std::uint64_t restartInterval = 0; ///< [steps]; 0 = a restart file only at the end
    bool progress = true;              ///< a progress line on stderr

    /// The [output] keys of a resolved config.
    static OutputSettings fromConfig(const Config& config);
};

} // namespace janssen
