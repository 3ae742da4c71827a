#pragma once
// Bit-for-bit comparison of two particle arrays, for the tests that hold a result to the bits
// (the parallel loops and the fused moves must give the serial ones' exactly).

#include "Math/GappedArray.h"

#include <cstring>

namespace janssen {

/// True if the two arrays hold the same elements, bit for bit (a gap, if open, is not compared).
template <class T, std::size_t GapElements>
bool sameBits(const GappedArray<T, GapElements>& a, const GappedArray<T, GapElements>& b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) {
            return false;
        }
    }
    return true;
}

} // namespace janssen
