#pragma once
/// \file DisplacementBound.h
/// An upper bound on how far any particle has moved since the neighbour lists were built, grown
/// step by step from the particles' largest speed. While it stays below what would make the lists
/// stale, the exact displacements need not be measured: the time loop then does not read the
/// positions at the build (24 bytes per particle and step, from main memory in a wide bed). Once
/// it would make them stale, the caller measures the displacements exactly and decides on those,
/// so the lists are rebuilt at exactly the steps the exact measurement alone would choose
/// (PerformanceLog.md, sixth session).

#include <cmath>
#include <limits>

namespace janssen {

/// The bound itself: the largest displacement measured at its last reset, plus every drift since
/// at the largest speed of that drift, plus margins for rounding.
class DisplacementBound {
public:
    /// Starts again from a measured largest squared displacement (zero right after a build).
    /// `driftRounding` is what the rounding of one drift x + dt v may add to a particle's
    /// displacement beyond dt |v| (a few units in the last place of its coordinates).
    void reset(double measuredMaxSquared, double driftRounding) {
        driftRounding_ = driftRounding;
        // The measured value is itself rounded: a relative margin far above its few ulps.
        metres_ = std::sqrt(measuredMaxSquared) * (1.0 + relativeMargin) + driftRounding_;
    }
    /// Adds one drift of the particles whose largest half-step speed squared was `maxSpeedSquared`
    /// (no particle moved further than dt times that speed, up to the drift's rounding).
    void grow(double maxSpeedSquared, double timeStep) {
        metres_ += timeStep * std::sqrt(maxSpeedSquared) * (1.0 + relativeMargin) + driftRounding_;
    }
    /// The bound on the largest squared displacement [m^2]; infinite before the first reset.
    double squared() const { return metres_ * metres_; }

private:
    /// Covers the rounding of the speeds, of dt v and of the measurement, each a few 1e-16.
    static constexpr double relativeMargin = 1e-9;
    double metres_ = std::numeric_limits<double>::infinity();
    double driftRounding_ = 0.0;
};

} // namespace janssen
