/// \file MemoryStreamsBenchmark.cpp
/// What walking many particle arrays side by side costs, against the number of arrays, how they
/// are grouped and the number of particles, with no physics in the loop. A time step walks some
/// twenty arrays at once (positions, velocities, forces, the list's partners and springs, ...), and
/// a wide bed's arrays no longer fit the caches. Each particle here has K fields of three doubles
/// (a Vec3 each), stored as K / G arrays whose records hold G fields each (G = 1: an array per
/// field, as the Kernel stores its particles; G = K: one array of whole particles). One pass
/// reads every field of every particle and adds to every third field, as a kick adds to a
/// velocity; the benchmark prints the time per particle and per field, and the bandwidth, against
/// K, G and N. PerformanceLog.md, "Huge pages, prefetching and the memory floor", for what it shows.
///
///     memory-streams-benchmark [--fields 1,4,8,16,24] [--groupings 1,4] [--particles 1000,1005828]
///                              [--offsets 832]

#include "BenchmarkOptions.h"
#include "CommaList.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace po = boost::program_options;

namespace {

constexpr std::size_t pageBytes = 4096;

/// The particles' fields as `fields / grouping` arrays of N records of `grouping` fields of three
/// doubles, each array in its own allocation and starting on a page, the a-th one `offset * a`
/// bytes into it (wrapping at a page): with offset 0 every array's record i lies at the same
/// address within a page, and one particle's records compete for the same sets of the level-1
/// cache (large vectors from the system allocator all start 16 bytes into a page).
class GroupedArrays {
public:
    GroupedArrays(std::size_t fields, std::size_t grouping, std::size_t particles, std::size_t offset)
        : grouping_(grouping), particles_(particles) {
        for (std::size_t a = 0; a < fields / grouping; ++a) {
            const std::size_t shift = (offset * a) % pageBytes / sizeof(double);
            storage_.emplace_back(3 * grouping * particles + 2 * pageBytes / sizeof(double), 1.0);
            const auto address = reinterpret_cast<std::uintptr_t>(storage_.back().data());
            const std::size_t toPage = (pageBytes - address % pageBytes) % pageBytes / sizeof(double);
            arrays_.push_back(storage_.back().data() + toPage + shift);
        }
    }

    /// One pass over all particles: reads the three doubles of every field of particle i and adds
    /// a vanishing multiple of their sum to every third field. Returns the sum of all, so no read
    /// can be dropped; only one addition per particle is in a chain.
    [[gnu::noinline]] double walk() {
        double sum = 0.0;
        for (std::size_t i = 0; i < particles_; ++i) {
            double particleSum = 0.0;
            for (std::size_t a = 0; a < arrays_.size(); ++a) {
                double* record = arrays_[a] + 3 * grouping_ * i;
                for (std::size_t f = 0; f < grouping_; ++f) {
                    double* field = record + 3 * f;
                    const double fieldSum = field[0] + field[1] + field[2];
                    particleSum += fieldSum;
                    if ((a * grouping_ + f) % 3 == 0) {
                        field[0] += 1e-300 * fieldSum;
                    }
                }
            }
            sum += particleSum;
        }
        return sum;
    }

private:
    std::size_t grouping_;
    std::size_t particles_;
    std::vector<std::vector<double>> storage_;
    std::vector<double*> arrays_;
};

} // namespace

int main(int argc, char** argv) {
    std::string fieldCounts = "1,2,4,8,12,16,20,24,32";
    std::string groupings = "1";
    std::string particleCounts = "1000,3183,31830,101856,318300,1005828";
    std::string offsets = "832";
    double fieldsTimed = 2e8;
    po::options_description options("memory-streams-benchmark options");
    options.add_options()("help", "show this help")("fields",
                                                    po::value(&fieldCounts)->default_value(fieldCounts),
                                                    "comma-separated numbers of Vec3 fields per particle")(
        "groupings", po::value(&groupings)->default_value(groupings),
        "comma-separated numbers of fields per record (1: an array per field); cases where it does not "
        "divide "
        "the fields are skipped")("particles", po::value(&particleCounts)->default_value(particleCounts),
                                  "comma-separated numbers of particles")(
        "offsets", po::value(&offsets)->default_value(offsets),
        "comma-separated offsets in bytes between the arrays' starts within a page (0: all alike)")(
        "timed", po::value(&fieldsTimed)->default_value(fieldsTimed), "particle-fields timed per case");
    try {
        if (parseOptionsOrPrintHelp(argc, argv, options)) {
            return 0;
        }
        std::printf("%7s %7s %7s %8s %10s %10s %12s %10s %8s\n", "fields", "fields/", "arrays", "offset", "N",
                    "MB in all", "ns/particle", "ns/field", "GB/s");
        std::printf("%7s %7s\n", "", "record");
        double checksum = 0.0;
        for (std::size_t fields : parseCommaList(fieldCounts)) {
            for (std::size_t grouping : parseCommaList(groupings)) {
                if (fields == 0 || grouping == 0) {
                    throw std::invalid_argument("--fields and --groupings: every number must be positive");
                }
                if (fields % grouping != 0) {
                    continue;
                }
                for (std::size_t n : parseCommaList(particleCounts)) {
                    for (std::size_t offset : parseCommaList(offsets)) {
                        if (n == 0) {
                            throw std::invalid_argument("--particles: every number must be positive");
                        }
                        GroupedArrays arrays(fields, grouping, n, offset);
                        const std::size_t passes = std::max<std::size_t>(
                            3, static_cast<std::size_t>(fieldsTimed / static_cast<double>(fields * n)));
                        checksum += arrays.walk(); // first touch, and the caches warm
                        const auto start = std::chrono::steady_clock::now();
                        for (std::size_t pass = 0; pass < passes; ++pass) {
                            checksum += arrays.walk();
                        }
                        const double seconds =
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                        const double perParticle = 1e9 * seconds / static_cast<double>(passes * n);
                        // Bytes moved per particle: every field read (24 B), every third written back.
                        const double bytes = 24.0 * static_cast<double>(fields + (fields + 2) / 3);
                        std::printf("%7zu %7zu %7zu %8zu %10zu %10.1f %12.2f %10.3f %8.1f\n", fields,
                                    grouping, fields / grouping, offset, n,
                                    24e-6 * static_cast<double>(fields * n), perParticle,
                                    perParticle / static_cast<double>(fields), bytes / perParticle);
                    }
                }
            }
        }
        std::fprintf(stderr, "(checksum %g)\n", checksum);
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return 2;
    }
    return 0;
}
