#include "IO/WallPolygon.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace janssen {

std::vector<Vec3> planeBoxPolygon(const Vec3& normal, const Vec3& pointOnPlane, const AxisAlignedBox& box) {
    const Vec3 n = normal.normalized();
    // Corner i has the max coordinate along axis a where bit a of i is set.
    std::array<Vec3, 8> corner;
    std::array<double, 8> height; // signed distance of each corner from the plane
    for (int i = 0; i < 8; ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            corner[i][axis] = (i >> axis) & 1 ? box.max[axis] : box.min[axis];
        }
        height[i] = n.dot(corner[i] - pointOnPlane);
    }
    const double tolerance = 1e-12 * std::max(1.0, box.extent().norm());

    // The plane crosses a box edge where the heights of its ends differ in sign; corners on the
    // plane belong to the polygon themselves.
    std::vector<Vec3> points;
    for (int i = 0; i < 8; ++i) {
        if (std::abs(height[i]) <= tolerance) {
            points.push_back(corner[i]);
        }
        for (int axis = 0; axis < 3; ++axis) {
            const int j = i | (1 << axis);
            if (j == i) {
                continue;
            }
            const bool crosses = (height[i] < -tolerance && height[j] > tolerance) ||
                                 (height[i] > tolerance && height[j] < -tolerance);
            if (crosses) {
                const double along = height[i] / (height[i] - height[j]);
                points.push_back(corner[i] + along * (corner[j] - corner[i]));
            }
        }
    }
    if (points.size() < 3) {
        return {};
    }

    // Order the corners by their angle around the centre, in a basis (u, v) of the plane with
    // u x v = n.
    Vec3 centre = Vec3::Zero();
    for (const auto& p : points) {
        centre += p;
    }
    centre /= static_cast<double>(points.size());
    const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 u = (helper - helper.dot(n) * n).normalized();
    const Vec3 v = n.cross(u);
    std::sort(points.begin(), points.end(), [&](const Vec3& a, const Vec3& b) {
        return std::atan2((a - centre).dot(v), (a - centre).dot(u)) <
               std::atan2((b - centre).dot(v), (b - centre).dot(u));
    });
    return points;
}

} // namespace janssen
