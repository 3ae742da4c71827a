#pragma once
/// \file PairedChunkOrder.h
/// The order in which paired steps take a range's chunks, on one thread (PairedSteps.cpp) and on
/// two (PairedStepsOnTwoThreads.cpp): chunk c of the first step, then chunk c - lag of the second,
/// lag chunks covering the lists' reach. A row adds forces only to its own particle and to partners
/// at most the reach above it, so once the first step has finished chunk c, every particle the
/// second step's chunk c - lag touches has its first step done, and no later row of the first
/// step reads it.

#include <algorithm>
#include <cstdint>

namespace janssen {

/// Chunks of the lists' reach, rounded up, at least one: how far the second step trails.
inline std::int64_t pairedStepsLag(std::int64_t longestReach, std::int64_t chunk) {
    return std::max<std::int64_t>(1, (longestReach + chunk - 1) / chunk);
}

/// Calls visit(step, chunk) for the `chunks` chunks of both steps (step 0 or 1, chunk from 0) in
/// the paired order, the second step `lag` chunks behind the first.
template <class Visit>
void forEachChunkOfPairedSteps(std::int64_t chunks, std::int64_t lag, Visit&& visit) {
    for (std::int64_t c = 0; c < chunks + lag; ++c) {
        for (int step = 0; step < 2; ++step) {
            const std::int64_t chunk = c - step * lag;
            if (chunk >= 0 && chunk < chunks) {
                visit(step, chunk);
            }
        }
    }
}

} // namespace janssen
