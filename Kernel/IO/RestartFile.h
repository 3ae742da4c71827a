#pragma once
/// \file RestartFile.h
/// Restart files: the complete state of a simulation (time and step, every particle, every wall's
/// motion state, every contact's tangential spring, the random generator state and the resolved
/// config), in a versioned binary format with a checksum (Documentation/Output.md describes it).
/// Continuing from one gives the same trajectory, bit for bit, as never having stopped.

#include "Interactions/ContactLists.h"
#include "Particles/ParticleHandler.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace janssen {

class DPMBase;

/// A restart file that cannot be used; what() says which file and why.
class RestartError : public std::runtime_error {
public:
    /// `what` names the file and the reason.
    explicit RestartError(const std::string& what) : std::runtime_error(what) {}
};

/// The state of one wall as stored: its motion law is not stored (the driver rebuilds the walls
/// from the config), only where it is and how fast it moves, plus any extra state a wall type has.
struct WallState {
    /// The wall's name; walls are matched by name when a restart is applied.
    std::string name;
    Vec3 normal = Vec3::Zero(); ///< not restored (the driver fixes it); lets tools draw the wall
    /// A point of the wall's plane [m].
    Vec3 origin = Vec3::Zero();
    /// The wall's velocity [m/s].
    Vec3 velocity = Vec3::Zero();
    Vec3 force = Vec3::Zero();  ///< from the last force evaluation, as BaseWall::force()
    Vec3 torque = Vec3::Zero(); ///< from the last force evaluation, as BaseWall::torque()
    std::vector<double> extra;  ///< wall-type specific (e.g. a free wall's mass, friction state)
};

/// Everything a restart file holds.
struct RestartData {
    std::string path; ///< the file it was read from, for messages
    /// The file's format version.
    std::uint32_t formatVersion = 0;
    /// The simulation time [s].
    double time = 0.0;
    /// The step counter.
    std::uint64_t step = 0;
    /// The time step the run used [s]; the restarted run keeps it.
    double timeStep = 0.0;
    /// Every particle, with the forces of the step it was saved at.
    ParticleHandler particles;
    /// Every wall's state, in the order of the simulation's WallHandler.
    std::vector<WallState> walls;
    std::vector<StoredSpring> pairSprings; ///< first < second, both particle indices
    std::vector<StoredSpring> wallSprings; ///< first indexes `walls` (this file's order), second a particle
    /// The random generator's state (RandomGenerator::state()).
    std::string randomState;
    std::string config; ///< the resolved config the run was made with (INI text)
};

/// The format version this build writes. Version 2 added the particle ids.
constexpr std::uint32_t restartFormatVersion = 2;
/// The oldest version this build reads (version 1 files get ids 0 to N - 1 in index order).
constexpr std::uint32_t oldestReadableRestartVersion = 1;

/// Writes simulation's state to `path` atomically (to a temporary name, then renamed). Throws
/// RestartError if the simulation is not initialised yet or the file cannot be written.
void writeRestartFile(const std::string& path, const DPMBase& simulation, const std::string& resolvedConfig);

/// Reads a restart file; throws RestartError for a missing, truncated, corrupt (checksum) or
/// wrong-version file, with the path and the reason in the message.
RestartData readRestartFile(const std::string& path);

/// Puts a restart state into a simulation whose species and walls are already set up: replaces
/// the particles, sets each wall's state (matched by name; a missing or extra wall, or one with
/// another normal, is a RestartError), restores the springs, the clock and the random generator,
/// and marks the simulation initialised with the stored forces (none are recomputed), so that
/// timeStep() continues the run bit for bit. That needs the walls in the order they had when the
/// file was written (a particle sums its wall forces in wall order); another order gives a warning.
void applyRestart(const RestartData& data, DPMBase& simulation);

} // namespace janssen
