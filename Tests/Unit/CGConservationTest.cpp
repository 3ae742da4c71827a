// The CG particle fields conserve what they smear out: integrated over the CG domain, the density
// gives the total particle mass and the momentum density the total momentum, in every coordinate
// system (O, X, Y, Z, XY, XZ, YZ, XYZ) and for every kernel. The kinetic stress is the fluctuation
// about the CG velocity.

#include "CG/CoarseGraining.h"
#include "Particles/RandomInsertion.h"

#include <gtest/gtest.h>

#include <numbers>

using namespace janssen;

namespace {

const AxisAlignedBox cloudBox{Vec3(0.0, 0.0, 0.0), Vec3(0.03, 0.025, 0.05)};
constexpr double diameter = 5e-3;

/// 100 non-overlapping grains with random velocities of order 0.1 m/s. No contacts: the particle
/// fields alone are tested.
ParticleHandler randomCloud() {
    ParticleHandler particles;
    RandomGenerator random(7);
    RandomInsertionSettings settings;
    settings.count = 100;
    settings.meanDiameter = diameter;
    insertRandomSpheres(particles, cloudBox, settings, random);
    for (Vec3& v : particles.velocity) {
        v = Vec3(random.uniform(-0.1, 0.1), random.uniform(-0.1, 0.1), random.uniform(-0.3, 0.1));
    }
    return particles;
}

/// The cloud's box, extended by `margin` in the resolved directions so that every kernel lies
/// wholly inside the domain (in averaged directions the box itself, which holds every centre).
AxisAlignedBox domainFor(CGCoordinates coordinates, double margin) {
    AxisAlignedBox domain = cloudBox;
    const auto resolved = resolvedDirections(coordinates);
    for (int k = 0; k < 3; ++k) {
        if (resolved[static_cast<std::size_t>(k)]) {
            domain.min[k] -= margin;
            domain.max[k] += margin;
        }
    }
    return domain;
}

struct KernelCase {
    CGFunction function;
    double spacing;   ///< grid spacing in resolved directions
    double tolerance; ///< relative quadrature error allowed (see the test's comment)
    bool upToThreeDimensions;
};

std::vector<KernelCase> kernelCases() {
    const double w = 0.5 * diameter;
    return {
        // Gaussian, h = w/10: the 1.1 % jump at the cutoff aliases at order 1.4e-3 h/w = 1.4e-4 per
        // resolved direction: tolerance 5e-4. Not run in 3-D, where this spacing is too costly.
        {GaussianFunction(w), 0.1 * w, 5e-4, false},
        // Lucy, c = 3w, h = c/4: its third derivative jumps at r = 0 and r = c, so the midpoint rule
        // errs by at most 0.25 (h/c)^4 = 1e-3 per grain and direction (random grain positions
        // average this down by 1-2 orders): tolerance 1e-3.
        {LucyFunction(3.0 * w), 0.75 * w, 1e-3, true},
        // Heaviside bins of width 2h = spacing: each centre falls in exactly one bin: exact (1e-12).
        {HeavisideFunction(0.5 * w), w, 1e-12, true},
    };
}

const CGCoordinates allCoordinates[] = {CGCoordinates::O,  CGCoordinates::X,  CGCoordinates::Y,
                                        CGCoordinates::Z,  CGCoordinates::XY, CGCoordinates::XZ,
                                        CGCoordinates::YZ, CGCoordinates::XYZ};

} // namespace

TEST(CGConservation, DensityIntegratesToTheTotalMass) {
    // Fact: int rho dV = sum_i m_i phi integrated = sum_i m_i, because each kernel has unit integral
    // and lies wholly in the domain. Tolerances are the grid-quadrature errors of each kernel.
    const ParticleHandler particles = randomCloud();
    const double mass = particles.totalMass();
    for (const KernelCase& kernel : kernelCases()) {
        for (CGCoordinates coordinates : allCoordinates) {
            if (resolvedDimensionCount(coordinates) == 3 && !kernel.upToThreeDimensions) {
                continue;
            }
            const double margin =
                kernel.spacing * std::ceil(cutoffOf(kernel.function) / kernel.spacing + 1.0);
            const CoarseGraining cg(
                CGGrid::withSpacing(coordinates, domainFor(coordinates, margin), kernel.spacing),
                kernel.function);
            const CGFields total = cg.evaluateParticles(0.0, particles).integral();
            EXPECT_NEAR(total.density / mass, 1.0, kernel.tolerance)
                << describe(kernel.function) << ", coordinates " << coordinatesName(coordinates);
            // The solid volume likewise: int nu dV = sum_i V_i.
            double volume = 0.0;
            for (double r : particles.radius) {
                volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
            }
            EXPECT_NEAR(total.volumeFraction / volume, 1.0, kernel.tolerance);
        }
    }
}

TEST(CGConservation, MomentumIntegratesToTheTotalMomentum) {
    // Fact: int rho V dV = sum_i m_i v_i, with the same quadrature tolerances (relative to
    // sum_i m_i |v_i|, the scale of the sum).
    const ParticleHandler particles = randomCloud();
    const Vec3 momentum = particles.totalMomentum();
    double scale = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        scale += particles.mass[i] * particles.velocity[i].norm();
    }
    for (const KernelCase& kernel : kernelCases()) {
        for (CGCoordinates coordinates : allCoordinates) {
            if (resolvedDimensionCount(coordinates) == 3 && !kernel.upToThreeDimensions) {
                continue;
            }
            const double margin =
                kernel.spacing * std::ceil(cutoffOf(kernel.function) / kernel.spacing + 1.0);
            const CoarseGraining cg(
                CGGrid::withSpacing(coordinates, domainFor(coordinates, margin), kernel.spacing),
                kernel.function);
            const CGFields total = cg.evaluateParticles(0.0, particles).integral();
            EXPECT_LT((total.momentum - momentum).norm() / scale, kernel.tolerance)
                << describe(kernel.function) << ", coordinates " << coordinatesName(coordinates);
        }
    }
}

TEST(CGConservation, AveragedDirectionsCountOnlyParticlesInsideTheDomain) {
    // Fact: along an averaged direction the kernel is 1/L inside the domain and zero outside, so the
    // O-coordinate density is (mass of the centres inside) / (domain volume). Exact.
    const ParticleHandler particles = randomCloud();
    AxisAlignedBox lowerHalf = cloudBox;
    lowerHalf.max.z() = 0.5 * (cloudBox.min.z() + cloudBox.max.z());
    double massInside = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        massInside += lowerHalf.contains(particles.position[i]) ? particles.mass[i] : 0.0;
    }
    const CoarseGraining cg(CGGrid(CGCoordinates::O, lowerHalf, {1, 1, 1}), GaussianFunction(1e-3));
    const CGFieldGrid fields = cg.evaluateParticles(0.0, particles);
    ASSERT_EQ(fields.size(), 1u);
    EXPECT_NEAR(fields[0].density, massInside / lowerHalf.volume(), 1e-12 * massInside / lowerHalf.volume());
}

TEST(CGConservation, KineticStressIsTheFluctuationAboutTheCGVelocity) {
    // Fact 1: grains that all move with the same velocity have no kinetic stress (v' = 0), whatever
    // the kernel overlap; round-off relative to rho v^2 is below 1e-12.
    ParticleHandler particles = randomCloud();
    const Vec3 drift(0.3, -0.2, 0.5);
    for (Vec3& v : particles.velocity) {
        v = drift;
    }
    const CoarseGraining profile(CGGrid(CGCoordinates::Z, cloudBox, {1, 1, 40}), LucyFunction(5e-3));
    const CGFieldGrid fields = profile.evaluateParticles(0.0, particles);
    for (std::size_t j = 0; j < fields.size(); ++j) {
        const double scale = fields[j].density * drift.squaredNorm();
        EXPECT_LE(fields[j].kineticStress().cwiseAbs().maxCoeff(), 1e-12 * scale + 1e-300);
        if (fields[j].density > 0.0) {
            EXPECT_LT((fields[j].velocity() - drift).norm(), 1e-12);
        }
    }
    // Fact 2: over all space (O) two equal grains moving at +-u have V = 0 and sigma^k = 2 m u u / V.
    ParticleHandler pair;
    const Vec3 u(0.1, 0.0, 0.2);
    pair.add(Vec3(0.01, 0.01, 0.01), 2.5e-3, 0, 2500.0, u);
    pair.add(Vec3(0.02, 0.01, 0.01), 2.5e-3, 0, 2500.0, -u);
    const AxisAlignedBox box{Vec3::Zero(), Vec3(0.03, 0.02, 0.02)};
    const CGFieldGrid all = CoarseGraining(CGGrid(CGCoordinates::O, box, {1, 1, 1}), GaussianFunction(1e-3))
                                .evaluateParticles(0.0, pair);
    const Matrix3 expected = 2.0 * pair.mass[0] * u * u.transpose() / box.volume();
    EXPECT_LT((all[0].kineticStress() - expected).norm(), 1e-12 * expected.norm());
    EXPECT_LT(all[0].velocity().norm(), 1e-15);
}

TEST(CGConservation, GridGeometry) {
    // Fact: points are cell-centred and numbered x fastest; pointsBetween finds exactly the points
    // inside an interval.
    const CGGrid grid(CGCoordinates::XZ, {Vec3(0, 0, 0), Vec3(1.0, 2.0, 4.0)}, {4, 9, 8});
    EXPECT_EQ(grid.counts()[1], 1u); // y is averaged: one point whatever was asked
    EXPECT_EQ(grid.size(), 32u);
    EXPECT_DOUBLE_EQ(grid.point(0).x(), 0.125);
    EXPECT_DOUBLE_EQ(grid.point(0).y(), 1.0);
    EXPECT_DOUBLE_EQ(grid.point(grid.index(1, 0, 2)).z(), 1.25);
    EXPECT_DOUBLE_EQ(grid.cellVolume(), 0.25 * 2.0 * 0.5);
    const auto range = grid.pointsBetween(2, 0.7, 2.3);
    EXPECT_EQ(range.first, 1u);
    EXPECT_EQ(range.last, 4u);
    EXPECT_TRUE(grid.pointsBetween(2, 4.5, 5.0).empty());
    EXPECT_THROW(CGGrid(CGCoordinates::Z, {Vec3(0, 0, 0), Vec3(1, 0, 1)}, {1, 1, 5}), std::invalid_argument);
}
