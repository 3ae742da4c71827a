#include "Interactions/ThreadRangeBalancer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace janssen {

void ThreadRangeBalancer::reset(unsigned teams) {
    shares_.assign(teams, 1.0 / teams);
    samples_.assign(teams, WindowSamples{});
    resizeSamples();
    speed_.assign(teams, 0.0);
    steps_ = 0;
}

void ThreadRangeBalancer::resizeSamples() {
    constexpr std::size_t lineOfDoubles = 64 / sizeof(double);
    for (WindowSamples& samples : samples_) {
        samples.speed.assign(window_ + lineOfDoubles, 0.0);
        samples.count = 0;
    }
}

void ThreadRangeBalancer::setWindow(unsigned steps) {
    if (steps < 1 || steps > maxWindow) {
        throw std::invalid_argument("thread balancer: the window must be 1 to " + std::to_string(maxWindow) +
                                    " steps, got " + std::to_string(steps));
    }
    window_ = steps;
    steps_ = 0;
    resizeSamples();
}

const std::vector<std::int64_t>& ThreadRangeBalancer::ranges(std::size_t particleCount, unsigned teams) {
    teams = std::max(teams, 1U);
    if (shares_.size() != teams) {
        reset(teams);
        fixed_ = false;
    }
    const auto n = static_cast<std::int64_t>(particleCount);
    start_.resize(teams + 1);
    start_[0] = 0;
    double cumulative = 0.0;
    for (unsigned t = 1; t < teams; ++t) {
        cumulative += shares_[t - 1];
        const auto boundary =
            alignment * static_cast<std::int64_t>(std::llround(cumulative * static_cast<double>(n) /
                                                               static_cast<double>(alignment)));
        start_[t] = std::clamp(boundary, start_[t - 1], n);
    }
    start_[teams] = n;
    return start_;
}

void ThreadRangeBalancer::record(unsigned team, double seconds) {
    if (team >= samples_.size() || team + 1 >= start_.size()) {
        return;
    }
    WindowSamples& samples = samples_[team];
    const double busy = seconds + samples.otherSeconds;
    samples.otherSeconds = 0.0;
    const auto particles = static_cast<double>(start_[team + 1] - start_[team]);
    // An empty range or a step too short for the clock measures nothing.
    if (particles > 0.0 && busy > 0.0 && samples.count < window_) {
        samples.speed[samples.count++] = particles / busy;
    }
}

void ThreadRangeBalancer::endStep() {
    if (fixed_ || ++steps_ < window_) {
        return;
    }
    const std::size_t teams = shares_.size();
    bool measured = true;
    for (std::size_t t = 0; t < teams; ++t) {
        WindowSamples& samples = samples_[t];
        measured = measured && samples.count > 0;
        if (measured) {
            // The median (the upper one of an even count): nth_element may reorder the samples,
            // which are dropped below anyway.
            const auto middle = samples.speed.begin() + samples.count / 2;
            std::nth_element(samples.speed.begin(), middle, samples.speed.begin() + samples.count);
            speed_[t] = *middle;
        }
    }
    if (measured) {
        const double totalSpeed = std::accumulate(speed_.begin(), speed_.end(), 0.0);
        // Halfway to the measured speeds: one noisy window cannot swing the split far. No thread
        // drops below a tenth of an equal share, so that each keeps being measured.
        const double floor = 0.1 / static_cast<double>(teams);
        double sum = 0.0;
        for (std::size_t t = 0; t < teams; ++t) {
            shares_[t] = std::max(floor, 0.5 * (shares_[t] + speed_[t] / totalSpeed));
            sum += shares_[t];
        }
        for (double& share : shares_) {
            share /= sum;
        }
    }
    for (WindowSamples& samples : samples_) {
        samples.count = 0;
    }
    steps_ = 0;
}

void ThreadRangeBalancer::fixShares(std::vector<double> shares) {
    if (shares.empty()) {
        fixed_ = false;
        reset(static_cast<unsigned>(std::max<std::size_t>(shares_.size(), 1)));
        return;
    }
    const double sum = std::accumulate(shares.begin(), shares.end(), 0.0);
    const bool valid = std::all_of(shares.begin(), shares.end(), [](double s) { return s >= 0.0; });
    if (!valid || !(std::abs(sum - 1.0) < 1e-9)) {
        throw std::invalid_argument("thread shares must be non-negative and sum to 1");
    }
    reset(static_cast<unsigned>(shares.size()));
    shares_ = std::move(shares);
    fixed_ = true;
}

} // namespace janssen
