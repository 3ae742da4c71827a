#pragma once
/// \file Headroom.h
/// How much spare room the arrays that are rebuilt now and then keep: the neighbour lists and the
/// two-thread loops' per-pair buffers. A std::vector grows by doubling, so a list that grew by a
/// few pairs at one rebuild held up to twice the memory it used for the rest of the run: on two
/// threads the per-pair buffers took a settled bed from 878 to 1120 bytes per particle after its
/// first rebuild that added pairs (PerformanceLog.md, sixteenth session). These functions keep the
/// spare room to an eighth, enough for the pairs a settling bed adds between rebuilds without
/// allocating at every rebuild.

#include <cstddef>

namespace janssen {

/// The capacity kept for `size` elements: an eighth to spare.
constexpr std::size_t capacityWithHeadroom(std::size_t size) {
    return size + size / 8;
}

/// Resizes a buffer whose contents are all rewritten before they are read. Growing beyond its
/// capacity allocates it afresh, with an eighth to spare, and copies nothing.
template <class Vector>
void resizeDiscardingContents(Vector& buffer, std::size_t size) {
    if (size > buffer.capacity()) {
        Vector fresh;
        fresh.reserve(capacityWithHeadroom(size));
        buffer.swap(fresh);
    }
    buffer.resize(size);
}

/// Gives back the spare room beyond an eighth of a vector that push_back has grown, keeping its
/// contents (a copy, once per growth: the next builds of about the same size fit).
template <class Vector>
void trimToHeadroom(Vector& array) {
    if (array.capacity() <= capacityWithHeadroom(array.size())) {
        return;
    }
    Vector trimmed;
    trimmed.reserve(capacityWithHeadroom(array.size()));
    trimmed.assign(array.begin(), array.end());
    array.swap(trimmed);
}

} // namespace janssen
