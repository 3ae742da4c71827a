/// \file SettledBedBenchmark.cpp
/// Times the force-and-integration loop on the paper's settled bed: N = 3183 spheres of
/// d = 5 mm +-5 % (rho = 2500) in a 0.025 x 0.025 m box with frictional walls, tc = 1e-4 s,
/// dt = tc/50, e = 0.8, mu = mu_w = 0.5, no output. The bed is poured and settled first (not
/// timed), then several repeats of a fixed number of steps are timed; the figure of merit is
/// particle-timesteps per second = N x steps / wall-clock seconds, and the last line is
/// `particle-timesteps/s: <median>`.

#include "DPMBase.h"
#include "IO/RestartFile.h"
#include "Particles/RandomInsertion.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <vector>

namespace po = boost::program_options;
using namespace janssen;

namespace {

struct BenchmarkSettings {
    std::size_t particles = 3183;
    double width = 0.025;
    double contactTime = 1e-4;
    double settleTime = 1.0;
    std::size_t steps = 2000;
    std::size_t repeats = 5;
    std::uint64_t seed = 1;
    std::string bedFile; ///< settled bed to reuse (written on the first run)
    unsigned threads = 1;
    double wallVelocity = 0.0;      ///< > 0: the x = W wall moves out at this speed while timing
    std::string lammpsData;         ///< write the settled bed as a LAMMPS data file and stop
    std::uint64_t sortInterval = 0; ///< renumber the particles by cell every this many steps
};

/// The bed as a LAMMPS data file (atom_style sphere: id type diameter density x y z), so that
/// Tests/Benchmarks/lammps runs the very same configuration.
void writeLammpsData(const std::string& path, const ParticleHandler& particles, double width) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (out == nullptr) {
        throw std::runtime_error("cannot write '" + path + "'");
    }
    double top = 0.0;
    for (const Vec3& x : particles.position) {
        top = std::max(top, x.z());
    }
    std::fprintf(out, "JanssenDPM settled bed\n\n%zu atoms\n1 atom types\n\n", particles.size());
    std::fprintf(out, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n\nAtoms # sphere\n\n", width, width,
                 top + 0.01);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double diameter = 2.0 * particles.radius[i];
        const double density =
            particles.mass[i] / (3.14159265358979323846 / 6.0 * diameter * diameter * diameter);
        const Vec3& x = particles.position[i];
        std::fprintf(out, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, diameter, density, x.x(), x.y(),
                     x.z());
    }
    std::fclose(out);
}

class PaperBed : public DPMBase {
public:
    explicit PaperBed(const BenchmarkSettings& settings) : settings_(settings) {}

    void setupInitialConditions() override {
        setName("settled-bed-benchmark");
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = settings_.contactTime;
        law.restitution = 0.8;
        law.slidingFriction = 0.5;
        const auto glass = species().add({"glass", 2500.0, LinearViscoelasticFrictionLaw(law)});
        const auto wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        species().setPairLaw(glass, wall, LinearViscoelasticFrictionLaw(law));
        const double w = settings_.width;
        walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("x0", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("x1", wall, Vec3(1, 0, 0), Vec3(w, 0, 0));
        walls().emplace<InfiniteWall>("y0", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("y1", wall, Vec3(0, 1, 0), Vec3(0, w, 0));
        // A loose random fill (solid fraction ~0.25) of a tall region inside the box.
        const double solidVolume = static_cast<double>(settings_.particles) * 3.14159265 / 6.0 * 1.25e-7;
        const double height = solidVolume / (0.25 * w * w);
        RandomInsertionSettings insertion;
        insertion.count = settings_.particles;
        insertion.species = glass;
        random() = RandomGenerator(settings_.seed);
        insertRandomSpheres(particles(), {Vec3(0, 0, 0), Vec3(w, w, height)}, insertion, random());
        setTimeStepFraction(1.0 / 50.0);
    }

private:
    BenchmarkSettings settings_;
};

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0); // line by line, also into a log file
    BenchmarkSettings settings;
    po::options_description options("settled-bed-benchmark options");
    options.add_options()("help", "show this help")(
        "particles", po::value(&settings.particles)->default_value(settings.particles),
        "number of particles")(
        "contact-time", po::value(&settings.contactTime)->default_value(settings.contactTime),
        "tc [s]")("settle-time", po::value(&settings.settleTime)->default_value(settings.settleTime),
                  "simulated pouring and settling time before timing [s]")(
        "steps", po::value(&settings.steps)->default_value(settings.steps), "time steps per timed repeat")(
        "repeats", po::value(&settings.repeats)->default_value(settings.repeats), "number of timed repeats")(
        "seed", po::value(&settings.seed)->default_value(settings.seed), "random seed of the fill")(
        "bed", po::value(&settings.bedFile),
        "restart file of the settled bed: read if it exists, else written after settling (default: "
        "settled-bed-N<N>-tc<tc>.restart in the current directory)")(
        "threads", po::value(&settings.threads)->default_value(settings.threads),
        "OpenMP threads")("wall-velocity", po::value(&settings.wallVelocity)->default_value(0.0),
                          "if > 0, the x = W wall moves outward at this speed [m/s] during the timed steps")(
        "sort-interval", po::value(&settings.sortInterval)->default_value(0),
        "renumber the particles by linked cell every this many steps (0 = never; also once before timing)")(
        "export-lammps", po::value(&settings.lammpsData),
        "write the settled bed as a LAMMPS data file and exit");
    po::variables_map arguments;
    try {
        po::store(po::parse_command_line(argc, argv, options), arguments);
        po::notify(arguments);
    } catch (const po::error& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    if (arguments.count("help")) {
        std::cout << options << "\n";
        return 0;
    }
    if (settings.repeats == 0 || settings.steps == 0) {
        std::cerr << "error: --steps and --repeats must be at least 1\n";
        return 2;
    }

    if (settings.bedFile.empty()) {
        char name[128];
        std::snprintf(name, sizeof name, "settled-bed-N%zu-tc%g.restart", settings.particles,
                      settings.contactTime);
        settings.bedFile = name;
    }
    PaperBed bed(settings);
    bed.interactions().setThreadCount(settings.threads);
    if (std::filesystem::exists(settings.bedFile)) {
        bed.setupInitialConditions();
        applyRestart(readRestartFile(settings.bedFile), bed);
        std::printf("bed: read the settled bed from %s\n", settings.bedFile.c_str());
    } else {
        bed.initialize();
        const auto settleStart = std::chrono::steady_clock::now();
        const auto settleSteps = static_cast<std::uint64_t>(settings.settleTime / bed.timeStepSize());
        for (std::uint64_t s = 0; s < settleSteps; ++s) {
            bed.timeStep();
        }
        const double settleSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - settleStart).count();
        std::printf("bed: settled for %.2f s simulated (%.1f s wall, %.3g particle-steps/s), written to %s\n",
                    settings.settleTime, settleSeconds,
                    static_cast<double>(settleSteps * bed.particles().size()) / settleSeconds,
                    settings.bedFile.c_str());
        writeRestartFile(settings.bedFile, bed, "");
    }
    if (!settings.lammpsData.empty()) {
        writeLammpsData(settings.lammpsData, bed.particles(), settings.width);
        std::printf("wrote %s\n", settings.lammpsData.c_str());
        return 0;
    }
    const double weight = bed.particles().totalMass() * 9.81;
    const auto stats = bed.contactStatistics();
    std::printf(
        "bed: N = %zu, dt = %.3g s, kinetic energy %.3g J, contacts %zu + %zu wall, max overlap %.3g d, "
        "F_base/Mg = %.4f, threads %u\n",
        bed.particles().size(), bed.timeStepSize(), bed.particles().kineticEnergy(), stats.particleContacts,
        stats.wallContacts, stats.maxRelativeOverlap, -bed.walls()[0].force().z() / weight, settings.threads);
    if (settings.sortInterval > 0) {
        bed.setSortInterval(settings.sortInterval);
        bed.interactions().sortParticlesByCell(bed.particles());
        bed.refreshForces();
    }
    if (settings.wallVelocity > 0.0) {
        bed.walls()[2].setConstantVelocity(Vec3(settings.wallVelocity, 0, 0), bed.time());
        std::printf("moving wall: x = W moves out at %.3g m/s while timing\n", settings.wallVelocity);
    }

    std::vector<double> rates;
    const std::size_t rebuildsBefore = bed.interactions().rebuildCount();
    for (std::size_t r = 0; r < settings.repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        for (std::size_t s = 0; s < settings.steps; ++s) {
            bed.timeStep();
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        rates.push_back(static_cast<double>(settings.steps * bed.particles().size()) / seconds);
        std::printf("repeat %zu: %.4g particle-timesteps/s\n", r + 1, rates.back());
    }
    const auto [lowest, highest] = std::minmax_element(rates.begin(), rates.end());
    std::printf("list rebuilds during timing: %zu in %zu steps\n",
                bed.interactions().rebuildCount() - rebuildsBefore, settings.repeats * settings.steps);
    std::printf("spread: min %.4g, max %.4g\n", *lowest, *highest);
    std::printf("particle-timesteps/s: %.4g\n", median(rates));
    return 0;
}
