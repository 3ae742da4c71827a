#pragma once
/// \file RestartFileEncoding.h
/// The byte-level encoding of restart files: unsigned integers little-endian, doubles as the
/// little-endian bytes of their IEEE-754 bits (so a value comes back bit for bit, NaN payloads and
/// the sign of zero included), text as a 64-bit byte count followed by the bytes. The encoding is
/// the same on every machine, whatever its own byte order.

#include "Math/Vec3.h"

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace janssen::restart_encoding {

/// Appends values to a growing byte buffer (a std::string, the type file writers take).
class ByteWriter {
public:
    /// Appends a 32-bit unsigned integer (4 bytes, little-endian).
    void u32(std::uint32_t value) { little(value, 4); }
    /// Appends a 64-bit unsigned integer (8 bytes, little-endian).
    void u64(std::uint64_t value) { little(value, 8); }
    /// Appends a double as the 8 little-endian bytes of its bits.
    void f64(double value) { u64(std::bit_cast<std::uint64_t>(value)); }
    /// Appends the three components x, y, z.
    void vec3(const Vec3& v) {
        f64(v.x());
        f64(v.y());
        f64(v.z());
    }
    /// Appends a 64-bit byte count and the bytes.
    void text(const std::string& s) {
        u64(s.size());
        bytes_ += s;
    }
    /// Appends the bytes as they are.
    void raw(std::span<const unsigned char> bytes) {
        for (const unsigned char byte : bytes) {
            bytes_.push_back(static_cast<char>(byte));
        }
    }

    /// Overwrites the 8 bytes at `offset` (written before as a placeholder) with `value`.
    void patchU64(std::size_t offset, std::uint64_t value) {
        for (std::size_t b = 0; b < 8; ++b) {
            bytes_.at(offset + b) = byteOf(value, b);
        }
    }

    /// The number of bytes written.
    std::size_t size() const { return bytes_.size(); }
    /// The buffer.
    const std::string& bytes() const { return bytes_; }

private:
    static char byteOf(std::uint64_t value, std::size_t b) {
        return static_cast<char>(static_cast<unsigned char>(value >> (8 * b)));
    }
    void little(std::uint64_t value, std::size_t byteCount) {
        for (std::size_t b = 0; b < byteCount; ++b) {
            bytes_.push_back(byteOf(value, b));
        }
    }

    std::string bytes_;
};

/// Thrown by ByteReader when the bytes do not hold what is asked for; the caller adds the file.
class MalformedBytes : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Reads values back from a byte span, checking every read and every count against the bytes that
/// are left, so that no corrupt length can read out of bounds or allocate more than the file holds.
class ByteReader {
public:
    /// A reader positioned at the first byte of `bytes` (which must outlive it).
    explicit ByteReader(std::span<const unsigned char> bytes) : bytes_(bytes) {}

    /// Reads a 32-bit unsigned integer; throws MalformedBytes past the end.
    std::uint32_t u32() { return static_cast<std::uint32_t>(little(4)); }
    /// Reads a 64-bit unsigned integer; throws MalformedBytes past the end.
    std::uint64_t u64() { return little(8); }
    /// Reads a double, bit for bit.
    double f64() { return std::bit_cast<double>(u64()); }
    /// Reads three doubles x, y, z.
    Vec3 vec3() {
        const double x = f64();
        const double y = f64();
        const double z = f64();
        return Vec3(x, y, z);
    }
    /// Reads a text written by ByteWriter::text; `what` names it in the MalformedBytes message.
    std::string text(const char* what) {
        const std::size_t length = count(1, what);
        const std::span<const unsigned char> characters = take(length, what);
        return std::string(characters.begin(), characters.end());
    }

    /// Reads an element count and checks that that many elements of `bytesPerElement` bytes fit in
    /// what is left: the count is then safe to allocate.
    std::size_t count(std::size_t bytesPerElement, const char* what) {
        const std::uint64_t n = u64();
        if (n > remaining() / bytesPerElement) {
            throw MalformedBytes("the " + std::string(what) + " count " + std::to_string(n) +
                                 " needs more bytes than the " + std::to_string(remaining()) + " left");
        }
        return static_cast<std::size_t>(n);
    }

    /// The bytes not yet read.
    std::size_t remaining() const { return bytes_.size() - offset_; }

private:
    std::span<const unsigned char> take(std::size_t n, const char* what) {
        if (n > remaining()) {
            throw MalformedBytes("the file ends inside the " + std::string(what));
        }
        const std::span<const unsigned char> taken = bytes_.subspan(offset_, n);
        offset_ += n;
        return taken;
    }
    std::uint64_t little(std::size_t byteCount) {
        const std::span<const unsigned char> taken = take(byteCount, "value being read");
        std::uint64_t value = 0;
        for (std::size_t b = 0; b < byteCount; ++b) {
            value |= static_cast<std::uint64_t>(taken[b]) << (8 * b);
        }
        return value;
    }

    std::span<const unsigned char> bytes_;
    std::size_t offset_ = 0;
};

} // namespace janssen::restart_encoding
