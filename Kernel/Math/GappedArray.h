#pragma once
/// \file GappedArray.h
/// An array (the particle arrays, the walls' block sums) that can leave unused memory at one
/// index: the boundary between two threads' particle ranges. A core that walks its range up to the boundary
/// fetches a kilobyte or so beyond it (its hardware prefetchers); where the other thread's range begins
/// there, that thread must take those lines back across the machine at every walk, at 1-1.5 us per walk with
/// the AMD EPYC's cores far apart (`range-boundary-benchmark`; PerformanceLog.md, nineteenth and twentieth
/// sessions). With the gap the particles keep their numbers; only where each is stored changes.
///
/// Element i is stored at index i below the split, at i + GapElements from the split on while the
/// gap is open. Indexing maps every access; the hot loops instead take a pointer for one side of
/// the split (segment, Particles/ParticleSide.h) and index it with particle numbers: mapping every
/// index in them cost one thread 1-2 % and two threads 2-3 % (PerformanceLog.md, twentieth session).

#include "Math/CacheLineArray.h"

#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace janssen {

/// Elements of unused storage in an open gap, by default: 3 KiB of Vec3, 1 KiB of doubles, more
/// than the prefetchers' reach past a walk's end (768 bytes left a third of the cost, 1032 none),
/// and a whole number of cache lines for every element size up to 24 bytes, so that the elements
/// after the gap keep the alignment they would have had without it.
inline constexpr std::size_t defaultGapElements = 128;

/// Where element i is stored (see the file comment).
struct GapIndexMap {
    std::size_t split = 0; ///< the first element after the gap
    std::size_t gap = 0;   ///< the gap's elements if it is open, else 0

    /// The storage index of element i.
    std::size_t operator()(std::size_t i) const { return i < split ? i : i + gap; }
};

/// An iterator over a GappedArray's elements in index order, the gap skipped: element access
/// through the array's indexing (the hot loops use segment or storage instead).
template <class Array, class Value>
class GappedArrayIterator {
public:
    using iterator_category = std::random_access_iterator_tag; ///< for the standard algorithms
    using value_type = std::remove_const_t<Value>;             ///< the element type
    using difference_type = std::ptrdiff_t;                    ///< a distance in elements
    using pointer = Value*;                                    ///< a pointer to an element
    using reference = Value&;                                  ///< an element

    /// An iterator that points nowhere.
    GappedArrayIterator() = default;
    /// Element `index` of `array`.
    GappedArrayIterator(Array* array, std::size_t index) : array_(array), index_(index) {}

    /// The element.
    reference operator*() const { return (*array_)[index_]; }
    /// The element's address.
    pointer operator->() const { return &(*array_)[index_]; }
    /// The element n further on.
    reference operator[](difference_type n) const { return (*array_)[offset(n)]; }
    /// The next element.
    GappedArrayIterator& operator++() {
        ++index_;
        return *this;
    }
    /// The next element; returns this one.
    GappedArrayIterator operator++(int) {
        GappedArrayIterator before = *this;
        ++index_;
        return before;
    }
    /// The element before.
    GappedArrayIterator& operator--() {
        --index_;
        return *this;
    }
    /// The element before; returns this one.
    GappedArrayIterator operator--(int) {
        GappedArrayIterator before = *this;
        --index_;
        return before;
    }
    /// n elements further on.
    GappedArrayIterator& operator+=(difference_type n) {
        index_ = offset(n);
        return *this;
    }
    /// n elements back.
    GappedArrayIterator& operator-=(difference_type n) { return *this += -n; }
    /// n elements on from `it`.
    friend GappedArrayIterator operator+(GappedArrayIterator it, difference_type n) { return it += n; }
    /// n elements on from `it`.
    friend GappedArrayIterator operator+(difference_type n, GappedArrayIterator it) { return it += n; }
    /// n elements back from `it`.
    friend GappedArrayIterator operator-(GappedArrayIterator it, difference_type n) { return it -= n; }
    /// The elements from b to a.
    friend difference_type operator-(const GappedArrayIterator& a, const GappedArrayIterator& b) {
        return static_cast<difference_type>(a.index_) - static_cast<difference_type>(b.index_);
    }
    /// The same element.
    friend bool operator==(const GappedArrayIterator& a, const GappedArrayIterator& b) {
        return a.index_ == b.index_;
    }
    /// Ordered by index.
    friend auto operator<=>(const GappedArrayIterator& a, const GappedArrayIterator& b) {
        return a.index_ <=> b.index_;
    }

private:
    std::size_t offset(difference_type n) const {
        return static_cast<std::size_t>(static_cast<difference_type>(index_) + n);
    }
    Array* array_ = nullptr;
    std::size_t index_ = 0;
};

/// A contiguous array with an optional gap of `GapElements` elements at one index (see the file
/// comment); their bytes should be a whole number of cache lines.
template <class T, std::size_t GapElements = defaultGapElements>
class GappedArray {
public:
    using value_type = T;                                                   ///< the element type
    using iterator = GappedArrayIterator<GappedArray, T>;                   ///< over the elements
    using const_iterator = GappedArrayIterator<const GappedArray, const T>; ///< over the elements

    /// No element.
    GappedArray() = default;
    /// `count` value-initialised elements, no gap.
    explicit GappedArray(std::size_t count) : storage_(count), size_(count) {}

    /// The number of elements (the gap not counted).
    std::size_t size() const { return size_; }
    /// True if there is no element.
    bool empty() const { return size_ == 0; }

    /// Element i.
    T& operator[](std::size_t i) { return storage_[map_(i)]; }
    /// Element i.
    const T& operator[](std::size_t i) const { return storage_[map_(i)]; }

    /// The first element.
    iterator begin() { return iterator(this, 0); }
    /// Past the last element.
    iterator end() { return iterator(this, size_); }
    /// The first element.
    const_iterator begin() const { return const_iterator(this, 0); }
    /// Past the last element.
    const_iterator end() const { return const_iterator(this, size_); }

    /// Element-wise equality (gaps ignored).
    friend bool operator==(const GappedArray& a, const GappedArray& b) {
        return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
    }

    /// True if the gap is open.
    bool gapOpen() const { return map_.gap != 0; }
    /// The first element after the gap (size() while it is closed).
    std::size_t split() const { return gapOpen() ? map_.split : size_; }

    /// The storage's start (element i is there while the gap is closed, or below the split).
    T* storage() { return storage_.data(); }
    /// The storage's start (element i is there while the gap is closed, or below the split).
    const T* storage() const { return storage_.data(); }

    /// A pointer p with p[i] = element i for every i in [begin, end), which must lie on one side
    /// of the split; throws std::logic_error if it does not (a loop that would read the gap).
    T* segment(std::size_t begin, std::size_t end) { return storage_.data() + segmentOffset(begin, end); }
    /// A pointer p with p[i] = element i for every i in [begin, end) (see above).
    const T* segment(std::size_t begin, std::size_t end) const {
        return storage_.data() + segmentOffset(begin, end);
    }

    /// Opens the gap before element `split` (in [0, size()]; size() closes it), moving the elements
    /// between the old split and the new one across it. Element values do not change.
    void moveGapTo(std::size_t split) {
        if (split > size_) {
            throw std::out_of_range("GappedArray: split " + std::to_string(split) + " beyond the size " +
                                    std::to_string(size_));
        }
        if (split == size_) {
            closeGap();
            return;
        }
        if (!gapOpen()) {
            storage_.reserve(size_ + GapElements); // exactly: a resize alone could double the capacity
            storage_.resize(size_ + GapElements);
            std::move_backward(storage_.begin() + static_cast<std::ptrdiff_t>(split),
                               storage_.begin() + static_cast<std::ptrdiff_t>(size_), storage_.end());
        } else if (split < map_.split) {
            // [split, old split) moves up across the gap.
            std::move_backward(storage_.begin() + static_cast<std::ptrdiff_t>(split),
                               storage_.begin() + static_cast<std::ptrdiff_t>(map_.split),
                               storage_.begin() + static_cast<std::ptrdiff_t>(map_.split + GapElements));
        } else if (split > map_.split) {
            // [old split, split) moves down across the gap.
            std::move(storage_.begin() + static_cast<std::ptrdiff_t>(map_.split + GapElements),
                      storage_.begin() + static_cast<std::ptrdiff_t>(split + GapElements),
                      storage_.begin() + static_cast<std::ptrdiff_t>(map_.split));
        }
        map_ = GapIndexMap{split, GapElements};
    }
    /// Closes the gap (the elements after it move down).
    void closeGap() {
        if (!gapOpen()) {
            return;
        }
        std::move(storage_.begin() + static_cast<std::ptrdiff_t>(map_.split + GapElements), storage_.end(),
                  storage_.begin() + static_cast<std::ptrdiff_t>(map_.split));
        storage_.resize(size_);
        map_ = GapIndexMap{};
    }

    // The changes of size close the gap first (a resize to the same size changes nothing).
    /// Appends an element.
    void push_back(const T& value) {
        closeGap();
        storage_.push_back(value);
        ++size_;
    }
    /// `count` elements: those kept keep their values, new ones are value-initialised.
    void resize(std::size_t count) {
        if (count == size_) {
            return; // the gap stays where it is
        }
        closeGap();
        storage_.resize(count);
        size_ = count;
    }
    /// No element.
    void clear() {
        closeGap();
        storage_.clear();
        size_ = 0;
    }
    /// Room for `count` elements and the gap.
    void reserve(std::size_t count) { storage_.reserve(count + GapElements); }
    /// Exchanges the contents, gaps included.
    void swap(GappedArray& other) noexcept {
        storage_.swap(other.storage_);
        std::swap(size_, other.size_);
        std::swap(map_, other.map_);
    }
    /// The bytes the elements and an open gap take.
    std::size_t storedBytes() const { return storage_.size() * sizeof(T); }
    /// The bytes the storage holds (its capacity, the gap included).
    std::size_t capacityBytes() const { return storage_.capacity() * sizeof(T); }

private:
    std::size_t segmentOffset(std::size_t begin, std::size_t end) const {
        if (!gapOpen() || end <= map_.split) {
            return 0;
        }
        if (begin < map_.split) {
            throw std::logic_error("GappedArray: the range [" + std::to_string(begin) + ", " +
                                   std::to_string(end) + ") straddles the gap at " +
                                   std::to_string(map_.split));
        }
        return GapElements;
    }

    CacheLineArray<T> storage_;
    std::size_t size_ = 0;
    GapIndexMap map_; ///< gap 0: closed
};

} // namespace janssen
