#pragma once
/// \file AxisAlignedBox.h
/// A box [min, max] aligned with the coordinate axes: insertion regions, domains, CG regions.

#include "Math/Vec3.h"

namespace janssen {

/// An axis-aligned box [min, max] (see the file comment).
struct AxisAlignedBox {
    /// The lower corner [m].
    Vec3 min = Vec3::Zero();
    /// The upper corner [m].
    Vec3 max = Vec3::Zero();

    /// max - min.
    Vec3 extent() const { return max - min; }
    /// The product of the extents [m^3].
    double volume() const { return extent().prod(); }
    /// True if p lies in the closed box.
    bool contains(const Vec3& p) const {
        return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
    }
    /// The box shrunk by `margin` on every side (empty boxes have max < min in some direction).
    AxisAlignedBox shrunk(double margin) const {
        return {min + Vec3::Constant(margin), max - Vec3::Constant(margin)};
    }
    /// True if max < min along some direction.
    bool isEmpty() const { return (max.array() < min.array()).any(); }
};

} // namespace janssen
