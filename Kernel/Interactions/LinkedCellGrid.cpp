#include "Interactions/LinkedCellGrid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace janssen {

std::array<int, 3> LinkedCellGrid::cellOf(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
        const double scaled = std::floor((x[d] - lower_[d]) * inverseCellSize_);
        c[d] = static_cast<int>(std::clamp(scaled, 0.0, static_cast<double>(dims_[d] - 1)));
    }
    return c;
}

void LinkedCellGrid::build(std::span<const Vec3> positions, double minimumCellSize) {
    buildFrom(positions, minimumCellSize);
}

void LinkedCellGrid::build(const GappedArray<Vec3>& positions, double minimumCellSize) {
    buildFrom(positions, minimumCellSize);
}

template <class Positions>
void LinkedCellGrid::buildFrom(const Positions& positions, double minimumCellSize) {
    if (!(minimumCellSize > 0.0) || !std::isfinite(minimumCellSize)) {
        throw std::invalid_argument("linked cells: cell size must be positive and finite");
    }
    Vec3 lower = Vec3::Constant(0.0);
    Vec3 upper = Vec3::Constant(0.0);
    if (!positions.empty()) {
        lower = positions[0];
        upper = positions[0];
        for (const Vec3& p : positions) {
            lower = lower.cwiseMin(p);
            upper = upper.cwiseMax(p);
        }
    }
    if (!lower.allFinite() || !upper.allFinite()) {
        throw std::runtime_error("linked cells: a particle position is not finite");
    }
    lower_ = lower;
    const Vec3 extent = upper - lower;
    // Enlarge the cells while the grid would hold far more cells than particles.
    const double maxCells = std::max<double>(64.0, 2.0 * static_cast<double>(positions.size()));
    cellSize_ = minimumCellSize;
    for (;;) {
        double cells = 1.0;
        for (int d = 0; d < 3; ++d) {
            cells *= std::floor(extent[d] / cellSize_) + 1.0;
        }
        if (cells <= maxCells) {
            break;
        }
        cellSize_ *= 1.25;
    }
    inverseCellSize_ = 1.0 / cellSize_;
    for (int d = 0; d < 3; ++d) {
        dims_[d] = static_cast<int>(std::floor(extent[d] / cellSize_)) + 1;
    }
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    // Number the cells with the axis of most cells slowest (ties: z, then y), the other two in
    // the order z, y, x. A cell's neighbours then lie within about one cross-section of the grid
    // across that axis: in a bed long in x, a few hundred particles away instead of a whole
    // horizontal layer, so a particle's partners are still in the cache when its own row comes.
    std::size_t longest = 2;
    for (std::size_t axis : {std::size_t{1}, std::size_t{0}}) {
        if (dims_[axis] > dims_[longest]) {
            longest = axis;
        }
    }
    std::array<std::size_t, 3> slowestFirst{longest, 0, 0};
    std::size_t place = 1;
    for (std::size_t axis : {std::size_t{2}, std::size_t{1}, std::size_t{0}}) {
        if (axis != longest) {
            slowestFirst[place++] = axis;
        }
    }
    strides_[slowestFirst[2]] = 1;
    strides_[slowestFirst[1]] = static_cast<std::size_t>(dims_[slowestFirst[2]]);
    strides_[slowestFirst[0]] = strides_[slowestFirst[1]] * static_cast<std::size_t>(dims_[slowestFirst[1]]);

    // Counting sort of the particles by cell.
    cellStart_.assign(cells + 1, 0);
    cellOfParticle_.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const auto c = cellOf(positions[i]);
        const auto cell = static_cast<std::uint32_t>(linearIndex(c[0], c[1], c[2]));
        cellOfParticle_[i] = cell;
        ++cellStart_[cell + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) {
        cellStart_[c + 1] += cellStart_[c];
    }
    cellParticles_.resize(positions.size());
    std::vector<std::uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        cellParticles_[fill[cellOfParticle_[i]]++] = static_cast<std::uint32_t>(i);
    }
}

} // namespace janssen
