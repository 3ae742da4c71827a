#pragma once
// Bit-for-bit comparison of two arrays, for the tests that hold a result to the bits (the parallel
// loops and the fused moves must give the serial ones' exactly, a restart file the state it saved;
// the sign of a zero counts).

#include <cstddef>
#include <cstring>

namespace janssen {

/// True if the two arrays (anything with size() and operator[]: a particle array, whose gap is
/// not compared, or a std::vector) hold the same elements, bit for bit.
template <class Array>
bool sameBits(const Array& a, const Array& b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::memcmp(&a[i], &b[i], sizeof(a[i])) != 0) {
            return false;
        }
    }
    return true;
}

} // namespace janssen
