#pragma once
/// \file RandomGenerator.h
/// A seeded, serialisable random number generator. The uniform deviates are computed from the raw
/// 64-bit engine output here rather than by std::uniform_real_distribution, whose algorithm the
/// C++ standard leaves to the library: the same seed gives the same particles on every platform.

#include <cstdint>
#include <random>
#include <string>

namespace janssen {

/// The project's seeded random generator: a 64-bit Mersenne Twister with platform-independent
/// deviates (see the file comment).
class RandomGenerator {
public:
    /// A generator started from `seed`.
    explicit RandomGenerator(std::uint64_t seed = 5489u) : engine_(seed) {}

    /// Uniform deviate in [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    /// Uniform deviate in [low, high).
    double uniform(double low, double high) { return low + (high - low) * uniform01(); }

    /// The complete engine state as text, for restart files.
    std::string state() const;
    /// Restores a state written by state(); throws std::invalid_argument if it cannot be parsed.
    void setState(const std::string& state);

private:
    std::mt19937_64 engine_;
};

} // namespace janssen
