/// \file RestartInfo.cpp
/// restart-info FILE: prints what a restart file holds (its version, the clock, the particles'
/// count, mass and extent, every wall's state, the number of springs and the config it was run with).
/// Exit code 0, or 2 with a one-line message if FILE is not a usable restart file.

#include "IO/RestartFile.h"
#include "ToolMain.h"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

using namespace janssen;

namespace {

std::string vectorText(const Vec3& v) {
    std::ostringstream out;
    out << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
    return out.str();
}

/// The box the spheres fill (centre +- radius), as "x [a, b]  y [c, d]  z [e, f] m".
std::string sphereExtentText(const ParticleHandler& particles) {
    if (particles.empty()) {
        return "none (no particles)";
    }
    Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 high = -low;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        low = low.cwiseMin(particles.position[i] - Vec3::Constant(particles.radius[i]));
        high = high.cwiseMax(particles.position[i] + Vec3::Constant(particles.radius[i]));
    }
    std::ostringstream out;
    const char* axes = "xyz";
    for (int axis = 0; axis < 3; ++axis) {
        out << (axis > 0 ? "  " : "") << axes[axis] << " [" << low[axis] << ", " << high[axis] << ']';
    }
    out << " m";
    return out.str();
}

void printRestartData(const RestartData& data, std::ostream& out) {
    out << std::setprecision(10); // scalars; vectors have the default 6 digits, to keep lines short
    out << "restart file    " << data.path << '\n';
    out << "format version  " << data.formatVersion << '\n';
    out << "time            " << data.time << " s\n";
    out << "step            " << data.step << '\n';
    out << "time step       " << data.timeStep << " s\n";
    out << "particles       " << data.particles.size() << '\n';
    if (!data.particles.empty()) {
        const auto [lowest, highest] =
            std::minmax_element(data.particles.id.begin(), data.particles.id.end());
        out << "particle ids    " << *lowest << " to " << *highest << '\n';
    }
    out << "total mass      " << data.particles.totalMass() << " kg\n";
    out << "bounding box    " << sphereExtentText(data.particles) << '\n';
    out << "walls           " << data.walls.size() << '\n';
    std::size_t nameWidth = 0;
    for (const WallState& wall : data.walls) {
        nameWidth = std::max(nameWidth, wall.name.size());
    }
    for (const WallState& wall : data.walls) {
        out << "  " << std::left << std::setw(static_cast<int>(nameWidth)) << wall.name << std::right
            << "  origin " << vectorText(wall.origin) << " m  velocity " << vectorText(wall.velocity)
            << " m/s  normal " << vectorText(wall.normal) << "  force " << vectorText(wall.force) << " N";
        if (!wall.extra.empty()) {
            out << "  extra state:";
            for (const double value : wall.extra) {
                out << ' ' << value;
            }
        }
        out << '\n';
    }
    out << "pair springs    " << data.pairSprings.size() << '\n';
    out << "wall springs    " << data.wallSprings.size() << '\n';
    std::vector<std::string> configLines;
    std::istringstream config(data.config);
    for (std::string line; std::getline(config, line);) {
        configLines.push_back(line);
    }
    out << "config text     " << configLines.size() << " lines\n";
    for (const std::string& line : configLines) {
        out << "  " << line << '\n';
    }
}

} // namespace

int main(int argc, char** argv) {
    const std::string usage = "restart-info FILE   (prints what the restart file FILE holds)";
    return tools::runTool("restart-info", [&] {
        if (argc == 2 && std::string(argv[1]) == "--help") {
            std::cout << "usage: " << usage << '\n';
            return 0;
        }
        if (argc != 2) {
            throw tools::UsageError(usage);
        }
        printRestartData(readRestartFile(argv[1]), std::cout);
        return 0;
    });
}
