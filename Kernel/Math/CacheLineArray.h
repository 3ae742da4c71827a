#pragma once
/// \file CacheLineArray.h
/// A std::vector whose storage starts on a cache line (64 bytes). The hot loops stream the particle
/// arrays and the pair list; with the heap's 16-byte alignment, where a small array (a bed of a few
/// thousand grains) starts within its line depends on every allocation made before it, and a
/// shift by 32 bytes made single steps 5-8 % slower (PerformanceLog.md, seventh session). Starting
/// each array on a line fixes the pattern of the 24-byte elements across lines whatever came
/// before. The arithmetic is the same, and so are the bits.

#include <cstddef>
#include <new>
#include <vector>

namespace janssen {

/// The allocator of CacheLineArray: operator new with 64-byte alignment.
template <class T>
struct CacheLineAllocator {
    using value_type = T;                        ///< the element type
    static constexpr std::size_t alignment = 64; ///< bytes: one cache line

    CacheLineAllocator() = default;
    /// Any element type's allocator is interchangeable with this one (it holds no state).
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}

    /// Room for `count` elements, starting on a cache line; throws std::bad_alloc if there is none.
    T* allocate(std::size_t count) {
        return static_cast<T*>(::operator new (count * sizeof(T), std::align_val_t{alignment}));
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
