/// \file RestartToVtk.cpp
/// restart-to-vtk FILE [OUTDIR]: writes the state held in a restart file as VTK files for ParaView,
/// OUTDIR/<stem>_particles.vtu and OUTDIR/<stem>_walls.vtu (<stem>: FILE's name without its
/// extension; OUTDIR defaults to the current directory). The walls are drawn from their stored
/// normal and origin, clipped to the particles' bounding box enlarged by three diameters.
/// Exit code 0, or 2 with a one-line message if FILE is not a usable restart file.

#include "IO/RestartFile.h"
#include "IO/VtkWriter.h"
#include "ToolMain.h"

#include <filesystem>
#include <iostream>

using namespace janssen;

namespace {

/// Plain planes with the stored walls' position, velocity and force (their motion laws are the
/// driver's, and not needed to draw them).
WallHandler planesOf(const std::vector<WallState>& states) {
    WallHandler walls;
    for (const WallState& state : states) {
        auto& wall = walls.emplace<InfiniteWall>(state.name, SpeciesIndex{0}, state.normal, state.origin);
        wall.setState(state.origin, state.velocity);
        wall.addForce(state.force, state.torque);
    }
    return walls;
}

/// Where to clip the walls: the particles' bounding box, enlarged by three diameters in all.
AxisAlignedBox wallClipBox(const ParticleHandler& particles) {
    const double extraMargin = 2.0 * (2.0 * particles.maxRadius()); // paddedBoundingBox adds one
    return paddedBoundingBox(particles).shrunk(-extraMargin);
}

} // namespace

int main(int argc, char** argv) {
    const std::string usage =
        "restart-to-vtk FILE [OUTDIR]   (writes the state in restart file FILE as VTK files)";
    return tools::runTool("restart-to-vtk", [&] {
        if (argc == 2 && std::string(argv[1]) == "--help") {
            std::cout << "usage: " << usage << '\n';
            return 0;
        }
        if (argc != 2 && argc != 3) {
            throw tools::UsageError(usage);
        }
        const std::filesystem::path restartPath = argv[1];
        const std::filesystem::path outputDirectory = argc == 3 ? argv[2] : ".";
        const RestartData data = readRestartFile(restartPath.string());

        std::filesystem::create_directories(outputDirectory);
        const std::string stem = restartPath.stem().string();
        const std::string particlesPath = (outputDirectory / (stem + "_particles.vtu")).string();
        writeParticlesVtu(particlesPath, data.particles, /*compress=*/true);
        std::cout << "wrote " << particlesPath << " (" << data.particles.size()
                  << " particles, t = " << data.time << " s)\n";

        const AxisAlignedBox clipBox = wallClipBox(data.particles);
        if (data.walls.empty() || clipBox.isEmpty()) {
            std::cout << "no walls file: "
                      << (data.walls.empty() ? "no walls" : "no particles to clip the walls to") << '\n';
            return 0;
        }
        const std::string wallsPath = (outputDirectory / (stem + "_walls.vtu")).string();
        writeWallsVtu(wallsPath, planesOf(data.walls), clipBox, /*compress=*/true);
        std::cout << "wrote " << wallsPath << " (" << data.walls.size()
                  << " walls, clipped to the particles' box)\n";
        return 0;
    });
}
