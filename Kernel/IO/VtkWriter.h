#pragma once
/// \file VtkWriter.h
/// VTK XML output for ParaView, written with the VTK library (vtkXMLUnstructuredGridWriter), in
/// binary appended encoding, optionally zlib-compressed:
///  - particles: one vertex cell per particle, with point arrays radius, velocity,
///    angular_velocity, force and species;
///  - walls: each plane clipped to a box, as one polygon cell, with cell arrays wall_index, normal,
///    velocity and force, and the wall names as field data wall_name;
///  - a .pvd collection that lists every frame with its time, so ParaView opens the series at once.
/// Every file is written under a temporary name and renamed (IO/AtomicFile.h).

#include "Math/AxisAlignedBox.h"
#include "Particles/ParticleHandler.h"
#include "Walls/WallHandler.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace janssen {

/// Throws std::runtime_error (one line, naming the file) if VTK cannot write it.
void writeParticlesVtu(const std::string& path, const ParticleHandler& particles, bool compress);

/// Walls that miss the box are left out (their index is in wall_index for the rest).
void writeWallsVtu(const std::string& path, const WallHandler& walls, const AxisAlignedBox& clipBox,
                   bool compress);

/// The particles' bounding box, padded on every side by the largest diameter: where to clip walls
/// when the driver has not set a domain. Empty (max < min) when there are no particles.
AxisAlignedBox paddedBoundingBox(const ParticleHandler& particles);

/// One entry of a .pvd collection.
struct PvdDataSet {
    /// The frame's simulation time [s].
    double time = 0.0;
    int part = 0;     ///< 0 particles, 1 walls
    std::string file; ///< relative to the .pvd's directory
};

/// Writes a .pvd collection (with Boost.PropertyTree's XML writer), atomically.
void writePvd(const std::filesystem::path& path, const std::vector<PvdDataSet>& dataSets);
/// Reads one back; throws std::runtime_error naming the file if it is not a VTK collection.
std::vector<PvdDataSet> readPvd(const std::filesystem::path& path);

/// The VTK frames of one run: `<name>_particles_<k>.vtu` and `<name>_walls_<k>.vtu` for k = 0, 1, ...,
/// listed with their times in `<name>.pvd`, which is rewritten after every frame.
class VtkTimeSeries {
public:
    /// For a restarted run, `resumeAfterTime` keeps the frames of an existing `<name>.pvd` up to that
    /// time and numbers the new frames after them.
    VtkTimeSeries(std::filesystem::path directory, std::string name, bool compress,
                  std::optional<double> resumeAfterTime = std::nullopt);

    /// Writes frame k (particles and walls clipped to `clipBox`) for simulation time `time` and rewrites
    /// the .pvd.
    void writeFrame(double time, const ParticleHandler& particles, const WallHandler& walls,
                    const AxisAlignedBox& clipBox);

    /// The number of frames written, including those kept from a restarted run.
    std::size_t frameCount() const { return frameCount_; }
    /// `<directory>/<name>.pvd`
    std::filesystem::path pvdPath() const { return directory_ / (name_ + ".pvd"); }

private:
    std::filesystem::path directory_;
    std::string name_;
    bool compress_;
    std::size_t frameCount_ = 0;
    std::vector<PvdDataSet> dataSets_;
};

} // namespace janssen
