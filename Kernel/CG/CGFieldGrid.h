#pragma once
/// \file CGFieldGrid.h
/// The result of a coarse-graining: the fields at every point of a CG grid, with the time they
/// describe (one snapshot, or an average over several).

#include "CG/CGFields.h"
#include "CG/CGGrid.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace janssen {

/// Coarse-grained fields on a CGGrid, at one time or averaged over several (what CoarseGraining::evaluate
/// returns).
struct CGFieldGrid {
    /// Zero fields at every point of `grid_`; `function_` describes the kernel used.
    explicit CGFieldGrid(CGGrid grid_, std::string function_ = {})
        : grid(std::move(grid_)), fields(grid.size()), function(std::move(function_)) {}

    /// The points the fields are given at.
    CGGrid grid;
    std::vector<CGFields> fields; ///< one per grid point, in the grid's numbering
    std::string function;         ///< the kernel's description, for file headers
    double time = 0.0;            ///< the snapshot's time, or the weighted mean time of an average
    double firstTime = 0.0;       ///< the earliest and latest sample in an average
    /// The latest sample in an average (see firstTime).
    double lastTime = 0.0;
    std::size_t samples = 1; ///< snapshots that went into these fields

    /// The number of grid points.
    std::size_t size() const { return fields.size(); }
    /// The fields at grid point `index`, in the grid's numbering.
    const CGFields& operator[](std::size_t index) const { return fields[index]; }
    /// The fields at grid point `index`, writable.
    CGFields& operator[](std::size_t index) { return fields[index]; }
    /// The fields at the grid point with these indices (0 along averaged directions).
    const CGFields& at(std::size_t ix, std::size_t iy, std::size_t iz) const {
        return fields.at(grid.index(ix, iy, iz));
    }

    /// The integral of every field over the CG domain (midpoint rule on the grid): e.g. the total
    /// mass in `density`, the total momentum in `momentum`.
    CGFields integral() const {
        CGFields sum;
        for (const CGFields& point : fields) {
            sum.addScaled(point, grid.cellVolume());
        }
        return sum;
    }

    /// fields += weight * other.fields, for time averages; the grids must have the same shape.
    void addScaled(const CGFieldGrid& other, double weight) {
        if (!grid.sameShape(other.grid)) {
            throw std::invalid_argument("CG fields: cannot add fields on different grids");
        }
        for (std::size_t i = 0; i < fields.size(); ++i) {
            fields[i].addScaled(other.fields[i], weight);
        }
    }
    /// Multiplies every field by `factor` (e.g. one over the total weight of a time average).
    void scale(double factor) {
        for (CGFields& point : fields) {
            point.scale(factor);
        }
    }
};

} // namespace janssen
