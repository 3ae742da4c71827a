#pragma once
/// \file Vec3.h
/// The kernel's vector type: a plain Eigen 3-vector of doubles (24 bytes, no alignment padding),
/// so arrays of Vec3 are contiguous and Eigen's expression templates compile to straight-line code.

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

namespace janssen {

/// A 3-vector of doubles (Eigen), for positions, velocities, forces.
using Vec3 = Eigen::Vector3d;

/// Squared length, spelled out because it is the most common test in contact detection.
inline double squaredNorm(const Vec3& v) {
    return v.squaredNorm();
}

} // namespace janssen
