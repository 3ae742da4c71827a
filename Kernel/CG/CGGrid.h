#pragma once
/// \file CGGrid.h
/// Where the fields are evaluated: a regular grid over a box, in the resolved directions only.
///
/// Along a resolved direction the domain [min, max] is cut into n equal cells and the points sit at
/// the cell centres, min + (j + 1/2) (max - min) / n, so that a Heaviside kernel of half width h with
/// n = (max - min) / 2h gives plain bin averages, and sum(field) x cellVolume() is the integral of
/// the field over the domain (midpoint rule). Along an averaged direction there is one "point" at
/// the domain's centre, the kernel is 1/L inside [min, max] and 0 outside (L the domain's extent),
/// and contact branch vectors count only with the part of their length inside [min, max].
///
/// Points are numbered with x fastest, then y, then z (VTK's order).

#include "CG/CGCoordinates.h"
#include "Math/AxisAlignedBox.h"

#include <array>
#include <cstddef>

namespace janssen {

/// The points a CG field is evaluated at: cell-centred along resolved directions, one point at the
/// domain's centre along averaged ones (see the file comment).
class CGGrid {
public:
    /// pointsPerDirection[k] is the number of points along direction k; it is ignored (taken as
    /// one) in averaged directions. Throws std::invalid_argument if the domain is empty or flat or a
    /// resolved direction has no points.
    CGGrid(CGCoordinates coordinates, const AxisAlignedBox& domain,
           std::array<std::size_t, 3> pointsPerDirection);
    /// The grid whose spacing in every resolved direction is the largest not above `spacing`.
    static CGGrid withSpacing(CGCoordinates coordinates, const AxisAlignedBox& domain, double spacing);

    /// Which directions are resolved.
    CGCoordinates coordinates() const { return coordinates_; }
    /// The number D of resolved directions.
    int dimensions() const { return dimensions_; }
    /// The CG domain; along averaged directions the fields are averaged over its extent.
    const AxisAlignedBox& domain() const { return domain_; }
    /// True if `direction` (0 = x, 1 = y, 2 = z) is resolved.
    bool isResolved(int direction) const { return resolved_[static_cast<std::size_t>(direction)]; }
    /// 1 in resolved directions, 0 in averaged ones: offset.cwiseProduct(mask) keeps what the kernel sees.
    const Vec3& resolvedMask() const { return mask_; }

    /// Points along each direction (1 in averaged directions), and in total.
    const std::array<std::size_t, 3>& counts() const { return counts_; }
    /// The total number of points.
    std::size_t size() const { return counts_[0] * counts_[1] * counts_[2]; }
    /// The cell size; in averaged directions the domain's extent.
    const Vec3& spacing() const { return spacing_; }
    /// The volume each point stands for: sum_points field x cellVolume() integrates over the domain.
    double cellVolume() const { return spacing_.prod(); }

    /// The linear index of the point with these per-direction indices (x fastest).
    std::size_t index(std::size_t ix, std::size_t iy, std::size_t iz) const {
        return ix + counts_[0] * (iy + counts_[1] * iz);
    }
    /// The per-direction indices of the point with this linear index (the inverse of index()).
    std::array<std::size_t, 3> indices(std::size_t index) const {
        return {index % counts_[0], (index / counts_[0]) % counts_[1], index / (counts_[0] * counts_[1])};
    }
    /// The coordinate of point j along a direction (the domain's centre along an averaged one).
    double coordinate(int direction, std::size_t j) const {
        return domain_.min[direction] + (static_cast<double>(j) + 0.5) * spacing_[direction];
    }
    /// The position of the point with this linear index.
    Vec3 point(std::size_t index) const {
        const auto ijk = indices(index);
        return {coordinate(0, ijk[0]), coordinate(1, ijk[1]), coordinate(2, ijk[2])};
    }

    /// The points along `direction` whose coordinate lies in [low, high]: indices first..last
    /// (empty when first > last). Along an averaged direction it is always the single point 0.
    struct IndexRange {
        /// The first point of the range.
        std::size_t first = 0;
        /// The last point of the range (inclusive).
        std::size_t last = 0;
        /// True when the range holds no point (first > last).
        bool empty() const { return first > last; }
    };
    /// The points along `direction` whose coordinate lies in [low, high].
    IndexRange pointsBetween(int direction, double low, double high) const;

    /// The kernel's factor from the averaged directions, 1 / prod(L_k) (1 for XYZ).
    double averagedWeight() const { return averagedWeight_; }
    /// True when x lies inside the closed domain (up to round-off) along every averaged direction.
    bool inAveragedExtent(const Vec3& x) const;
    /// Restricts [sBegin, sEnd] to the part of the segment a + s (b - a) that lies inside the domain
    /// along every averaged direction; returns false if none of it does.
    bool clipToAveragedExtent(const Vec3& a, const Vec3& b, double& sBegin, double& sEnd) const;

    /// True if `other` has the same coordinates, point counts and domain, so fields on both can be added.
    bool sameShape(const CGGrid& other) const {
        return coordinates_ == other.coordinates_ && counts_ == other.counts_ &&
               domain_.min == other.domain_.min && domain_.max == other.domain_.max;
    }

private:
    CGCoordinates coordinates_;
    AxisAlignedBox domain_;
    std::array<bool, 3> resolved_{};
    int dimensions_ = 0;
    Vec3 mask_ = Vec3::Zero();
    std::array<std::size_t, 3> counts_{1, 1, 1};
    Vec3 spacing_ = Vec3::Zero();
    double averagedWeight_ = 1.0;
};

} // namespace janssen
