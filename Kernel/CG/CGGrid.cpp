#include "CG/CGGrid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace janssen {

CGGrid::CGGrid(CGCoordinates coordinates, const AxisAlignedBox& domain,
               std::array<std::size_t, 3> pointsPerDirection)
    : coordinates_(coordinates), domain_(domain), resolved_(resolvedDirections(coordinates)),
      dimensions_(resolvedDimensionCount(coordinates)) {
    static constexpr const char* axis = "xyz";
    for (int k = 0; k < 3; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const double extent = domain.max[k] - domain.min[k];
        if (!(extent > 0.0) || !std::isfinite(extent)) {
            std::ostringstream message;
            message << "CG grid: the domain's extent along " << axis[k] << " is " << extent
                    << " m; it must be in (0, inf) in every direction (averaged directions divide by it)";
            throw std::invalid_argument(message.str());
        }
        if (resolved_[kk]) {
            if (pointsPerDirection[kk] == 0) {
                throw std::invalid_argument(std::string("CG grid: no points along resolved direction ") +
                                            axis[k]);
            }
            counts_[kk] = pointsPerDirection[kk];
            mask_[k] = 1.0;
        } else {
            counts_[kk] = 1;
            averagedWeight_ /= extent;
        }
        spacing_[k] = extent / static_cast<double>(counts_[kk]);
    }
}

CGGrid CGGrid::withSpacing(CGCoordinates coordinates, const AxisAlignedBox& domain, double spacing) {
    if (!(spacing > 0.0)) {
        throw std::invalid_argument("CG grid: spacing must be in (0, inf) m");
    }
    std::array<std::size_t, 3> points{};
    for (int k = 0; k < 3; ++k) {
        const double cells = std::ceil((domain.max[k] - domain.min[k]) / spacing - 1e-9);
        points[static_cast<std::size_t>(k)] = static_cast<std::size_t>(std::max(1.0, cells));
    }
    return CGGrid(coordinates, domain, points);
}

CGGrid::IndexRange CGGrid::pointsBetween(int direction, double low, double high) const {
    const auto k = static_cast<std::size_t>(direction);
    if (!resolved_[k]) {
        return {0, 0};
    }
    // Point j sits at first + j h; the ones in [low, high] have j in [ceil(..), floor(..)].
    const double first = domain_.min[direction] + 0.5 * spacing_[direction];
    const double lowIndex = std::ceil((low - first) / spacing_[direction]);
    const double highIndex = std::floor((high - first) / spacing_[direction]);
    const double lastPoint = static_cast<double>(counts_[k] - 1);
    if (highIndex < 0.0 || lowIndex > lastPoint || lowIndex > highIndex) {
        return {1, 0};
    }
    return {static_cast<std::size_t>(std::max(lowIndex, 0.0)),
            static_cast<std::size_t>(std::min(highIndex, lastPoint))};
}

bool CGGrid::inAveragedExtent(const Vec3& x) const {
    for (int k = 0; k < 3; ++k) {
        // Closed interval, widened by round-off: a wall contact placed on a wall that forms a face of
        // the domain must count even if x + (W - x) came out one ulp beyond W.
        const double roundOff = 1e-12 * (domain_.max[k] - domain_.min[k]);
        if (!resolved_[static_cast<std::size_t>(k)] &&
            (x[k] < domain_.min[k] - roundOff || x[k] > domain_.max[k] + roundOff)) {
            return false;
        }
    }
    return true;
}

bool CGGrid::clipToAveragedExtent(const Vec3& a, const Vec3& b, double& sBegin, double& sEnd) const {
    for (int k = 0; k < 3 && sBegin < sEnd; ++k) {
        if (resolved_[static_cast<std::size_t>(k)]) {
            continue;
        }
        const double slope = b[k] - a[k];
        if (slope == 0.0) {
            if (a[k] < domain_.min[k] || a[k] > domain_.max[k]) {
                return false;
            }
            continue;
        }
        const double atMin = (domain_.min[k] - a[k]) / slope;
        const double atMax = (domain_.max[k] - a[k]) / slope;
        sBegin = std::max(sBegin, std::min(atMin, atMax));
        sEnd = std::min(sEnd, std::max(atMin, atMax));
    }
    return sBegin < sEnd;
}

} // namespace janssen
