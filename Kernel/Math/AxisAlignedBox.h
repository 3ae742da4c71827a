#pragma once
/// \file AxisAlignedBox.h
/// A box [min, max] aligned with the coordinate axes: insertion regions, domains, CG regions.

#include "Math/Vec3.h"

namespace janssen {

struct AxisAlignedBox {
    Vec3 min = Vec3::Zero();
    Vec3 max = Vec3::Zero();

    Vec3 extent() const { return max - min; }
    double volume() const { return extent().prod(); }
    bool contains(const Vec3& p) const {
        return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
    }
    /// The box shrunk by `margin` on every side (empty boxes have max < min in some direction).
    AxisAlignedBox shrunk(double margin) const {
        return {min + Vec3::Constant(margin), max - Vec3::Constant(margin)};
    }
    bool isEmpty() const { return (max.array() < min.array()).any(); }
};

} // namespace janssen
