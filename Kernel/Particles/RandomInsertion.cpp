#include "Particles/RandomInsertion.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace janssen {

namespace {

/// A hash grid of occupied spheres, for the overlap test of trial positions.
class OccupancyGrid {
public:
    explicit OccupancyGrid(double cellSize) : cellSize_(cellSize) {}

    void add(const Vec3& x, double r) {
        cells_[key(x)].push_back(spheres_.size());
        spheres_.push_back({x, r});
    }
    /// True if a sphere (x, r) would overlap a stored one whose radius is at most maxRadius.
    bool overlaps(const Vec3& x, double r) const {
        const auto c = cell(x);
        for (long dz = -1; dz <= 1; ++dz) {
            for (long dy = -1; dy <= 1; ++dy) {
                for (long dx = -1; dx <= 1; ++dx) {
                    const auto found = cells_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
                    if (found == cells_.end()) {
                        continue;
                    }
                    for (std::size_t k : found->second) {
                        const double reach = r + spheres_[k].radius;
                        if ((x - spheres_[k].centre).squaredNorm() < reach * reach) {
                            return true;
                        }
                    }
                }
            }
        }
        return false;
    }

private:
    struct Sphere {
        Vec3 centre;
        double radius;
    };
    std::array<long, 3> cell(const Vec3& x) const {
        return {static_cast<long>(std::floor(x[0] / cellSize_)),
                static_cast<long>(std::floor(x[1] / cellSize_)),
                static_cast<long>(std::floor(x[2] / cellSize_))};
    }
    static std::uint64_t pack(long x, long y, long z) {
        const auto u = [](long a) { return static_cast<std::uint64_t>(a + (1L << 20)) & 0x1FFFFFu; };
        return (u(x) << 42) | (u(y) << 21) | u(z);
    }
    std::uint64_t key(const Vec3& x) const {
        const auto c = cell(x);
        return pack(c[0], c[1], c[2]);
    }

    double cellSize_;
    std::vector<Sphere> spheres_;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

} // namespace

void insertRandomSpheres(ParticleHandler& particles, const AxisAlignedBox& region,
                         const RandomInsertionSettings& settings, RandomGenerator& random) {
    if (!(settings.meanDiameter > 0.0)) {
        throw std::invalid_argument("insertion: mean diameter must be in (0, inf) m");
    }
    if (!(settings.polydispersity >= 0.0 && settings.polydispersity < 1.0)) {
        throw std::invalid_argument("insertion: polydispersity must be in [0, 1)");
    }
    const double largestDiameter = settings.meanDiameter * (1.0 + settings.polydispersity);
    if (region.shrunk(0.5 * largestDiameter).isEmpty()) {
        throw std::invalid_argument("insertion: the region is smaller than one particle");
    }
    // Cells must be at least as wide as the largest possible pair distance.
    const double largestExisting = 2.0 * particles.maxRadius();
    OccupancyGrid grid(std::max(largestDiameter, largestExisting));
    for (std::size_t i = 0; i < particles.size(); ++i) {
        grid.add(particles.position[i], particles.radius[i]);
    }

    std::vector<double> radii(settings.count);
    for (double& r : radii) {
        r = 0.5 * settings.meanDiameter *
            random.uniform(1.0 - settings.polydispersity, 1.0 + settings.polydispersity);
    }
    for (std::size_t n = 0; n < settings.count; ++n) {
        const double r = radii[n];
        const AxisAlignedBox centres = region.shrunk(r);
        bool placed = false;
        for (std::size_t attempt = 0; attempt < settings.maxAttemptsPerParticle && !placed; ++attempt) {
            const Vec3 x(random.uniform(centres.min[0], centres.max[0]),
                         random.uniform(centres.min[1], centres.max[1]),
                         random.uniform(centres.min[2], centres.max[2]));
            if (!grid.overlaps(x, r)) {
                grid.add(x, r);
                particles.add(x, r, settings.species, settings.density, settings.initialVelocity);
                placed = true;
            }
        }
        if (!placed) {
            std::ostringstream message;
            message << "insertion: only " << n << " of " << settings.count
                    << " particles fit without overlap in the region (after "
                    << settings.maxAttemptsPerParticle
                    << " attempts for the next one); enlarge the region or insert fewer";
            throw std::runtime_error(message.str());
        }
    }
}

} // namespace janssen
