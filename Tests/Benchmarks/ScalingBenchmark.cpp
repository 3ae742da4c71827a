/// \file ScalingBenchmark.cpp
/// Cost per particle-timestep against the number of particles. The bed is the settled Janssen bed
/// of settled-bed-benchmark (N = 3183 in a 0.025 x 0.025 m box) copied K times side by side along x
/// into one box K times as wide, with the same depth and height (so the same depth-to-diameter
/// ratio), and walls only around the whole: N = 3183 K, from K = 1 to 316 (1e6 particles). The
/// smallest case, N = 1000, is the lowest 1000 grains of one bed. For each N it prints the
/// particle-timesteps per second (median of the repeats) and the memory per particle (the growth
/// of the peak resident set while building and running that case, over N).
///
///     scaling-benchmark --bed settled-bed-N3183-tc0.0001.restart [--copies 1,10,100,316] [--threads 1]
///     [--sort-interval N]

#include "DPMBase.h"
#include "IO/RestartFile.h"

#include <boost/program_options.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <sstream>
#include <vector>

namespace po = boost::program_options;
using namespace janssen;

namespace {

/// The peak resident set size of this process [bytes].
double peakResidentBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) * 1024.0;
}

class TiledBed : public DPMBase {
public:
    TiledBed(const RestartData& bed, std::size_t copies, std::size_t keepLowest, unsigned threads) {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-4;
        law.restitution = 0.8;
        law.slidingFriction = 0.5;
        const auto glass = species().add({"glass", 2500.0, LinearViscoelasticFrictionLaw(law)});
        const auto wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        species().setPairLaw(glass, wall, LinearViscoelasticFrictionLaw(law));
        const double w = 0.025;
        const double width = w * static_cast<double>(copies);
        walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("x0", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("x1", wall, Vec3(1, 0, 0), Vec3(width, 0, 0));
        walls().emplace<InfiniteWall>("y0", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("y1", wall, Vec3(0, 1, 0), Vec3(0, w, 0));

        std::vector<std::size_t> order(bed.particles.size());
        std::iota(order.begin(), order.end(), 0);
        if (keepLowest > 0 && keepLowest < order.size()) {
            std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
                return bed.particles.position[a].z() < bed.particles.position[b].z();
            });
            order.resize(keepLowest);
            std::sort(order.begin(), order.end());
        }
        particles().reserve(order.size() * copies);
        // Every other copy is the mirror image (x -> -x) of the bed, so that at each seam a grain
        // that leaned on the removed side wall meets its own mirror image: the pair's normal force
        // equals the wall's (twice the overlap at half the effective mass), and the seam holds.
        // Plain shifted copies lose that support and loosen (0.05 contacts per particle instead of
        // 2 after a few hundred steps, measured).
        for (std::size_t c = 0; c < copies; ++c) {
            const bool mirrored = c % 2 == 1;
            const double origin = w * static_cast<double>(mirrored ? c + 1 : c);
            for (std::size_t i : order) {
                Vec3 x = bed.particles.position[i];
                Vec3 v = bed.particles.velocity[i];
                Vec3 omega = bed.particles.angularVelocity[i];
                if (mirrored) {
                    x.x() = -x.x();
                    v.x() = -v.x();
                    omega.y() = -omega.y(); // an angular velocity is a pseudovector
                    omega.z() = -omega.z();
                }
                x.x() += origin;
                particles().add(x, bed.particles.radius[i], glass, 2500.0, v, omega);
            }
        }
        interactions().setThreadCount(threads);
        setTimeStepFraction(1.0 / 50.0);
    }
};

std::vector<std::size_t> parseList(const std::string& text) {
    std::vector<std::size_t> values;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        values.push_back(std::stoul(item));
    }
    return values;
}

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::string bedFile = "settled-bed-N3183-tc0.0001.restart";
    std::string copiesText = "0,1,3,10,32,100,316";
    std::size_t steps = 200;
    std::size_t repeats = 3;
    std::size_t warmup = 200;
    unsigned threads = 1;
    std::uint64_t sortInterval = 0;
    po::options_description options("scaling-benchmark options");
    options.add_options()("help", "show this help")("bed", po::value(&bedFile)->default_value(bedFile),
                                                    "settled bed written by settled-bed-benchmark")(
        "copies", po::value(&copiesText)->default_value(copiesText),
        "comma-separated numbers of bed copies; 0 = the lowest 1000 grains of one bed")(
        "steps", po::value(&steps)->default_value(steps), "time steps per timed repeat")(
        "repeats", po::value(&repeats)->default_value(repeats),
        "timed repeats per size")("warmup", po::value(&warmup)->default_value(warmup),
                                  "untimed steps before timing (the seams settle)")(
        "threads", po::value(&threads)->default_value(threads), "threads of the force loops")(
        "sort-interval", po::value(&sortInterval)->default_value(sortInterval),
        "renumber the particles by cell before timing and every this many steps (0: never)");
    po::variables_map arguments;
    try {
        po::store(po::parse_command_line(argc, argv, options), arguments);
        po::notify(arguments);
        if (arguments.count("help")) {
            std::cout << options << "\n";
            return 0;
        }
        const RestartData bed = readRestartFile(bedFile);
        // The last four columns tell how much of the bed is at rest and what the force loop walks:
        // contacts per particle (pair and wall contacts after the timed steps), the mean kinetic
        // energy per particle, the neighbour-list pairs per particle and the list rebuilds during
        // the timed steps.
        std::printf("%10s %14s %12s %12s %14s %10s %12s %12s %10s %9s\n", "N", "pts/s median", "min", "max",
                    "ns/pts", "B/particle", "contacts/p", "E_kin/p [J]", "list/p", "rebuilds");
        for (std::size_t copies : parseList(copiesText)) {
            const double memoryBefore = peakResidentBytes();
            TiledBed tiled(bed, std::max<std::size_t>(copies, 1), copies == 0 ? 1000 : 0, threads);
            tiled.initialize();
            if (sortInterval > 0) {
                tiled.setSortInterval(sortInterval);
                tiled.interactions().sortParticlesByCell(tiled.particles());
            }
            for (std::size_t s = 0; s < warmup; ++s) {
                tiled.timeStep();
            }
            std::vector<double> rates;
            const std::size_t rebuildsBefore = tiled.interactions().rebuildCount();
            const auto n = static_cast<double>(tiled.particles().size());
            for (std::size_t r = 0; r < repeats; ++r) {
                const auto start = std::chrono::steady_clock::now();
                for (std::size_t s = 0; s < steps; ++s) {
                    tiled.timeStep();
                }
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                rates.push_back(n * static_cast<double>(steps) / seconds);
            }
            std::sort(rates.begin(), rates.end());
            const double median = rates[rates.size() / 2];
            // The peak only grows; a case smaller than an earlier one shows 0 (run sizes in increasing
            // order).
            const double bytesPerParticle = std::max(0.0, peakResidentBytes() - memoryBefore) / n;
            const ContactStatistics contacts = tiled.contactStatistics();
            const double contactsPerParticle =
                static_cast<double>(contacts.particleContacts + contacts.wallContacts) / n;
            const double listPairsPerParticle =
                static_cast<double>(tiled.interactions().pairList().size()) / n;
            std::printf("%10.0f %14.4g %12.4g %12.4g %14.2f %10.0f %12.3f %12.3g %10.3f %9zu\n", n, median,
                        rates.front(), rates.back(), 1e9 / median, bytesPerParticle, contactsPerParticle,
                        tiled.particles().kineticEnergy() / n, listPairsPerParticle,
                        tiled.interactions().rebuildCount() - rebuildsBefore);
        }
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    return 0;
}
