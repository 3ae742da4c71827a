#pragma once
/// \file CacheLineArray.h
/// A std::vector whose storage starts on a cache line (64 bytes) and is followed by 2 KiB that
/// nothing else uses. The hot loops stream the particle arrays and the pair list; with the heap's
/// 16-byte alignment, where a small array (a bed of a few thousand grains) starts within its line
/// depends on every allocation made before it, and a shift by 32 bytes made single steps 5-8 %
/// slower (PerformanceLog.md, seventh session). Starting each array on a line fixes the pattern of
/// the 24-byte elements across lines whatever came before. The gap after it: a core that walks up
/// to an array's end fetches up to a kilobyte beyond it (its hardware prefetchers), and where the
/// next array started there, in a two-thread step the upper range's core took the first lines of
/// the lower range's next array from the other core at every walk, which then had to fetch them
/// back: 1-2 us of a 74 us step with the AMD EPYC's cores far apart (PerformanceLog.md,
/// nineteenth session; `range-boundary-benchmark` measures the same within one array). The
/// arithmetic is the same, and so are the bits.

#include <cstddef>
#include <limits>
#include <new>
#include <vector>

namespace janssen {

/// The allocator of CacheLineArray: operator new with 64-byte alignment, and `trailingGap` bytes
/// more than asked for.
template <class T>
struct CacheLineAllocator {
    using value_type = T;                            ///< the element type
    static constexpr std::size_t alignment = 64;     ///< bytes: one cache line
    static constexpr std::size_t trailingGap = 2048; ///< bytes after the elements (see the file comment)

    CacheLineAllocator() = default;
    /// Any element type's allocator is interchangeable with this one (it holds no state).
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}

    /// Room for `count` elements, starting on a cache line, and the trailing gap; throws
    /// std::bad_alloc if there is none.
    T* allocate(std::size_t count) {
        if (count > (std::numeric_limits<std::size_t>::max() - trailingGap) / sizeof(T)) {
            throw std::bad_array_new_length();
        }
        return static_cast<T*>(::operator new (count * sizeof(T) + trailingGap, std::align_val_t{alignment}));
    }
    /// Gives back what allocate returned.
    void deallocate(T* pointer, std::size_t) noexcept {
        ::operator delete (pointer, std::align_val_t{alignment});
    }

    /// Always equal: memory from one may be given back through another.
    template <class U>
    bool operator==(const CacheLineAllocator<U>&) const noexcept {
        return true;
    }
    /// Never unequal (see operator==).
    template <class U>
    bool operator!=(const CacheLineAllocator<U>&) const noexcept {
        return false;
    }
};

/// A contiguous array that starts on a cache line (see the file comment).
template <class T>
using CacheLineArray = std::vector<T, CacheLineAllocator<T>>;

} // namespace janssen
