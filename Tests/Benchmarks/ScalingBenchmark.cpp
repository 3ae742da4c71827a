/// \file ScalingBenchmark.cpp
/// Cost per particle-timestep against the number of particles. The bed is the settled Janssen bed
/// of settled-bed-benchmark (N = 3183 in a 0.025 x 0.025 m box) copied K times side by side along x
/// into one box K times as wide, with the same depth and height (so the same depth-to-diameter
/// ratio), and walls only around the whole: N = 3183 K, from K = 1 to 316 (1e6 particles). The
/// smallest case, N = 1000, is the lowest 1000 grains of one bed. For each N it prints the
/// particle-timesteps per second (median of the repeats) and the memory per particle: the growth
/// of the peak resident set while building and running that case, over N, and (last column) the
/// growth of the heap in use over the same span. The peak hides a case whose memory fits under an
/// earlier peak (reading the bed's restart file makes one of about 1.6 MB, so the 1000-grain case
/// shows 0 or too little); the heap in use counts every byte allocated for the case, whether its
/// pages were touched or not (an upper bound for the heap's part of the resident set).
///
/// A tiled bed is not at rest at first: a grain and its mirror image cannot slide against each
/// other (their contact points move alike), so a seam is a frictionless wall where the paper's
/// bed had a frictional one, and the grains that the removed wall's friction held (the Janssen
/// effect) slump. Two copies lose contacts from 2.0 to 1.3 per particle within 0.02 s, their
/// kinetic energy rises a hundredfold, and they are at rest again after some 0.1-0.2 s (1e-8 and
/// 1.3e-9 J per particle, against 2e-9 for the paper's bed; PerformanceLog.md, sixteenth session).
/// `--settle S` times each size S seconds of simulated time after its tiling: the first run
/// settles it (quiet steps on `--settle-threads`, which do not change the bits) and writes it as
/// a restart file to the folder of `--settled-beds` (default: the folder of --bed), and later runs
/// read it; a file made from another bed or for another time is made again. Without it the beds
/// are timed `--warmup` steps after the tiling, in their slump.
///
///     scaling-benchmark --bed settled-bed-N3183-tc0.0001.restart [--copies 1,10,100,316] [--threads 1]
///     [--settle S] [--settled-beds DIR] [--settle-threads 2]
///     [--sort-interval N] [--interleave] [--layout tiled|separate|separate-same]
///     [--pair-loop automatic|rows|branch-free] [--stepping quiet|unpaired|single]
///     [--paired-skin-fraction f] [--balancer-window N]
///
/// `--stepping quiet` (the default) takes each repeat's steps in one DPMBase::quietTimeSteps call
/// (no output runs between them, and the next step's drift is done in this step's force loop; on
/// one thread or two, two steps share a pass where they can, InteractionHandler's paired steps);
/// `unpaired` does the same with paired steps off; `single` calls timeStep() once per step, as a
/// driver with per-step hooks does. The last column is the share of the timed steps that were
/// paired.
///
/// The machine's speed drifts by tens of per cent between minutes, and a size's repeats run
/// within the same minute or two: `--interleave` keeps every size in memory and runs one repeat of
/// each size in turn, so that all sizes share the drift. It then also prints each size's cost
/// relative to the round's median over the sizes (median over the rounds), and the flatness: the
/// largest and smallest of those relative costs. (Memory is then the growth while building and
/// warming up the size, before the timed rounds.)
///
/// `--layout separate` makes size K of K separate simulations of one bed each, stepped in turn
/// (same memory, same work), bed k turned by the k-th of the square's eight symmetries, so that
/// no two of the first eight walk their lists in the same order of touching and missing pairs;
/// `separate-same` makes all K the same bed. The two differ only in how many distinct sequences
/// of branch outcomes a round of steps presents to the processor's branch predictor: this tells
/// a cost of memory from one of mispredicted branches.

#include "DPMBase.h"
#include "IO/RestartFile.h"

#include "BenchmarkOptions.h"
#include "CommaList.h"

#include <boost/crc.hpp>
#include <boost/program_options.hpp>

#include <sys/resource.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace janssen;

namespace {

/// The bytes the heap holds in use now (all arenas, mmap'ed blocks included; 0 without glibc).
double heapInUseBytes() {
#if defined(__GLIBC__)
    const struct mallinfo2 info = mallinfo2();
    return static_cast<double>(info.uordblks + info.hblkhd);
#else
    return 0.0;
#endif
}

/// The peak resident set size of this process [bytes].
double peakResidentBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) * 1024.0;
}

/// Turns a grain of a w x w box (about the box's vertical axis) by one of the square's eight
/// symmetries: `symmetry` % 4 quarter turns, then a mirror x -> -x if `symmetry` >= 4. The
/// angular velocity is a pseudovector: a mirror flips its components in the mirror plane.
void applySquareSymmetry(unsigned symmetry, double w, Vec3& x, Vec3& v, Vec3& omega) {
    const double centre = 0.5 * w;
    auto quarterTurn = [](Vec3& a) { a = Vec3(-a.y(), a.x(), a.z()); };
    x.x() -= centre;
    x.y() -= centre;
    for (unsigned turn = 0; turn < symmetry % 4; ++turn) {
        quarterTurn(x);
        quarterTurn(v);
        quarterTurn(omega);
    }
    if (symmetry >= 4) {
        x.x() = -x.x();
        v.x() = -v.x();
        omega.y() = -omega.y();
        omega.z() = -omega.z();
    }
    x.x() += centre;
    x.y() += centre;
}

class TiledBed : public DPMBase {
public:
    /// `symmetry` (0-7) turns the bed about its box's axis by symmetry % 4 quarter turns, then
    /// mirrors it (x -> -x) if symmetry >= 4, before it is copied.
    /// `withGrains` false: the box, species and walls only (a settled bed's restart file then
    /// supplies the grains, applyRestart).
    TiledBed(const RestartData& bed, std::size_t copies, std::size_t keepLowest, unsigned threads,
             unsigned symmetry = 0, bool withGrains = true) {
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
        interactions().setThreadCount(threads);
        setTimeStepFraction(1.0 / 50.0);
        if (!withGrains) {
            return;
        }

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
                applySquareSymmetry(symmetry, w, x, v, omega);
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
    }
};

/// How a size of K bed copies is laid out (see the file comment).
enum class Layout { tiled, separate, separateSame };

/// One size of the scaling run: its bed (or beds) and what was measured on it.
struct SizeCase {
    std::vector<std::unique_ptr<TiledBed>> beds; ///< one tiled bed, or K separate ones
    double n = 0.0;                              ///< particles, over all beds
    double bytesPerParticle = 0.0;               ///< growth of the peak resident set over n
    double heapBytesPerParticle = 0.0;           ///< growth of the heap in use over n
    std::size_t rebuildsBefore = 0;              ///< list rebuilds before the timed steps
    std::size_t pairedBefore = 0;                ///< pairs of paired steps before the timed steps
    double timedSteps = 0.0;                     ///< steps of each bed in the timed repeats
    std::vector<double> rates;                   ///< particle-timesteps per second of each repeat, in order

    /// The list rebuilds so far, over all beds.
    std::size_t rebuilds() const {
        std::size_t count = 0;
        for (const auto& bed : beds) {
            count += bed->interactions().rebuildCount();
        }
        return count;
    }
    /// The pairs of paired steps so far, over all beds.
    std::size_t paired() const {
        std::size_t count = 0;
        for (const auto& bed : beds) {
            count += bed->interactions().pairedStepCount();
        }
        return count;
    }
};

/// How every bed of a run is set up.
struct BedSettings {
    unsigned threads = 1;
    std::uint64_t sortInterval = 0; ///< renumber by cell before timing and every this many steps; 0: never
    std::size_t warmup = 200;       ///< untimed steps
    PairLoop pairLoop = PairLoop::automatic;
    std::uint32_t forceChunk = InteractionHandler::defaultForceChunk; ///< particles per force-loop chunk
    bool pairedSteps = true; ///< quiet steps may pair (InteractionHandler::setPairedSteps)
    /// The skin share of the margin paired steps need (InteractionHandler::setPairedStepsMargin).
    double pairedSkinFraction = InteractionHandler::defaultPairedSkinFraction;
    /// Steps between the thread balancer's updates (InteractionHandler::setBalancerWindow).
    unsigned balancerWindow = ThreadRangeBalancer::defaultWindow;
};

/// The bed of size `copies`: that many copies side by side, or for 0 the lowest 1000 grains of one.
std::unique_ptr<TiledBed> bedOfSize(const RestartData& bed, std::size_t copies, unsigned threads,
                                    unsigned symmetry = 0, bool withGrains = true) {
    return std::make_unique<TiledBed>(bed, std::max<std::size_t>(copies, 1), copies == 0 ? 1000 : 0, threads,
                                      symmetry, withGrains);
}

/// The tiled beds, settled after tiling (see the file comment): how long, where they are kept,
/// and on how many threads a missing one is settled.
struct SettledBeds {
    double seconds = 0.0; ///< simulated time of settling after the tiling; 0: time the beds as tiled
    std::string folder;   ///< where the settled beds' restart files are read and written
    unsigned threads = 2; ///< threads that settle a missing bed (the bits do not depend on them)
};

/// What a settled bed's restart file records of how it was made: the source bed (its size, step
/// and a checksum of its grains' positions and velocities, so that a bed poured again, or moved,
/// is recognised by what it holds), the copies and the time. A file that says otherwise is made
/// again.
std::string settledBedRecipe(const SettledBeds& settled, const RestartData& bed, std::size_t copies) {
    boost::crc_32_type grains;
    const ParticleHandler& source = bed.particles;
    for (const GappedArray<Vec3>* array : {&source.position, &source.velocity, &source.angularVelocity}) {
        for (const Vec3& value : *array) {
            grains.process_bytes(value.data(), sizeof(Vec3));
        }
    }
    std::ostringstream recipe;
    recipe << "# scaling-benchmark: a tiled bed settled after tiling\n"
           << "source_particles = " << source.size() << "\nsource_step = " << bed.step
           << "\nsource_grains_crc32 = " << grains.checksum() << "\ncopies = " << copies
           << "\nsettle_seconds = " << settled.seconds << "\n";
    return recipe.str();
}

std::string settledBedPath(const SettledBeds& settled, std::size_t copies) {
    std::ostringstream name;
    name << "scaling-bed-";
    if (copies == 0) {
        name << "lowest1000";
    } else {
        name << "x" << copies;
    }
    name << "-settled" << settled.seconds << "s.restart";
    return (std::filesystem::path(settled.folder) / name.str()).string();
}

/// The restart state of size `copies` settled for settled.seconds after the tiling: read from
/// its file if that was made the same way, else tiled, settled (quiet steps) and written first.
RestartData settledBed(const RestartData& bed, std::size_t copies, const SettledBeds& settled) {
    const std::string path = settledBedPath(settled, copies);
    const std::string recipe = settledBedRecipe(settled, bed, copies);
    if (std::filesystem::exists(path)) {
        RestartData stored = readRestartFile(path);
        if (stored.config == recipe) {
            return stored;
        }
        std::fprintf(stderr,
                     "settled bed %s was made from another bed or for another time: making it again\n",
                     path.c_str());
    }
    const std::unique_ptr<TiledBed> tiledBed = bedOfSize(bed, copies, settled.threads);
    TiledBed& tiled = *tiledBed;
    tiled.initialize();
    const auto steps = static_cast<std::uint64_t>(std::llround(settled.seconds / tiled.timeStepSize()));
    std::fprintf(stderr, "settling %zu grains for %g s (%llu steps) on %u threads into %s\n",
                 tiled.particles().size(), settled.seconds, static_cast<unsigned long long>(steps),
                 settled.threads, path.c_str());
    const auto start = std::chrono::steady_clock::now();
    tiled.quietTimeSteps(steps);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const ContactStatistics contacts = tiled.contactStatistics();
    const double n = static_cast<double>(tiled.particles().size());
    std::fprintf(stderr,
                 "settled in %.0f s: %.3f contacts per particle, kinetic energy %.3g J per particle\n",
                 seconds, static_cast<double>(contacts.particleContacts + contacts.wallContacts) / n,
                 tiled.particles().kineticEnergy() / n);
    writeRestartFile(path, tiled, recipe);
    return readRestartFile(path);
}

/// Builds one bed of `copies` copies (0: the lowest 1000 grains of one), or takes its grains and
/// springs from `settled` if given, renumbers it if asked and runs the untimed warm-up steps.
std::unique_ptr<TiledBed> prepareBed(const RestartData& bed, std::size_t copies, const BedSettings& settings,
                                     unsigned symmetry, const RestartData* settled = nullptr) {
    auto tiled = bedOfSize(bed, copies, settings.threads, symmetry, settled == nullptr);
    tiled->interactions().setPairLoop(settings.pairLoop);
    tiled->interactions().setForceChunk(settings.forceChunk);
    tiled->interactions().setPairedSteps(settings.pairedSteps);
    tiled->interactions().setPairedStepsMargin(InteractionHandler::defaultPairedSpeedFactor,
                                               settings.pairedSkinFraction);
    tiled->interactions().setBalancerWindow(settings.balancerWindow);
    if (settled != nullptr) {
        applyRestart(*settled, *tiled);
    } else {
        tiled->initialize();
    }
    if (settings.sortInterval > 0) {
        tiled->setSortInterval(settings.sortInterval);
        tiled->interactions().sortParticlesByCell(tiled->particles());
    }
    for (std::size_t s = 0; s < settings.warmup; ++s) {
        tiled->timeStep();
    }
    return tiled;
}

/// Builds a size: one bed of `copies` copies (its grains from `settled` if given), or (separate
/// layouts) `copies` beds of one.
SizeCase prepareSize(const RestartData& bed, std::size_t copies, const BedSettings& settings, Layout layout,
                     const RestartData* settled = nullptr) {
    SizeCase size;
    if (layout == Layout::tiled || copies <= 1) {
        size.beds.push_back(prepareBed(bed, copies, settings, 0, settled));
    } else {
        for (std::size_t k = 0; k < copies; ++k) {
            const unsigned symmetry = layout == Layout::separate ? static_cast<unsigned>(k % 8) : 0;
            size.beds.push_back(prepareBed(bed, 1, settings, symmetry));
        }
    }
    for (const auto& tiled : size.beds) {
        size.n += static_cast<double>(tiled->particles().size());
    }
    size.rebuildsBefore = size.rebuilds();
    size.pairedBefore = size.paired();
    return size;
}

/// How the timed steps are taken: one timeStep() at a time, or all of a repeat in one
/// quietTimeSteps() (no hooks between them; the next step's drift in this step's force loop).
enum class Stepping { single, quiet };

/// Times one repeat of `steps` steps (of every bed of the size, in turn).
void timeRepeat(SizeCase& size, std::size_t steps, Stepping stepping) {
    // Several beds, each with its own thread team, take turns in this process; a team that has
    // just finished would spin and yield its cores for 2 ms beside the next bed's team (a single
    // simulation never meets another team). So each team rests between its turns. (The small
    // beds' several-fold slow turns on two threads were a woken worker left on member 0's core:
    // Parallel/CoreSeparation.h.)
    // A size of one bed wakes its team untimed; the separate layouts' beds wake in turn, timed
    // (woken all at once, the later ones would yield beside the first).
    if (size.beds.size() == 1) {
        size.beds.front()->interactions().wakeThreads();
    }
    const auto start = std::chrono::steady_clock::now();
    if (stepping == Stepping::quiet) {
        for (auto& tiled : size.beds) {
            tiled->quietTimeSteps(steps);
            tiled->interactions().restThreads();
        }
    } else {
        for (std::size_t s = 0; s < steps; ++s) {
            for (auto& tiled : size.beds) {
                tiled->timeStep();
            }
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stepping != Stepping::quiet) {
        for (auto& tiled : size.beds) {
            tiled->interactions().restThreads(); // (quiet beds rested after their turns, above)
        }
    }
    size.rates.push_back(size.n * static_cast<double>(steps) / seconds);
    size.timedSteps += static_cast<double>(steps);
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

/// One line of the table (see the header printed by main).
void printSize(const SizeCase& size) {
    const double n = size.n;
    double contacts = 0.0;
    double kineticEnergy = 0.0;
    double listPairs = 0.0;
    for (const auto& tiled : size.beds) {
        const ContactStatistics statistics = tiled->contactStatistics();
        contacts += static_cast<double>(statistics.particleContacts + statistics.wallContacts);
        kineticEnergy += tiled->particles().kineticEnergy();
        listPairs += static_cast<double>(tiled->interactions().pairList().size());
    }
    const double middle = median(size.rates);
    const PairLoop loop = size.beds.front()->interactions().pairLoopInUse();
    const double pairedShare = 2.0 * static_cast<double>(size.paired() - size.pairedBefore) /
                               (size.timedSteps * static_cast<double>(size.beds.size()));
    std::printf("%10.0f %14.4g %12.4g %12.4g %14.2f %10.0f %12.3f %12.3g %10.3f %9zu %12s %7.2f %9.0f\n", n,
                middle, *std::min_element(size.rates.begin(), size.rates.end()),
                *std::max_element(size.rates.begin(), size.rates.end()), 1e9 / middle, size.bytesPerParticle,
                contacts / n, kineticEnergy / n, listPairs / n, size.rebuilds() - size.rebuildsBefore,
                loop == PairLoop::branchFree ? "branch-free" : "rows", pairedShare,
                size.heapBytesPerParticle);
}

/// Each size's cost relative to its round's median over the sizes (median over the rounds), and
/// the spread of those: the flatness that the machine's drift between rounds does not disturb.
void printFlatness(const std::vector<SizeCase>& all, std::size_t rounds) {
    std::vector<std::vector<double>> relative(all.size());
    for (std::size_t r = 0; r < rounds; ++r) {
        std::vector<double> costs;
        for (const SizeCase& size : all) {
            costs.push_back(1.0 / size.rates[r]);
        }
        const double roundMedian = median(costs);
        for (std::size_t k = 0; k < all.size(); ++k) {
            relative[k].push_back(costs[k] / roundMedian);
        }
    }
    std::printf("cost relative to the round's median over the sizes (median of %zu rounds):\n", rounds);
    double lowest = 1e300;
    double highest = 0.0;
    for (std::size_t k = 0; k < all.size(); ++k) {
        const double value = median(relative[k]);
        lowest = std::min(lowest, value);
        highest = std::max(highest, value);
        std::printf("%10.0f %8.3f\n", all[k].n, value);
    }
    std::printf("flatness: relative cost from %.3f to %.3f (largest / smallest %.3f)\n", lowest, highest,
                highest / lowest);
}

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::string bedFile = "settled-bed-N3183-tc0.0001.restart";
    std::string copiesText = "0,1,3,10,32,100,316";
    std::size_t steps = 200;
    std::size_t repeats = 3;
    BedSettings settings;
    bool interleave = false;
    std::string layoutName = "tiled";
    std::string pairLoopName = "automatic";
    std::string steppingName = "quiet";
    SettledBeds settled;
    po::options_description options("scaling-benchmark options");
    options.add_options()("help", "show this help")("bed", po::value(&bedFile)->default_value(bedFile),
                                                    "settled bed written by settled-bed-benchmark")(
        "copies", po::value(&copiesText)->default_value(copiesText),
        "comma-separated numbers of bed copies; 0 = the lowest 1000 grains of one bed")(
        "steps", po::value(&steps)->default_value(steps), "time steps per timed repeat")(
        "repeats", po::value(&repeats)->default_value(repeats), "timed repeats per size")(
        "warmup", po::value(&settings.warmup)->default_value(settings.warmup), "untimed steps before timing")(
        "settle", po::value(&settled.seconds)->default_value(settled.seconds),
        "settle each tiled bed for this many simulated seconds after the tiling, once: the settled "
        "beds are kept as restart files and read by later runs (0: time the beds as tiled)")(
        "settled-beds", po::value(&settled.folder),
        "folder of the settled beds' restart files (default: the folder of --bed)")(
        "settle-threads", po::value(&settled.threads)->default_value(settled.threads),
        "threads that settle a missing bed (the settled bed does not depend on them)")(
        "threads", po::value(&settings.threads)->default_value(settings.threads),
        "threads of the force loops")(
        "sort-interval", po::value(&settings.sortInterval)->default_value(settings.sortInterval),
        "renumber the particles by cell before timing and every this many steps (0: never)")(
        "interleave", po::bool_switch(&interleave),
        "keep all sizes in memory and run one repeat of each in turn (all share the machine's drift)")(
        "layout", po::value(&layoutName)->default_value(layoutName),
        "tiled (one bed of K copies), separate (K beds, turned by the square's symmetries) or separate-same "
        "(K identical beds)")("pair-loop", po::value(&pairLoopName)->default_value(pairLoopName),
                              "automatic (timed now and then, the faster runs), rows or branch-free")(
        "stepping", po::value(&steppingName)->default_value(steppingName),
        "quiet (each repeat's steps in one quietTimeSteps call), unpaired (the same without paired steps) or "
        "single (one timeStep call per step)")(
        "chunk", po::value(&settings.forceChunk)->default_value(settings.forceChunk),
        "particles per chunk of the force loops (a multiple of 64)")(
        "paired-skin-fraction",
        po::value(&settings.pairedSkinFraction)->default_value(settings.pairedSkinFraction),
        "the share of the skin by which the lists must hold before two steps are paired")(
        "balancer-window", po::value(&settings.balancerWindow)->default_value(settings.balancerWindow),
        ("steps between the thread balancer's updates of the shares (1 to " +
         std::to_string(ThreadRangeBalancer::maxWindow) +
         "; a quiet job on several threads lasts one window)")
            .c_str());
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
        const Layout layout = namedChoice<Layout>("--layout", layoutName,
                                                  {{"tiled", Layout::tiled},
                                                   {"separate", Layout::separate},
                                                   {"separate-same", Layout::separateSame}});
        settings.pairLoop = namedChoice<PairLoop>("--pair-loop", pairLoopName,
                                                  {{"automatic", PairLoop::automatic},
                                                   {"rows", PairLoop::rows},
                                                   {"branch-free", PairLoop::branchFree}});
        const Stepping stepping = namedChoice<Stepping>(
            "--stepping", steppingName,
            {{"quiet", Stepping::quiet}, {"unpaired", Stepping::quiet}, {"single", Stepping::single}});
        settings.pairedSteps = steppingName != "unpaired";
        if (!(settled.seconds >= 0.0) || !std::isfinite(settled.seconds)) {
            throw std::invalid_argument("--settle must be a finite number of seconds >= 0, not " +
                                        std::to_string(settled.seconds));
        }
        if (settled.seconds > 0.0 && layout != Layout::tiled) {
            throw std::invalid_argument(
                "--settle needs --layout tiled (the separate layouts are beds of one)");
        }
        if (settled.threads < 1) {
            throw std::invalid_argument("--settle-threads must be at least 1");
        }
        if (settled.folder.empty()) {
            settled.folder = std::filesystem::path(bedFile).parent_path().string();
        }
        const RestartData bed = readRestartFile(bedFile);
        // A settled size's restart state, read (or made) before its memory is measured, so that
        // the measurement counts the bed and not the file's copy of it.
        auto settledState = [&](std::size_t copies) {
            return settled.seconds > 0.0 ? std::make_unique<RestartData>(settledBed(bed, copies, settled))
                                         : std::unique_ptr<RestartData>();
        };
        // Columns seven to twelve tell how much of the bed is at rest and what the force loop
        // walks: contacts per particle (pair and wall contacts after the timed steps), the mean
        // kinetic energy per particle, the neighbour-list pairs per particle, the list rebuilds
        // during the timed steps, the pair loop of the last step (of the first bed) and the share
        // of the timed steps that were paired; the last is the heap's growth per particle.
        std::printf("%10s %14s %12s %12s %14s %10s %12s %12s %10s %9s %12s %7s %9s\n", "N", "pts/s median",
                    "min", "max", "ns/pts", "B/particle", "contacts/p", "E_kin/p [J]", "list/p", "rebuilds",
                    "pair loop", "paired", "heap B/p");
        const std::vector<std::size_t> sizes = parseCommaList(copiesText);
        if (!interleave) {
            for (std::size_t copies : sizes) {
                std::unique_ptr<RestartData> state = settledState(copies);
                const double memoryBefore = peakResidentBytes();
                const double heapBefore = heapInUseBytes();
                SizeCase size = prepareSize(bed, copies, settings, layout, state.get());
                size.heapBytesPerParticle = (heapInUseBytes() - heapBefore) / size.n;
                state.reset();
                for (std::size_t r = 0; r < repeats; ++r) {
                    timeRepeat(size, steps, stepping);
                }
                // The peak only grows; a case smaller than an earlier one shows 0 (run sizes in
                // increasing order).
                size.bytesPerParticle = std::max(0.0, peakResidentBytes() - memoryBefore) / size.n;
                printSize(size);
            }
            return 0;
        }
        std::vector<SizeCase> all;
        for (std::size_t copies : sizes) {
            std::unique_ptr<RestartData> state = settledState(copies);
            const double memoryBefore = peakResidentBytes();
            const double heapBefore = heapInUseBytes();
            all.push_back(prepareSize(bed, copies, settings, layout, state.get()));
            all.back().heapBytesPerParticle = (heapInUseBytes() - heapBefore) / all.back().n;
            all.back().bytesPerParticle = std::max(0.0, peakResidentBytes() - memoryBefore) / all.back().n;
        }
        for (std::size_t r = 0; r < repeats; ++r) {
            for (SizeCase& size : all) {
                timeRepeat(size, steps, stepping);
            }
        }
        for (const SizeCase& size : all) {
            printSize(size);
        }
        if (settings.threads > 1) {
            std::printf("worker moved off member 0's core (per size, over its beds):");
            for (const SizeCase& size : all) {
                std::uint64_t moves = 0;
                for (const auto& tiled : size.beds) {
                    moves += tiled->interactions().threadMovesOffCallersCore();
                }
                std::printf(" %llu", static_cast<unsigned long long>(moves));
            }
            std::printf("\n");
        }
        printFlatness(all, repeats);
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    return 0;
}
