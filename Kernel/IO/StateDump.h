#pragma once
/// \file StateDump.h
/// A plain CSV of every particle's state, written when a run blows up so that the cause can be
/// inspected (pandas, ParaView's CSV reader).

#include "Particles/ParticleHandler.h"

#include <cstdint>
#include <string>

namespace janssen {

/// Writes one row per particle (index, species, radius, position, velocity, angular velocity,
/// force), preceded by comment lines with the time, step and reason. Throws std::runtime_error if
/// the file cannot be written.
void writeParticleStateCsv(const std::string& path, const ParticleHandler& particles, double time,
                           std::uint64_t step, const std::string& reason);

} // namespace janssen
