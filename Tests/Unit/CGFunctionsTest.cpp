// The CG kernels (Kernel/CG/CGFunctions.h): each integrates to one in D = 1, 2, 3 resolved
// dimensions, and the closed-form line integrals along a segment equal direct numerical quadrature.

#include "CG/CGFunctions.h"
#include "Math/RandomGenerator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace janssen;

namespace {

std::vector<CGFunction> allKernels() {
    return {GaussianFunction(1.3e-3), LucyFunction(4.0e-3), HeavisideFunction(2.0e-3)};
}

/// An offset of length r in D dimensions (the averaged components are zero).
Vec3 radialOffset(double r, int dimensions) {
    Vec3 direction = Vec3::Zero();
    for (int k = 0; k < dimensions; ++k) {
        direction[k] = 1.0;
    }
    return r * direction / std::sqrt(static_cast<double>(dimensions));
}

/// The integral over R^D of a radial kernel: int_0^c phi(r) S_D r^(D-1) dr, with S_D = 2, 2 pi,
/// 4 pi the "surface" of the unit sphere, by the midpoint rule on [0, c].
double radialIntegral(const CGFunction& function, int dimensions) {
    const double c = cutoffOf(function);
    const std::size_t n = 200000;
    const double dr = c / static_cast<double>(n);
    const double surface[] = {0.0, 2.0, 2.0 * std::numbers::pi, 4.0 * std::numbers::pi};
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = (static_cast<double>(i) + 0.5) * dr;
        sum += valueOf(function, radialOffset(r, dimensions), dimensions) * surface[dimensions] *
               std::pow(r, dimensions - 1) * dr;
    }
    return sum;
}

/// The integral over R^D by the midpoint rule on a Cartesian grid covering [-c, c]^D.
double cartesianIntegral(const CGFunction& function, int dimensions, int pointsPerSide) {
    const double c = cutoffOf(function);
    const double h = 2.0 * c / pointsPerSide;
    const int nx = pointsPerSide;
    const int ny = dimensions >= 2 ? pointsPerSide : 1;
    const int nz = dimensions >= 3 ? pointsPerSide : 1;
    double sum = 0.0;
    for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < ny; ++j) {
            for (int k = 0; k < nz; ++k) {
                Vec3 offset((i + 0.5) * h - c, (j + 0.5) * h - c, (k + 0.5) * h - c);
                for (int a = dimensions; a < 3; ++a) {
                    offset[a] = 0.0;
                }
                sum += valueOf(function, offset, dimensions);
            }
        }
    }
    return sum * std::pow(h, dimensions);
}

/// int_{s0}^{s1} phi(start + s (end - start)) ds by the composite midpoint rule with n points.
double lineIntegralByQuadrature(const CGFunction& function, const Vec3& start, const Vec3& end,
                                int dimensions, double s0, double s1, std::size_t n) {
    const double ds = (s1 - s0) / static_cast<double>(n);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double s = s0 + (static_cast<double>(i) + 0.5) * ds;
        sum += valueOf(function, start + s * (end - start), dimensions);
    }
    return sum * ds;
}

Vec3 keepResolved(Vec3 v, int dimensions) {
    for (int a = dimensions; a < 3; ++a) {
        v[a] = 0.0;
    }
    return v;
}

} // namespace

TEST(CGFunctions, RadialKernelsIntegrateToOne) {
    // Fact: the Gaussian (normalised over its truncated ball) and Lucy kernels have unit integral
    // over R^D. The radial midpoint rule on [0, c] with 2e5 points integrates these smooth
    // integrands to ~1e-10; tolerance 1e-8.
    for (const CGFunction& function :
         {CGFunction(GaussianFunction(1.3e-3)), CGFunction(LucyFunction(4.0e-3))}) {
        for (int d = 1; d <= 3; ++d) {
            EXPECT_NEAR(radialIntegral(function, d), 1.0, 1e-8) << describe(function) << " in " << d << "-D";
        }
    }
}

TEST(CGFunctions, AllKernelsIntegrateToOneOnACartesianGrid) {
    // Fact: the same, now including the box-shaped Heaviside kernel, summed on a Cartesian grid. The
    // midpoint rule errs only at the Gaussian's 1.1 % jump at the cutoff (order h / c relative) and at
    // Lucy's third derivative (order h^4): with 120 points per side (80 in 3-D) the error is below
    // 1e-3 (Gaussian) and 1e-6 (Lucy, Heaviside, whose box faces fall on cell faces).
    for (const CGFunction& function : allKernels()) {
        const bool gaussian = std::holds_alternative<GaussianFunction>(function);
        for (int d = 1; d <= 3; ++d) {
            const double integral = cartesianIntegral(function, d, d == 3 ? 80 : 120);
            EXPECT_NEAR(integral, 1.0, gaussian ? 1e-3 : 1e-6) << describe(function) << " in " << d << "-D";
        }
    }
}

TEST(CGFunctions, ZeroDimensionsMeansNoKernel) {
    // Fact: with no resolved direction (coordinates O) every kernel is the constant 1 (the grid
    // supplies 1/V), and the line integral is the length of the s-interval.
    for (const CGFunction& function : allKernels()) {
        EXPECT_DOUBLE_EQ(valueOf(function, Vec3::Zero(), 0), 1.0);
        EXPECT_DOUBLE_EQ(lineIntegralOf(function, Vec3::Zero(), Vec3::Zero(), 0, 0.25, 0.75), 0.5);
    }
}

TEST(CGFunctions, LineIntegralsMatchQuadrature) {
    // Fact: the closed forms (error functions for the Gaussian, a polynomial plus an asinh term for
    // Lucy, interval clipping for Heaviside) equal int phi ds along random segments, in 1, 2 and 3
    // dimensions, over full [0, 1] and partial s-intervals. The composite midpoint rule with N = 2e5
    // points errs by at most (jumps crossed) x (jump height) x ds/2: at most 6 jumps of phi(0)
    // (Heaviside box faces), so the tolerance is 3 phi(0) / N.
    RandomGenerator random(2024);
    const std::size_t n = 200000;
    int nonZero = 0;
    for (const CGFunction& function : allKernels()) {
        const double c = cutoffOf(function);
        for (int d = 1; d <= 3; ++d) {
            const double peak = valueOf(function, Vec3::Zero(), d);
            for (int trial = 0; trial < 12; ++trial) {
                Vec3 start(random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5));
                Vec3 end(random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5));
                start = keepResolved(c * start, d);
                end = keepResolved(c * end, d);
                const double s0 = trial % 3 == 0 ? random.uniform(0.0, 0.5) : 0.0;
                const double s1 = trial % 3 == 0 ? random.uniform(0.5, 1.0) : 1.0;
                const double exact = lineIntegralOf(function, start, end, d, s0, s1);
                const double numeric = lineIntegralByQuadrature(function, start, end, d, s0, s1, n);
                EXPECT_NEAR(exact, numeric, 3.0 * peak / static_cast<double>(n))
                    << describe(function) << " " << d << "-D, start " << start.transpose() << ", end "
                    << end.transpose();
                nonZero += numeric > 0.0 ? 1 : 0;
            }
        }
    }
    EXPECT_GT(nonZero, 50); // most random segments do cross the kernel, so the check has teeth
}

TEST(CGFunctions, SegmentThroughTheWholeKernelGivesOneOverItsLength) {
    // Fact: in 1-D, a branch vector that spans the whole kernel support contributes
    // int_0^1 phi(z0 + s L) ds = (1/L) int phi dz = 1/L: the force is transmitted through every plane
    // it crosses. Exact up to round-off (1e-12 relative).
    for (const CGFunction& function : allKernels()) {
        const double c = cutoffOf(function);
        const double length = 5.0 * c;
        const Vec3 start(0.0, 0.0, -2.0 * c);
        const Vec3 end(0.0, 0.0, 3.0 * c);
        EXPECT_NEAR(lineIntegralOf(function, start, end, 1) * length, 1.0, 1e-12) << describe(function);
    }
}

TEST(CGFunctions, PointLikeSegmentIsTheValueTimesTheInterval) {
    // Fact: a segment of zero length is the kernel's value at that point times the s-interval.
    for (const CGFunction& function : allKernels()) {
        const Vec3 p = 0.3 * cutoffOf(function) * Vec3(1.0, -0.5, 0.2);
        EXPECT_DOUBLE_EQ(lineIntegralOf(function, p, p, 3, 0.1, 0.9), 0.8 * valueOf(function, p, 3));
    }
}

TEST(CGFunctions, BadParametersAreRefused) {
    EXPECT_THROW(GaussianFunction(0.0), std::invalid_argument);
    EXPECT_THROW(LucyFunction(-1.0), std::invalid_argument);
    EXPECT_THROW(HeavisideFunction(std::nan("")), std::invalid_argument);
    EXPECT_THROW(valueOf(GaussianFunction(1.0), Vec3::Zero(), 4), std::invalid_argument);
}
