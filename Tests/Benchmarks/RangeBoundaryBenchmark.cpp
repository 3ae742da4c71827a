/// \file RangeBoundaryBenchmark.cpp
/// What a core pays at the start of its particle range when the core below it walks its own range
/// up to the shared boundary, with no data shared at all: two threads, pinned to the process's
/// first two allowed cores, take turns of one pass each over the two halves of a set of particle
/// arrays (a kick: four Vec3 fields each added to from another four, which are then changed, as
/// the kick and the move of a two-thread step do), meeting after every pass. Each thread's pass is
/// timed in three parts: its range's first `--edge` particles, the middle, its last `--edge`; the
/// median of each over the passes is printed per particle, and the upper range's extra: its first
/// part against what its middle costs per particle.
///
/// The layouts: `adjacent` (the kernel's: the upper range starts where the lower ends, in the same
/// arrays, both walked upwards), `gap` (the upper range `--gap` particles further on in memory),
/// `away` (adjacent, the lower range walked downwards, so that both walks leave the boundary),
/// `separate` (each thread its own arrays), `tail` (adjacent, the lower range's last `--tail`
/// particles walked downwards after the rest upwards, in chunks of `--tail-chunk` each walked
/// upwards if more than one) and `rotated` (adjacent, the upper range walking its first part last).
///
/// On the AMD EPYC machine of the nineteenth session, with its cores far apart (a cache line's
/// round trip 625-647 ns), the upper range's first 448 particles cost 7.6 ns each in `adjacent`
/// against 4.2 in its middle (1.5 us more per pass, 1.2 with `--offset 0`; most of it in the
/// first 64), and what its middle costs in `gap` (64 particles, 1.5 KB per array, are enough;
/// 768 bytes left a third of it), `away` (where the lower range's downward walk costs it some
/// 20 % more) and `separate`: the lower core fetches lines past the end of its walk (its hardware
/// prefetchers), and the upper one must take them back across the machine.
/// Documentation/PerformanceLog.md, nineteenth session. In the twentieth, cores far (579 ns):
/// adjacent 1.54-1.56 us per pass; `rotated` 1.42-1.46 (the upper core pays for the lines'
/// crossing whenever it walks them); `tail` (64) 0.04-0.07, but the lower range's last part then
/// costs 7.1 ns per particle against 3.6 (its downward walk, at 25 ns per particle, pays the
/// same lines back), with 448 particles 28 ns per particle. The downward walks' speed depends on
/// the compiled loop: kickParticles is kept out of line so that every layout walks the same code.
///
///     range-boundary-benchmark [--particles 3200] [--edge 448] [--gap 64] [--offset 832]
///                              [--tail 64] [--tail-chunk 1] [--passes 20000]
///                              [--layouts adjacent,gap,away,separate,tail,rotated]

#include "BenchmarkCores.h"
#include "BenchmarkOptions.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

enum class Layout { adjacent, gap, away, separate, tail, rotated };

/// Vec3 fields per particle: the even ones are added to, each from the odd one after it.
constexpr int fields = 8;
/// Bytes per page (the arrays' alignment).
constexpr std::size_t pageBytes = 4096;

/// Three doubles, a particle's entry in a field.
struct Triple {
    double x;
    double y;
    double z;
};

/// A set of `fields` arrays of one Triple per particle, each on pages of its own.
class FieldArrays {
public:
    /// Field f starts `f * offset` bytes (a multiple of 64, wrapping at a page) into its pages.
    FieldArrays(std::size_t particles, std::size_t offset) {
        const std::size_t bytes = ((particles * sizeof(Triple) + 2 * pageBytes) / pageBytes) * pageBytes;
        for (int f = 0; f < fields; ++f) {
            fields_[f].reset(static_cast<char*>(std::aligned_alloc(pageBytes, bytes)));
            if (!fields_[f]) {
                throw std::bad_alloc();
            }
            start_[f] = reinterpret_cast<Triple*>(fields_[f].get() +
                                                  (static_cast<std::size_t>(f) * offset) % pageBytes);
            std::fill(start_[f], start_[f] + particles, Triple{1.0, 1.0, 1.0});
        }
    }
    Triple* field(int f) const { return start_[f]; }

private:
    struct Free {
        void operator()(char* p) const { std::free(p); }
    };
    std::unique_ptr<char, Free> fields_[fields];
    Triple* start_[fields] = {};
};

/// The kick of particle i: each even field gains a small multiple of the odd one after it, which
/// is then overwritten (as a move sets the force to m g once it has used it).
inline void kickParticle(Triple* const* field, std::size_t i) {
    for (int f = 0; f < fields; f += 2) {
        Triple& vector = field[f][i];
        Triple& rate = field[f + 1][i];
        vector.x += 1e-9 * rate.x;
        vector.y += 1e-9 * rate.y;
        vector.z += 1e-9 * rate.z;
        rate.x = 0.5 * rate.x + 1.0;
    }
}

/// The particles [begin, end), upwards or downwards (out of line: see the file comment).
[[gnu::noinline]] void kickParticles(Triple* const* field, std::size_t begin, std::size_t end,
                                     bool downwards) {
    if (downwards) {
        for (std::size_t i = end; i-- > begin;) {
            kickParticle(field, i);
        }
    } else {
        for (std::size_t i = begin; i < end; ++i) {
            kickParticle(field, i);
        }
    }
}

/// One thread's medians [ns per particle] of its range's first part, middle and last part.
struct PartCosts {
    double first = 0.0;
    double middle = 0.0;
    double last = 0.0;
};

/// How many passes a thread has finished, on a cache line of its own.
struct alignas(64) PassCount {
    std::atomic<int> value{0};
};

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

/// A stretch of one thread's pass: the particles [begin, end) of its range's part `part` (0 the
/// first `--edge`, 1 the middle, 2 the last), walked upwards or downwards.
struct Stretch {
    int part;
    std::size_t begin;
    std::size_t end;
    bool downwards;
};

/// How the tail layout walks the lower range's end: `tail` particles walked downwards, in chunks
/// of `chunk` (each walked upwards unless a chunk is one particle).
struct TailWalk {
    std::size_t tail;
    std::size_t chunk;
};

/// One thread's pass over its range, whose parts meet at `cut`, as stretches in walking order.
std::vector<Stretch> passStretches(Layout layout, int thread, const std::size_t (&cut)[4],
                                   TailWalk tailWalk) {
    std::vector<Stretch> stretches;
    if (thread == 0 && layout == Layout::away) {
        for (int part = 2; part >= 0; --part) {
            stretches.push_back({part, cut[part], cut[part + 1], true});
        }
    } else if (thread == 1 && layout == Layout::rotated) {
        for (int part : {1, 2, 0}) {
            stretches.push_back({part, cut[part], cut[part + 1], false});
        }
    } else if (thread == 0 && layout == Layout::tail) {
        stretches.push_back({0, cut[0], cut[1], false});
        stretches.push_back({1, cut[1], cut[2], false});
        stretches.push_back({2, cut[2], cut[3] - tailWalk.tail, false});
        for (std::size_t chunkEnd = cut[3]; chunkEnd > cut[3] - tailWalk.tail; chunkEnd -= tailWalk.chunk) {
            stretches.push_back({2, chunkEnd - tailWalk.chunk, chunkEnd, tailWalk.chunk == 1});
        }
    } else {
        for (int part = 0; part < 3; ++part) {
            stretches.push_back({part, cut[part], cut[part + 1], false});
        }
    }
    return stretches;
}

/// Both threads' part costs for one layout.
std::vector<PartCosts> timeLayout(Layout layout, std::size_t particles, std::size_t edge, std::size_t gap,
                                  std::size_t offset, TailWalk tailWalk, int passes,
                                  const std::vector<int>& cores) {
    const std::size_t half = particles / 2;
    const std::size_t upperStart = layout == Layout::gap ? half + gap : half;
    const FieldArrays shared(upperStart + half, offset);
    const FieldArrays ownOfUpper(layout == Layout::separate ? upperStart + half : 1, offset);
    PassCount done[2];
    std::vector<PartCosts> costs(2);
    auto run = [&](int thread) {
        pinCallingThreadTo(cores[static_cast<std::size_t>(thread)]);
        const FieldArrays& arrays = thread == 1 && layout == Layout::separate ? ownOfUpper : shared;
        Triple* field[fields];
        for (int f = 0; f < fields; ++f) {
            field[f] = arrays.field(f);
        }
        const std::size_t begin = thread == 0 ? 0 : upperStart;
        const std::size_t end = begin + half;
        const std::size_t cut[4] = {begin, begin + edge, end - edge, end};
        const std::vector<Stretch> stretches = passStretches(layout, thread, cut, tailWalk);
        std::vector<double> seconds[3];
        for (auto& part : seconds) {
            part.reserve(static_cast<std::size_t>(passes));
        }
        for (int pass = 0; pass < passes; ++pass) {
            double partSeconds[3] = {0.0, 0.0, 0.0};
            for (const Stretch& stretch : stretches) {
                const auto start = std::chrono::steady_clock::now();
                kickParticles(field, stretch.begin, stretch.end, stretch.downwards);
                partSeconds[stretch.part] +=
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            }
            for (int part = 0; part < 3; ++part) {
                seconds[part].push_back(partSeconds[part]);
            }
            done[thread].value.store(pass + 1, std::memory_order_release);
            while (done[1 - thread].value.load(std::memory_order_acquire) < pass + 1) {
            }
        }
        PartCosts& mine = costs[static_cast<std::size_t>(thread)];
        mine.first = 1e9 * median(seconds[0]) / static_cast<double>(edge);
        mine.middle = 1e9 * median(seconds[1]) / static_cast<double>(half - 2 * edge);
        mine.last = 1e9 * median(seconds[2]) / static_cast<double>(edge);
    };
    std::thread upper(run, 1);
    run(0);
    upper.join();
    return costs;
}

} // namespace

int main(int argc, char** argv) {
    namespace po = boost::program_options;
    std::size_t particles = 3200;
    std::size_t edge = 448;
    std::size_t gap = 64;
    std::size_t offset = 832;
    std::size_t tail = 64;
    std::size_t tailChunk = 1;
    int passes = 20000;
    std::string layoutsText = "adjacent,gap,away,separate";
    po::options_description options("range-boundary-benchmark options");
    options.add_options()("help", "print the options")(
        "particles", po::value(&particles)->default_value(particles), "particles in both ranges")(
        "edge", po::value(&edge)->default_value(edge), "particles in a range's first and last timed parts")(
        "gap", po::value(&gap)->default_value(gap), "particles between the ranges in the gap layout")(
        "offset", po::value(&offset)->default_value(offset),
        "bytes (a multiple of 64) by which each field starts further into its page than the one before")(
        "tail", po::value(&tail)->default_value(tail),
        "particles at the lower range's end walked downwards in the tail layout")(
        "tail-chunk", po::value(&tailChunk)->default_value(tailChunk),
        "the tail is walked downwards in chunks of this many particles, each walked upwards")(
        "passes", po::value(&passes)->default_value(passes),
        "passes per layout")("layouts", po::value(&layoutsText)->default_value(layoutsText),
                             "comma-separated: adjacent, gap, away, separate, tail, rotated");
    std::vector<Layout> layouts;
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
        if (passes < 1 || edge < 1 || particles < 6 * edge) {
            throw std::invalid_argument(
                "--passes and --edge must be at least 1, and --particles at least 6 x --edge");
        }
        if (tail > edge || tailChunk < 1 || tail % tailChunk != 0) {
            throw std::invalid_argument(
                "--tail must be at most --edge and a multiple of --tail-chunk (at least 1)");
        }
        std::stringstream names(layoutsText);
        for (std::string name; std::getline(names, name, ',');) {
            layouts.push_back(namedChoice<Layout>("--layouts", name,
                                                  {{"adjacent", Layout::adjacent},
                                                   {"gap", Layout::gap},
                                                   {"away", Layout::away},
                                                   {"separate", Layout::separate},
                                                   {"tail", Layout::tail},
                                                   {"rotated", Layout::rotated}}));
        }
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    const std::vector<int> cores = allowedCores(2);
    if (cores.size() < 2) {
        std::cerr << "error: range-boundary-benchmark needs two allowed cores, the process has "
                  << cores.size() << "\n";
        return 2;
    }
    std::printf("two ranges of %zu particles on cores %d and %d, %d passes; ns per particle (median over the "
                "passes)\n",
                particles / 2, cores[0], cores[1], passes);
    std::printf("%10s %28s %28s %26s\n", "layout", "lower: first middle last", "upper: first middle last",
                "upper's first part, extra");
    for (std::size_t l = 0; l < layouts.size(); ++l) {
        const std::vector<PartCosts> costs =
            timeLayout(layouts[l], particles, edge, gap, offset, {tail, tailChunk}, passes, cores);
        const double extra = 1e-3 * static_cast<double>(edge) * (costs[1].first - costs[1].middle);
        static const char* names[] = {"adjacent", "gap", "away", "separate", "tail", "rotated"};
        std::printf("%10s %9.2f %8.2f %8.2f  %9.2f %8.2f %8.2f  %14.2f us per pass\n",
                    names[static_cast<int>(layouts[l])], costs[0].first, costs[0].middle, costs[0].last,
                    costs[1].first, costs[1].middle, costs[1].last, extra);
    }
    return 0;
}
