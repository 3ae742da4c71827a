#pragma once
/// \file PassSignal.h
/// A signal one thread raises for the others when its share of some work is done, where the work
/// repeats in numbered passes (one per time step). It holds the number of the last pass it was
/// raised for, so it never needs lowering, and a thread waits only for the threads whose results
/// it reads, instead of all of them at a barrier (ParallelForces.cpp, ThreadTeam.h).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace janssen {

/// One thread's "done with pass p" flag, on a cache line of its own (see the file comment).
class alignas(64) PassSignal {
public:
    /// How a waitFor call ended.
    enum class Waited {
        awake,          ///< the pass came while it spun or yielded
        sleptWhenLong,  ///< it slept after yieldSeconds
        sleptWhenAsked, ///< it slept because sleepNow became true
    };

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
    void raise(std::uint64_t pass) {
        // A release store, without the fence of a seq_cst one: on x86 that is an xchg, which
        // waits until every earlier store of this thread is in its cache, and stores to lines
        // the other core holds take a round trip between the cores each (with the cores far
        // apart, 2.4 % of a two-thread single step; PerformanceLog.md, eighteenth session). Without the
        // fence the load of sleepers_ may pass the store, so a waiter that goes to sleep at that
        // very moment may not be woken: its first sleep is therefore bounded (sleepUntil).
        pass_.store(pass, std::memory_order_release);
        if (sleepers_.load(std::memory_order_relaxed) > 0) {
            std::lock_guard<std::mutex> lock(sleepMutex_);
            wakeUp_.notify_all(); // a system call, made only for sleepers
        }
    }

    /// Returns once the signal was raised for `pass` (or a later one). Spins first, as a step's
    /// waits are microseconds; after `spinSeconds` it also yields the core at each check (with
    /// more threads than free cores, the thread waited for may need this one to get there), and
    /// after `yieldSeconds` it sleeps (a wait that long is not inside a step). If `sleepNow` is
    /// given and becomes true, it sleeps at its next clock check (every 64 spins) instead. Returns
    /// how the wait ended.
    Waited waitFor(std::uint64_t pass, const std::atomic<bool>* sleepNow = nullptr) const {
        if (pass_.load(std::memory_order_acquire) >= pass) {
            return Waited::awake;
        }
        const auto start = std::chrono::steady_clock::now();
        double waited = 0.0;
        for (unsigned spins = 1; pass_.load(std::memory_order_acquire) < pass; ++spins) {
            if (waited < spinSeconds) {
#if defined(__x86_64__) || defined(__i386__)
                _mm_pause();
#endif
            } else {
                std::this_thread::yield();
            }
            if (spins % 64 != 0) {
                continue;
            }
            if (sleepNow != nullptr && sleepNow->load(std::memory_order_relaxed)) {
                sleepUntil(pass);
                return Waited::sleptWhenAsked;
            }
            waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (waited > yieldSeconds) {
                sleepUntil(pass);
                return Waited::sleptWhenLong;
            }
        }
        return Waited::awake;
    }

    /// How long waitFor only spins [s].
    static constexpr double spinSeconds = 5e-5;
    /// How long waitFor waits before it sleeps [s]. Waking a sleeping thread took 70-200 us on the
    /// test machine, so a limit near that let two threads put each other to sleep every step
    /// (each woke the other late, which then waited long enough to sleep); measured at 50 us.
    static constexpr double yieldSeconds = 2e-3;
    /// How long a waiter's first sleep lasts at most [s]: a raise that came just as it went to
    /// sleep may not have seen it (raise), and the pass is then visible when this ends. A later
    /// raise sees the sleeper and wakes it; the later sleeps are bounded as well
    /// (laterSleepSeconds), so that no wait depends on that alone.
    static constexpr double firstSleepSeconds = 1e-3;
    static constexpr double laterSleepSeconds = 0.1; ///< see firstSleepSeconds

private:
    /// Sleeps until the pass is raised (see firstSleepSeconds).
    void sleepUntil(std::uint64_t pass) const {
        std::unique_lock<std::mutex> lock(sleepMutex_);
        // An atomic read-modify-write, a full fence on x86: the re-check below cannot pass it.
        sleepers_.fetch_add(1, std::memory_order_seq_cst);
        double sleepSeconds = firstSleepSeconds;
        while (pass_.load(std::memory_order_acquire) < pass) {
            wakeUp_.wait_for(lock, std::chrono::duration<double>(sleepSeconds));
            sleepSeconds = laterSleepSeconds;
        }
        sleepers_.fetch_sub(1, std::memory_order_relaxed);
    }

    mutable std::atomic<std::uint64_t> pass_{0};
    mutable std::atomic<unsigned> sleepers_{0}; ///< threads asleep (or about to be) in waitFor
    mutable std::mutex sleepMutex_;             ///< guards the sleepers' waits on wakeUp_
    mutable std::condition_variable wakeUp_;    ///< what raise notifies, when anyone sleeps
};

} // namespace janssen
