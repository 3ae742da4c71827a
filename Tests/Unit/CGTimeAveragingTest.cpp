// Time averaging of CG fields (Kernel/CG/TimeAveraging.h): snapshots inside the window average
// with equal weights, snapshots outside are ignored, and time smoothing weights them with a kernel
// in time, normalised by the summed weights.

#include "CG/CoarseGraining.h"
#include "CG/TimeAveraging.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace janssen;

namespace {

const AxisAlignedBox box{Vec3::Zero(), Vec3(0.02, 0.02, 0.02)};

/// One grain at the box centre moving at speed u along x: its O-coordinate fields are
/// rho = m / V, momentum = m u / V, momentum flux xx = m u^2 / V.
CGFieldGrid snapshot(double u, double time) {
    ParticleHandler particles;
    particles.add(Vec3(0.01, 0.01, 0.01), 2.5e-3, 0, 2500.0, Vec3(u, 0.0, 0.0));
    const CoarseGraining cg(CGGrid(CGCoordinates::O, box, {1, 1, 1}), GaussianFunction(1e-3));
    return cg.evaluateParticles(time, particles);
}

double grainMass() {
    return 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(2.5e-3, 3);
}

} // namespace

TEST(CGTimeAveraging, WindowAveragesWithEqualWeights) {
    // Fact: the average of snapshots at u = 1, 2, 3 m/s inside [1, 3] s is u = 2 m/s; the one at
    // t = 5 s lies outside and is ignored. The kinetic stress of the average is the temporal
    // fluctuation about the mean velocity: m <(u - 2)^2> / V = m (2/3) / V. Exact up to round-off.
    TimeAverage<CGFieldGrid> average(TimeWindow{1.0, 3.0});
    EXPECT_FALSE(average.accepts(0.5));
    EXPECT_TRUE(average.add(snapshot(1.0, 1.0), 1.0));
    EXPECT_TRUE(average.add(snapshot(2.0, 2.0), 2.0));
    EXPECT_TRUE(average.add(snapshot(3.0, 3.0), 3.0));
    EXPECT_FALSE(average.add(snapshot(100.0, 5.0), 5.0));
    const CGFieldGrid mean = average.average();
    EXPECT_EQ(mean.samples, 3u);
    EXPECT_DOUBLE_EQ(mean.time, 2.0);
    EXPECT_DOUBLE_EQ(mean.firstTime, 1.0);
    EXPECT_DOUBLE_EQ(mean.lastTime, 3.0);
    const double m = grainMass();
    EXPECT_NEAR(mean[0].velocity().x(), 2.0, 1e-12);
    EXPECT_NEAR(mean[0].density, m / box.volume(), 1e-12 * m / box.volume());
    EXPECT_NEAR(mean[0].kineticStress()(0, 0), m * (2.0 / 3.0) / box.volume(), 1e-9 * m / box.volume());
}

TEST(CGTimeAveraging, SmoothingWeightsSnapshotsWithAKernelInTime) {
    // Fact: with a Gaussian of width 1 s centred at t = 0, snapshots at t = 0 and t = 1 s have weights
    // 1 and exp(-1/2); the smoothed velocity is their weighted mean. Exact up to round-off.
    TimeAverage<CGFieldGrid> smoothed(TimeWindow{}, TimeSmoothing{0.0, GaussianFunction(1.0)});
    smoothed.add(snapshot(1.0, 0.0), 0.0);
    smoothed.add(snapshot(4.0, 1.0), 1.0);
    EXPECT_FALSE(smoothed.accepts(3.5)); // beyond the 3 s cutoff
    const double w = std::exp(-0.5);
    EXPECT_NEAR(smoothed.average()[0].velocity().x(), (1.0 + 4.0 * w) / (1.0 + w), 1e-12);
}

TEST(CGTimeAveraging, EmptyAverageIsAnError) {
    TimeAverage<CGFieldGrid> average(TimeWindow{1.0, 2.0});
    EXPECT_THROW(average.average(), std::logic_error);
}
