#pragma once
/// \file WallClock.h
/// The clock the force loops time their work with (the range balancer, the pair-loop chooser).

#include <chrono>

namespace janssen {

/// Seconds on a steady clock, from an arbitrary start.
inline double wallClockSeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

} // namespace janssen
