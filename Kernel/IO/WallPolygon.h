#pragma once
/// \file WallPolygon.h
/// An infinite plane cannot be drawn; the part of it inside a box can. The intersection of a plane
/// with an axis-aligned box is a convex polygon of 3 to 6 corners (or nothing, or a face of the box
/// when the plane contains one).

#include "Math/AxisAlignedBox.h"
#include "Math/Vec3.h"

#include <vector>

namespace janssen {

/// The corners of the polygon where the plane through `pointOnPlane` with normal `normal` (any
/// length but zero) meets `box`, in counter-clockwise order seen from the side `normal` points to.
/// Empty if the plane misses the box or only touches an edge or a corner.
std::vector<Vec3> planeBoxPolygon(const Vec3& normal, const Vec3& pointOnPlane, const AxisAlignedBox& box);

} // namespace janssen
