#pragma once
/// \file TimeAveraging.h
/// Averages CG snapshots over time, to measure a steady state from many snapshots:
///
///     TimeAverage<CGFieldGrid> steady(TimeWindow{0.5, 1.0});
///     // in writeOutput():
///     if (steady.accepts(time())) steady.add(cg.evaluate(*this), time());
///     // at the end:
///     CGFieldGrid fields = steady.average();
///
/// The average is the weighted mean sum_s w_s F_s / sum_s w_s over the snapshots s. Without
/// smoothing every snapshot in the window [begin, end] has w_s = 1. With TimeSmoothing the weights
/// are a 1-D CG kernel in time, w_s = psi(t_s - centre), so the result is the field at time `centre`
/// smoothed over the kernel's width; dividing by the summed weights keeps a constant field constant
/// whatever the sampling.
///
/// Only linear sums are averaged (see CGFields.h): velocity and kinetic stress are derived from the
/// averaged sums, so the kinetic stress of an average measures the velocity fluctuations about the
/// time-averaged velocity, temporal fluctuations included.

#include "CG/CGFunctions.h"

#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>

namespace janssen {

/// The closed time interval [begin, end] in which snapshots count; unbounded by default.
struct TimeWindow {
    /// The window's start [s].
    double begin = -std::numeric_limits<double>::infinity();
    /// The window's end [s].
    double end = std::numeric_limits<double>::infinity();
    /// True if begin <= time <= end.
    bool contains(double time) const { return time >= begin && time <= end; }
};

/// Weights from a kernel in time: w = psi(t - centre), with psi's width in seconds.
struct TimeSmoothing {
    /// The time the smoothed field describes [s].
    double centre = 0.0;
    /// The kernel in time, used as a 1-D kernel; its width is in seconds.
    CGFunction function = GaussianFunction(1.0);
};

/// Fields is any copyable type with addScaled(const Fields&, double) and scale(double), e.g.
/// CGFieldGrid. If it has the members time, firstTime, lastTime and samples, average() fills them in.
template <class Fields>
class TimeAverage {
public:
    /// An unweighted average of the snapshots inside `window`.
    explicit TimeAverage(TimeWindow window = {}) : window_(window) {}
    /// An average weighted by the kernel of `smoothing`, of the snapshots inside `window`.
    TimeAverage(TimeWindow window, TimeSmoothing smoothing)
        : window_(window), smoothing_(std::move(smoothing)) {}

    /// The weight a snapshot at this time would get (zero outside the window or the kernel).
    double weight(double time) const {
        if (!window_.contains(time)) {
            return 0.0;
        }
        return smoothing_ ? valueOf(smoothing_->function, Vec3(time - smoothing_->centre, 0.0, 0.0), 1) : 1.0;
    }
    /// True if a snapshot at this time would count: ask before paying for the evaluation.
    bool accepts(double time) const { return weight(time) > 0.0; }

    /// Adds a snapshot taken at `time`; returns false (and ignores it) if its weight is zero.
    bool add(const Fields& snapshot, double time) {
        const double w = weight(time);
        if (!(w > 0.0)) {
            return false;
        }
        if (!sum_) {
            sum_ = snapshot;
            sum_->scale(w);
            firstTime_ = time;
        } else {
            sum_->addScaled(snapshot, w);
        }
        lastTime_ = time;
        totalWeight_ += w;
        weightedTime_ += w * time;
        ++samples_;
        return true;
    }

    /// The number of snapshots added.
    std::size_t sampleCount() const { return samples_; }
    /// True before the first snapshot.
    bool empty() const { return samples_ == 0; }
    /// The sum of the snapshots' weights.
    double totalWeight() const { return totalWeight_; }
    /// The weighted mean time of the snapshots (zero before the first).
    double meanTime() const { return totalWeight_ > 0.0 ? weightedTime_ / totalWeight_ : 0.0; }
    /// The time of the first snapshot added [s].
    double firstTime() const { return firstTime_; }
    /// The time of the latest snapshot added [s].
    double lastTime() const { return lastTime_; }

    /// The weighted mean of the snapshots added so far. Throws std::logic_error if there are none.
    Fields average() const {
        if (!sum_) {
            throw std::logic_error("time average: no snapshot was taken inside the time window");
        }
        Fields mean = *sum_;
        mean.scale(1.0 / totalWeight_);
        if constexpr (requires {
                          mean.time;
                          mean.firstTime;
                          mean.lastTime;
                          mean.samples;
                      }) {
            mean.time = meanTime();
            mean.firstTime = firstTime_;
            mean.lastTime = lastTime_;
            mean.samples = samples_;
        }
        return mean;
    }

    /// Forgets every snapshot; window and smoothing stay.
    void clear() {
        sum_.reset();
        totalWeight_ = weightedTime_ = 0.0;
        samples_ = 0;
    }

private:
    TimeWindow window_;
    std::optional<TimeSmoothing> smoothing_;
    std::optional<Fields> sum_;
    double totalWeight_ = 0.0;
    double weightedTime_ = 0.0;
    double firstTime_ = 0.0;
    double lastTime_ = 0.0;
    std::size_t samples_ = 0;
};

} // namespace janssen
