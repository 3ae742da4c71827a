/// \file SettledBedBenchmark.cpp
/// Times the force-and-integration loop on the paper's settled bed: N = 3183 spheres of
/// d = 5 mm +-5 % (rho = 2500) in a 0.025 x 0.025 m box with frictional walls, tc = 1e-4 s,
/// dt = tc/50, e = 0.8, mu = mu_w = 0.5, no output. The bed is poured and settled first (not
/// timed), then several repeats of a fixed number of steps are timed; the figure of merit is
/// particle-timesteps per second = N x steps / wall-clock seconds, and the last line is
/// `particle-timesteps/s: <median>`.
///
/// `--compare base,frictionless,vtk100,cg100` times several variants of the same bed in one
/// process, alternating one repeat of each in turn, so that they share the machine's noise (each
/// variant has its own copy of the bed). A variant is `base` (the bed as above), `frictionless`
/// (mu = mu_w = 0: the frictionless contact kernels, no rotation), `vtk<N>` (a VTK frame every N
/// steps into --scratch), `cg<N>` (a coarse-grained vertical stress profile every N steps) or
/// `threads<N>` (the bed on N threads, whatever --threads says) or `skin<F>` (a Verlet skin of F
/// times the largest diameter instead of 0.1; `--compare skin0.1,skin0.05` with `--wall-velocity`
/// measures the trade of list length against rebuilds) or `chunk<N>` (the force loops in
/// chunks of N particles, a multiple of 64, instead of 2048) or `rows` / `branchfree` (that pair
/// loop instead of the automatic choice, PairLoopChooser.h) or `quiet` (each repeat's steps in
/// one DPMBase::quietTimeSteps call: the next step's drift in this step's force loop, on one thread
/// or two also two steps per pass where they can (paired steps), on several threads the steps of
/// a balancer window in one thread-team job; the other variants call timeStep() once per step) or
/// `unpaired` (with `quiet`: paired steps off) or `share<F>` (two threads with member 0's share of
/// the particles fixed at F instead of the balancer's) or `window<N>` (the thread balancer's shares
/// updated every N steps, ThreadRangeBalancer::setWindow; a quiet job lasts one window) or
/// `separate` (two copies of the bed at once, each on one thread of its own, the two pinned to the
/// process's first two cores; the rate counts both copies' particle-timesteps: what two cores give
/// with no split and no synchronisation, against which `threads2` is read). Parts joined by '+'
/// apply together (`--compare threads1+quiet,threads2+quiet,separate+quiet`). Besides each variant's median,
/// it prints the median of the per-round ratios to the first variant: a round's repeats run within seconds of
/// each other, so that ratio is the one the machine's changes of speed disturb least
/// (`--compare threads1,threads2` measures what a second thread gives).
/// `--micro` times two parts of a step in isolation on the bed: the rotational half of the kicks,
/// and the per-wall force and torque sums in the wall-contact loop.

#include "CG/CoarseGraining.h"
#include "DPMBase.h"
#include "IO/RestartFile.h"
#include "IO/VtkWriter.h"
#include "Integration/VelocityVerlet.h"
#include "Interactions/ContactKernels.h"
#include "Particles/RandomInsertion.h"

#include "BenchmarkCores.h"
#include "BenchmarkOptions.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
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
    double wallVelocity = 0.0;         ///< > 0: the x = W wall moves out at this speed while timing
    std::string lammpsData;            ///< write the settled bed as a LAMMPS data file and stop
    std::uint64_t sortInterval = 1000; ///< renumber the particles by cell every this many steps
    std::string compare = "base";      ///< comma-separated variants, timed alternately
    std::string scratch = "settled-bed-benchmark-scratch"; ///< folder for VTK frames
    bool micro = false;                                    ///< time the kick and wall-sum parts
    bool equalShares = false;                              ///< threads get equal ranges, no balancing
    double frictionlessSettle = 0.5; ///< [s] the frictionless variant settles (once, then cached)
};

/// One way of running the bed: which features are on.
struct Variant {
    std::string name;
    bool friction = true;
    std::uint64_t vtkEvery = 0;              ///< steps between VTK frames; 0 = none
    std::uint64_t cgEvery = 0;               ///< steps between CG profiles; 0 = none
    unsigned threads = 0;                    ///< threads of the force loops; 0 = --threads
    double skinFraction = 0.0;               ///< Verlet skin / largest diameter; 0 = the default
    std::uint32_t forceChunk = 0;            ///< particles per chunk of the force loops; 0 = the default
    PairLoop pairLoop = PairLoop::automatic; ///< the pair loop (PairLoopChooser.h)
    bool quiet = false;                      ///< a repeat's steps in one quietTimeSteps call
    bool pairedSteps = true;                 ///< quiet steps may pair (InteractionHandler::setPairedSteps)
    double firstShare = 0.0; ///< member 0's fixed share of the particles on two threads; 0 = the balancer's
    unsigned balancerWindow = 0; ///< steps between the thread balancer's updates; 0 = the default
    bool separate = false;       ///< two one-thread copies at once, one per core
};

const char* pairLoopName(PairLoop loop) {
    switch (loop) {
    case PairLoop::rows:
        return "rows";
    case PairLoop::branchFree:
        return "branch-free";
    case PairLoop::automatic:
        break;
    }
    return "automatic";
}

// Applies one part of a variant's name (see the file comment) to `variant`.
void applyVariantPart(Variant& variant, const std::string& name) {
    // The number after a variant's prefix, within [low, high]; a clear error otherwise.
    auto numberAfter = [&](std::size_t prefix, double low, double high, const char* what) {
        const std::string text = name.substr(prefix);
        std::size_t used = 0;
        double value = 0.0;
        try {
            value = std::stod(text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (text.empty() || used != text.size() || !(value >= low && value <= high)) {
            std::ostringstream message;
            message << "variant '" << name << "': " << what << " must be a number in [" << low << ", " << high
                    << "]";
            throw std::invalid_argument(message.str());
        }
        return value;
    };
    auto whole = [&](std::size_t prefix, double high, const char* what) {
        const double value = numberAfter(prefix, 1.0, high, what);
        if (value != std::floor(value)) {
            throw std::invalid_argument("variant '" + name + "': " + what + " must be a whole number");
        }
        return static_cast<std::uint64_t>(value);
    };
    if (name == "base") {
    } else if (name == "frictionless") {
        variant.friction = false;
    } else if (name.rfind("vtk", 0) == 0) {
        variant.vtkEvery = whole(3, 1e12, "the interval in steps");
    } else if (name.rfind("cg", 0) == 0) {
        variant.cgEvery = whole(2, 1e12, "the interval in steps");
    } else if (name.rfind("threads", 0) == 0) {
        variant.threads = static_cast<unsigned>(whole(7, 256, "the thread count"));
    } else if (name.rfind("skin", 0) == 0) {
        variant.skinFraction = numberAfter(4, 1e-6, 1.0, "the skin fraction");
    } else if (name == "rows") {
        variant.pairLoop = PairLoop::rows;
    } else if (name == "branchfree") {
        variant.pairLoop = PairLoop::branchFree;
    } else if (name == "quiet") {
        variant.quiet = true;
    } else if (name == "unpaired") {
        variant.pairedSteps = false;
    } else if (name.rfind("share", 0) == 0) {
        variant.firstShare = numberAfter(5, 0.05, 0.95, "member 0's share");
    } else if (name.rfind("window", 0) == 0) {
        variant.balancerWindow =
            static_cast<unsigned>(whole(6, ThreadRangeBalancer::maxWindow, "the balancer window in steps"));
    } else if (name == "separate") {
        variant.separate = true;
    } else if (name.rfind("chunk", 0) == 0) {
        variant.forceChunk = static_cast<std::uint32_t>(whole(5, 1 << 30, "the chunk in particles"));
        if (variant.forceChunk % wallSumBlock != 0) {
            throw std::invalid_argument("variant '" + name + "': the chunk must be a multiple of " +
                                        std::to_string(wallSumBlock) + " particles");
        }
    } else {
        throw std::invalid_argument("unknown variant '" + name +
                                    "' (base, frictionless, vtk<N>, cg<N>, threads<N>, skin<F>, chunk<N>, "
                                    "rows, branchfree, quiet, unpaired, share<F>, window<N>, separate)");
    }
}

// A variant from its name: parts joined by '+' (threads2+quiet) apply together.
Variant parseVariant(const std::string& name) {
    Variant variant;
    variant.name = name;
    std::size_t start = 0;
    for (std::size_t plus = name.find('+'); start <= name.size(); plus = name.find('+', start)) {
        const std::size_t end = plus == std::string::npos ? name.size() : plus;
        applyVariantPart(variant, name.substr(start, end - start));
        start = end + 1;
    }
    return variant;
}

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
    explicit PaperBed(const BenchmarkSettings& settings, bool friction = true)
        : settings_(settings), friction_(friction) {}

    void setupInitialConditions() override {
        setName("settled-bed-benchmark");
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = settings_.contactTime;
        law.restitution = 0.8;
        law.slidingFriction = friction_ ? 0.5 : 0.0;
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
    bool friction_;
};

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// A repeat's steps with nothing between them: in one quietTimeSteps call, or one timeStep() each.
void stepWithoutOutput(PaperBed& bed, std::size_t steps, bool quiet) {
    if (quiet) {
        bed.quietTimeSteps(steps);
        return;
    }
    for (std::size_t s = 0; s < steps; ++s) {
        bed.timeStep();
    }
}

/// Times the rotational half of the kicks, and the per-wall force and torque sums of the wall
/// loop, each alone, alternating the variant with and without them; prints each part's cost per
/// step and as a fraction of a step (from `rate`, the bed's particle-timesteps/s).
void timeStepParts(PaperBed& bed, const BenchmarkSettings& settings, double rate) {
    const double stepSeconds = static_cast<double>(bed.particles().size()) / rate;
    const double half = 0.5 * bed.timeStepSize();
    ParticleHandler particles = bed.particles();
    auto seconds = [](auto&& work) {
        const auto start = std::chrono::steady_clock::now();
        work();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    auto report = [&](const char* what, std::vector<double> with, std::vector<double> without) {
        const double perStep = (median(with) - median(without)) / static_cast<double>(settings.steps);
        std::printf("micro: %s: %.3g us per step with, %.3g us without: %.3g us per step = %.2f %% of a "
                    "step\n",
                    what, 1e6 * median(with) / static_cast<double>(settings.steps),
                    1e6 * median(without) / static_cast<double>(settings.steps), 1e6 * perStep,
                    100.0 * perStep / stepSeconds);
    };

    // Two kicks per step, with and without the angular velocities.
    std::vector<double> rotating, fixed;
    for (std::size_t r = 0; r < settings.repeats; ++r) {
        rotating.push_back(seconds([&] {
            for (std::size_t s = 0; s < 2 * settings.steps; ++s) {
                kickParticleRange(particles, s % 2 == 0 ? half : -half, true, 0, particles.size());
            }
        }));
        fixed.push_back(seconds([&] {
            for (std::size_t s = 0; s < 2 * settings.steps; ++s) {
                kickParticleRange(particles, s % 2 == 0 ? half : -half, false, 0, particles.size());
            }
        }));
    }
    report("rotational kicks", rotating, fixed);

    // The wall loop as InteractionHandler runs it, on candidate lists built the same way (within
    // r + skin of the wall), with springs copied so that every pass sees the same state.
    const double skin = bed.interactions().skin();
    std::vector<std::vector<std::uint32_t>> candidates(bed.walls().size());
    std::vector<std::vector<Vec3>> springs(bed.walls().size());
    for (std::size_t w = 0; w < bed.walls().size(); ++w) {
        for (std::uint32_t i = 0; i < particles.size(); ++i) {
            if (bed.walls()[w].distance(particles.position[i]) < particles.radius[i] + skin) {
                candidates[w].push_back(i);
                springs[w].push_back(bed.interactions().wallSpring(w, i));
            }
        }
    }
    auto wallLoop = [&]<bool Forces, bool Torques>() {
        for (std::size_t s = 0; s < settings.steps; ++s) {
            for (std::size_t w = 0; w < bed.walls().size(); ++w) {
                const InfiniteWall& wall = bed.walls()[w];
                Vec3 wallForce = Vec3::Zero();
                Vec3 wallTorque = Vec3::Zero();
                for (std::size_t k = 0; k < candidates[w].size(); ++k) {
                    const std::uint32_t i = candidates[w][k];
                    Vec3 spring = springs[w][k];
                    const ContactForce contact =
                        wallContactForce<true>(particles, i, wall, spring, bed.species(), bed.timeStepSize());
                    if (!contact.touching) {
                        continue;
                    }
                    particles.force[i] += contact.force;
                    particles.torque[i] += contact.torqueOnFirst;
                    if constexpr (Forces) {
                        wallForce -= contact.force;
                    }
                    if constexpr (Torques) {
                        const Vec3 contactPoint = particles.position[i] - contact.armOfFirst * contact.normal;
                        wallTorque -= (contactPoint - wall.origin()).cross(contact.force);
                    }
                }
                particles.force[0] += 1e-300 * (wallForce + wallTorque); // keep the sums alive
            }
        }
    };
    std::vector<double> summed, forcesOnly, unsummed;
    for (std::size_t r = 0; r < settings.repeats; ++r) {
        summed.push_back(seconds([&] { wallLoop.template operator()<true, true>(); }));
        forcesOnly.push_back(seconds([&] { wallLoop.template operator()<true, false>(); }));
        unsummed.push_back(seconds([&] { wallLoop.template operator()<false, false>(); }));
    }
    report("per-wall force and torque sums in the wall loop", summed, unsummed);
    report("per-wall force sums alone", forcesOnly, unsummed);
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
        "threads of the force loops")(
        "wall-velocity", po::value(&settings.wallVelocity)->default_value(0.0),
        "if > 0, the x = W wall moves outward at this speed [m/s] during the timed steps")(
        "sort-interval", po::value(&settings.sortInterval)->default_value(settings.sortInterval),
        "renumber the particles by linked cell every this many steps (0 = never; also once before timing "
        "and before --export-lammps; the drivers' default parallel.sort_interval is 1000 too)")(
        "export-lammps", po::value(&settings.lammpsData),
        "write the settled bed as a LAMMPS data file and exit")(
        "compare", po::value(&settings.compare)->default_value(settings.compare),
        "variants to time alternately, comma-separated: base, frictionless, vtk<N>, cg<N> (N = steps), "
        "threads<N> (N threads), skin<F> (Verlet skin F x the largest diameter), chunk<N> (force "
        "loops in chunks of N particles, a multiple of 64), rows / branchfree (that pair loop, not the "
        "automatic choice), quiet (a repeat's steps in one quietTimeSteps call), unpaired (quiet steps "
        "without paired steps), share<F> (two threads, member 0's share fixed at F), window<N> (the thread "
        "balancer's shares updated every N steps), separate (two copies at once, one thread and one core "
        "each; the rate counts both)")("scratch",
                                       po::value(&settings.scratch)->default_value(settings.scratch),
                                       "folder for the vtk<N> variants' frames")(
        "equal-shares", po::bool_switch(&settings.equalShares),
        "give the threads equal particle ranges instead of balancing them by measured speed")(
        "micro", po::bool_switch(&settings.micro),
        "also time the rotational kicks and the per-wall sums alone")(
        "frictionless-settle",
        po::value(&settings.frictionlessSettle)->default_value(settings.frictionlessSettle),
        "simulated time [s] the frictionless variant settles anew before its first timing (without friction "
        "the bed is not at rest); the result is cached as <bed>-frictionless.restart");
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
    } catch (const po::error& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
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
        if (settings.sortInterval > 0) {
            bed.interactions().sortParticlesByCell(bed.particles()); // LAMMPS gets the same order
        }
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
    std::vector<Variant> variants;
    const std::vector<int> separateCores = allowedCores(2); // where a `separate` variant's copies run
    try {
        std::stringstream list(settings.compare);
        for (std::string name; std::getline(list, name, ',');) {
            variants.push_back(parseVariant(name));
            const Variant& variant = variants.back();
            if (variant.firstShare > 0.0 && (variant.threads > 0 ? variant.threads : settings.threads) != 2) {
                throw std::invalid_argument("variant '" + name + "': share<F> needs two threads");
            }
            if (variant.separate && (variant.threads > 0 || variant.firstShare > 0.0 ||
                                     variant.vtkEvery > 0 || variant.cgEvery > 0)) {
                throw std::invalid_argument("variant '" + name +
                                            "': separate runs one thread per copy, with no output "
                                            "(no threads<N>, share<F>, vtk<N> or cg<N>)");
            }
            if (variant.separate && separateCores.size() < 2) {
                throw std::invalid_argument("variant '" + name + "': separate needs two cores");
            }
        }
    } catch (const std::exception& error) {
        std::cerr << "error: --compare: " << error.what() << "\n";
        return 2;
    }
    if (variants.empty()) {
        std::cerr << "error: --compare names no variant\n";
        return 2;
    }

    // Each variant runs its own copy of the bed, with its own output.
    struct Run {
        Variant variant;
        std::unique_ptr<PaperBed> bed;
        std::unique_ptr<PaperBed> twin; ///< the second copy of a `separate` variant
        std::optional<VtkTimeSeries> vtk;
        std::optional<CoarseGraining> cg;
        std::vector<double> rates;
        std::size_t rebuilds = 0;
        std::size_t outputs = 0;
    };
    std::vector<Run> runs;
    const RestartData restart = readRestartFile(settings.bedFile);
    // A copy of the bed as the variant runs it, at rest where the restart file left it.
    const auto prepareBed = [&](const Variant& variant) {
        auto prepared = std::make_unique<PaperBed>(settings, variant.friction);
        PaperBed& copy = *prepared;
        const unsigned threads = variant.separate      ? 1
                                 : variant.threads > 0 ? variant.threads
                                                       : settings.threads;
        copy.interactions().setThreadCount(threads);
        if (settings.equalShares) {
            copy.interactions().fixThreadShares(std::vector<double>(threads, 1.0 / threads));
        }
        if (variant.firstShare > 0.0) {
            copy.interactions().fixThreadShares({variant.firstShare, 1.0 - variant.firstShare});
        }
        if (variant.balancerWindow > 0) {
            copy.interactions().setBalancerWindow(variant.balancerWindow);
        }
        copy.setupInitialConditions();
        if (variant.skinFraction > 0.0) {
            copy.interactions().setSkinFraction(variant.skinFraction); // before the lists are built
        }
        if (variant.forceChunk > 0) {
            copy.interactions().setForceChunk(variant.forceChunk);
        }
        copy.interactions().setPairLoop(variant.pairLoop);
        copy.interactions().setPairedSteps(variant.pairedSteps);
        applyRestart(restart, copy);
        if (settings.sortInterval > 0) {
            copy.setSortInterval(settings.sortInterval);
            copy.interactions().sortParticlesByCell(copy.particles());
            copy.refreshForces();
        }
        if (!variant.friction) {
            // Without friction the bed is not at rest: it settles anew (once; the result is cached
            // next to the bed file) so that it is timed as a settled frictionless bed.
            std::string cached = settings.bedFile;
            cached.insert(cached.rfind(".restart") == std::string::npos ? cached.size()
                                                                        : cached.rfind(".restart"),
                          "-frictionless");
            if (std::filesystem::exists(cached)) {
                copy.setupInitialConditions();
                applyRestart(readRestartFile(cached), copy);
            } else {
                const auto steps =
                    static_cast<std::uint64_t>(settings.frictionlessSettle / copy.timeStepSize());
                for (std::uint64_t s = 0; s < steps; ++s) {
                    copy.timeStep();
                }
                writeRestartFile(cached, copy, "");
            }
            const auto settled = copy.contactStatistics();
            std::printf(
                "frictionless bed (%s): kinetic energy %.3g J, contacts %zu + %zu wall, F_base/Mg = %.4f\n",
                cached.c_str(), copy.particles().kineticEnergy(), settled.particleContacts,
                settled.wallContacts, -copy.walls()[0].force().z() / weight);
        }
        if (settings.wallVelocity > 0.0) {
            copy.walls()[2].setConstantVelocity(Vec3(settings.wallVelocity, 0, 0), copy.time());
        }
        return prepared;
    };
    for (const Variant& variant : variants) {
        Run run;
        run.variant = variant;
        run.bed = prepareBed(variant);
        if (variant.separate) {
            run.twin = prepareBed(variant);
        }
        const AxisAlignedBox box{Vec3(0, 0, 0), Vec3(settings.width, settings.width, 0.1)};
        if (variant.vtkEvery > 0) {
            const std::filesystem::path folder = std::filesystem::path(settings.scratch) / variant.name;
            std::filesystem::create_directories(folder);
            run.vtk.emplace(folder, "bed", true);
        }
        if (variant.cgEvery > 0) {
            run.cg.emplace(CGGrid(CGCoordinates::Z, box, {1, 1, 100}), GaussianFunction(2.5e-3));
        }
        runs.push_back(std::move(run));
    }
    if (settings.wallVelocity > 0.0) {
        std::printf("moving wall: x = W moves out at %.3g m/s while timing\n", settings.wallVelocity);
    }

    // Alternate: repeat r of every variant, then repeat r + 1 of every variant.
    const AxisAlignedBox clipBox{Vec3(0, 0, 0), Vec3(settings.width, settings.width, 0.1)};
    double checksum = 0.0; // keeps the CG results alive
    for (std::size_t r = 0; r < settings.repeats; ++r) {
        for (Run& run : runs) {
            PaperBed& sim = *run.bed;
            const std::size_t rebuildsBefore = sim.interactions().rebuildCount();
            // Each variant has its own thread team: the others rest while this one runs
            // (InteractionHandler::restThreads), and this one is woken before its timing.
            sim.interactions().wakeThreads();
            const auto start = std::chrono::steady_clock::now();
            if (run.variant.separate) {
                // Both copies at once, each stepped by a thread of its own on a core of its own.
                // A copy's failure (a blow-up) is rethrown here, after both threads have ended.
                std::vector<std::thread> steppers;
                std::vector<std::exception_ptr> failures(2);
                for (std::size_t copy = 0; copy < 2; ++copy) {
                    PaperBed& copyBed = copy == 0 ? sim : *run.twin;
                    steppers.emplace_back(
                        [&copyBed, &run, &settings, &failure = failures[copy], core = separateCores[copy]]() {
                            try {
                                pinCallingThreadTo(core);
                                stepWithoutOutput(copyBed, settings.steps, run.variant.quiet);
                            } catch (...) {
                                failure = std::current_exception();
                            }
                        });
                }
                for (std::thread& stepper : steppers) {
                    stepper.join();
                }
                for (const std::exception_ptr& failure : failures) {
                    if (failure) {
                        std::rethrow_exception(failure);
                    }
                }
            } else if (run.variant.quiet) {
                stepWithoutOutput(sim, settings.steps,
                                  true); // a variant of its own: no output between the steps
            } else {
                for (std::size_t s = 0; s < settings.steps; ++s) {
                    sim.timeStep();
                    if (run.vtk && sim.step() % run.variant.vtkEvery == 0) {
                        run.vtk->writeFrame(sim.time(), sim.particles(), sim.walls(), clipBox);
                        ++run.outputs;
                    }
                    if (run.cg && sim.step() % run.variant.cgEvery == 0) {
                        checksum += run.cg->evaluate(sim)[50].stress()(2, 2);
                        ++run.outputs;
                    }
                }
            }
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            sim.interactions().restThreads();
            const std::size_t copies = run.twin ? 2 : 1;
            run.rates.push_back(static_cast<double>(copies * settings.steps * sim.particles().size()) /
                                seconds);
            run.rebuilds += sim.interactions().rebuildCount() - rebuildsBefore;
            std::printf("repeat %zu %s: %.4g particle-timesteps/s\n", r + 1, run.variant.name.c_str(),
                        run.rates.back());
        }
    }
    const double reference = median(runs.front().rates);
    for (const Run& run : runs) {
        const auto [lowest, highest] = std::minmax_element(run.rates.begin(), run.rates.end());
        const auto runStats = run.bed->contactStatistics();
        std::vector<double> roundRatios;
        for (std::size_t r = 0; r < run.rates.size(); ++r) {
            roundRatios.push_back(run.rates[r] / runs.front().rates[r]);
        }
        const auto [lowestRatio, highestRatio] = std::minmax_element(roundRatios.begin(), roundRatios.end());
        std::printf("%s: median %.4g (%.3f of %s; per round %.3f, %.3f-%.3f), spread %.4g-%.4g, %zu outputs, "
                    "%zu list rebuilds in %zu steps, contacts %zu + %zu wall (neighbour-list pairs %zu), "
                    "pair loop at "
                    "the end: %s\n",
                    run.variant.name.c_str(), median(run.rates), median(run.rates) / reference,
                    runs.front().variant.name.c_str(), median(roundRatios), *lowestRatio, *highestRatio,
                    *lowest, *highest, run.outputs, run.rebuilds, settings.repeats * settings.steps,
                    runStats.particleContacts, runStats.wallContacts,
                    run.bed->interactions().pairList().size(),
                    pairLoopName(run.bed->interactions().pairLoopInUse()));
        if (run.bed->interactions().threadCount() > 1) {
            std::printf("%s: the threads' shares of the particles at the end:", run.variant.name.c_str());
            for (double share : run.bed->interactions().threadShares()) {
                std::printf(" %.3f", share);
            }
            std::printf("; worker moved off member 0's core %llu times\n",
                        static_cast<unsigned long long>(run.bed->interactions().threadMovesOffCallersCore()));
        }
    }
    if (checksum == 12345.0) {
        std::printf("(checksum)\n");
    }
    if (settings.micro) {
        timeStepParts(*runs.front().bed, settings, reference);
    }
    std::printf("particle-timesteps/s: %.4g\n", reference);
    return 0;
}
