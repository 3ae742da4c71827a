#pragma once
/// \file RaisedFlag.h
/// A flag one thread raises while the others may read it during the same job. A thread that fails
/// in its part of a step keeps the exception for after the job and raises this flag for the
/// others, who stop at their next check (ParallelForces.cpp). Reading a plain flag, or a
/// std::exception_ptr, while another thread writes it is a data race: ThreadSanitizer found one in
/// the two-thread failure path, where the exception itself was the flag (`ctest --preset tsan`).

#include <atomic>

namespace janssen {

/// See the file comment.
class RaisedFlag {
public:
    RaisedFlag() = default;
    /// A copy holds the same state (the force loop's owner stays copyable).
    RaisedFlag(const RaisedFlag& other) : raised_(other.isRaised()) {}
    /// Takes the other's state.
    RaisedFlag& operator=(const RaisedFlag& other) {
        raised_.store(other.isRaised(), std::memory_order_relaxed);
        return *this;
    }

    /// Raises the flag: what this thread wrote before is visible to a thread that sees it raised.
    void raise() { raised_.store(true, std::memory_order_release); }
    /// Lowers the flag, between jobs (no thread reads it then).
    void lower() { raised_.store(false, std::memory_order_relaxed); }
    /// Whether the flag was raised.
    bool isRaised() const { return raised_.load(std::memory_order_acquire); }

private:
    std::atomic<bool> raised_{false};
};

} // namespace janssen
