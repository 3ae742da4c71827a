#pragma once
/// \file PassSignal.h
/// A signal one thread raises for the others when its share of some work is done, where the work
/// repeats in numbered passes (one per time step). It holds the number of the last pass it was
/// raised for, so it never needs lowering, and a thread waits only for the threads whose results
/// it reads, instead of all of them at a barrier (ParallelForces.cpp).

#include <atomic>
#include <cstdint>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace janssen {

/// One thread's "done with pass p" flag, on a cache line of its own (see the file comment).
class alignas(64) PassSignal {
public:
    PassSignal() = default;
    /// A copy holds the same pass (the force loop's owner stays copyable).
    PassSignal(const PassSignal& other) : pass_(other.pass_.load(std::memory_order_relaxed)) {}
    /// Takes the other's pass.
    PassSignal& operator=(const PassSignal& other) {
        pass_.store(other.pass_.load(std::memory_order_relaxed), std::memory_order_relaxed);
        return *this;
    }

    /// Announces that this thread's work of `pass` is done: everything it wrote before is visible
    /// to a thread that has waited for the pass.
    void raise(std::uint64_t pass) { pass_.store(pass, std::memory_order_release); }

    /// Returns once the signal was raised for `pass` (or a later one). Spins, as the threads have a
    /// core each and the wait is microseconds; yields now and then in case the raising thread was
    /// descheduled.
    void waitFor(std::uint64_t pass) const {
        for (unsigned spins = 1; pass_.load(std::memory_order_acquire) < pass; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
            _mm_pause();
#endif
            if (spins % 4096 == 0) {
                std::this_thread::yield();
            }
        }
    }

private:
    std::atomic<std::uint64_t> pass_{0};
};

} // namespace janssen
