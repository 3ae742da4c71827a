#pragma once
/// \file LinkedCellGrid.h
/// Linked cells: the bounding box of the particles cut into cubes at least as wide as the largest
/// interaction distance, so every pair closer than that lies in the same or an adjacent cell.
/// Built by a counting sort, so building is O(N) and allocation-free once warmed up.

#include "Math/GappedArray.h"
#include "Math/Vec3.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace janssen {

/// Linked cells for neighbour search (see the file comment).
class LinkedCellGrid {
public:
    /// Bins the positions into cells of edge >= minimumCellSize. If the particles are so spread out
    /// that the grid would exceed ~2 cells per particle (a few flying particles), the cells are
    /// enlarged: correctness needs only edge >= minimumCellSize.
    void build(std::span<const Vec3> positions, double minimumCellSize);
    /// The same for a particle array (whose gap, if open, is skipped).
    void build(const GappedArray<Vec3>& positions, double minimumCellSize);

    /// Calls visit(j) for every particle j in the 27 cells around the cell of position x
    /// (including the particle itself if x is a particle's position).
    template <class Visitor>
    void forEachNearby(const Vec3& x, Visitor&& visit) const {
        const std::array<int, 3> c = cellOf(x);
        for (int dz = -1; dz <= 1; ++dz) {
            const int z = c[2] + dz;
            if (z < 0 || z >= dims_[2]) {
                continue;
            }
            for (int dy = -1; dy <= 1; ++dy) {
                const int y = c[1] + dy;
                if (y < 0 || y >= dims_[1]) {
                    continue;
                }
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = c[0] + dx;
                    if (xx < 0 || xx >= dims_[0]) {
                        continue;
                    }
                    const std::size_t cell = linearIndex(xx, y, z);
                    for (std::uint32_t k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
                        visit(cellParticles_[k]);
                    }
                }
            }
        }
    }

    /// The cell indices of position x, clamped to the grid.
    std::array<int, 3> cellOf(const Vec3& x) const;
    /// The number of cells.
    std::size_t cellCount() const { return cellStart_.empty() ? 0 : cellStart_.size() - 1; }
    /// The cells' edge length [m].
    double cellSize() const { return cellSize_; }
    /// Particles ordered by cell (the permutation a locality sort would apply). The cells are
    /// numbered with the axis of most cells slowest, then the other two in the order z, y, x (a
    /// tall column: z, y, x; a bed long in x: x, z, y), so that neighbouring cells lie at most
    /// about one cross-section of the grid apart (PerformanceLog.md, "The long axis slowest").
    const std::vector<std::uint32_t>& particlesByCell() const { return cellParticles_; }

private:
    /// build's work for either kind of position array.
    template <class Positions>
    void buildFrom(const Positions& positions, double minimumCellSize);
    std::size_t linearIndex(int x, int y, int z) const {
        return static_cast<std::size_t>(x) * strides_[0] + static_cast<std::size_t>(y) * strides_[1] +
               static_cast<std::size_t>(z) * strides_[2];
    }

    Vec3 lower_ = Vec3::Zero();
    double cellSize_ = 1.0;
    double inverseCellSize_ = 1.0;
    std::array<int, 3> dims_{1, 1, 1};
    std::array<std::size_t, 3> strides_{1, 1, 1}; ///< of the cell index along x, y and z
    std::vector<std::uint32_t> cellStart_;        ///< cellCount + 1 offsets into cellParticles_
    std::vector<std::uint32_t> cellParticles_;    ///< particle indices, grouped by cell
    std::vector<std::uint32_t> cellOfParticle_;
};

} // namespace janssen
