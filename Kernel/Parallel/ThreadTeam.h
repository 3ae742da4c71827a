#pragma once
/// \file ThreadTeam.h
/// A fixed team of threads that runs one job at a time on all of them, the calling thread being
/// member 0, and lets the members meet at barriers inside a job. It replaces an OpenMP parallel
/// region per time step: on the 2-core test machine (a virtual machine) libgomp's region start,
/// barrier and region end each cost the last thread to arrive about 2 us, a futex wake-up system
/// call that it makes whether or not anyone sleeps, while a member here only writes a flag the
/// others spin on (0.3 us; Documentation/PerformanceLog.md, "Thread team").
///
/// The members wait on PassSignals: they spin, as a step's waits are microseconds, and sleep once
/// a wait is longer (a worker between runs: output, driver code, the end of the program; or a
/// member waiting for one that has no core), instead of holding a core.
///
/// A worker that starts a job on member 0's core moves off it (CoreSeparation.h).
///
/// A job must not throw past a barrier: the other members would wait there forever. The force
/// loops catch exceptions where they can occur and let them out after the job.

#include "Parallel/CoreSeparation.h"
#include "Parallel/PassSignal.h"

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

namespace janssen {

/// A team of threads for repeated parallel jobs (see the file comment).
class ThreadTeam {
public:
    /// Starts size - 1 worker threads (size >= 1; the caller of run() is member 0).
    explicit ThreadTeam(unsigned size);
    /// Stops and joins the workers.
    ~ThreadTeam();
    ThreadTeam(const ThreadTeam&) = delete;
    ThreadTeam& operator=(const ThreadTeam&) = delete;

    /// The number of members, the caller included.
    unsigned size() const { return size_; }

    /// Runs job(member) on every member, member 0 on the calling thread, and returns when all have
    /// finished. If members threw, the exception of the lowest-numbered one is rethrown here.
    void run(const std::function<void(unsigned member)>& job);

    /// Called by every member inside a job: returns once all members have called it (as often).
    /// Everything a member wrote before it is visible to all after it.
    void barrier(unsigned member);

    /// Lets the workers sleep at once while they wait for the next job, instead of spinning and
    /// then yielding their cores for up to PassSignal::yieldSeconds: for a caller that knows the
    /// next job is far off, or that runs other thread teams meanwhile, so that idle workers do not
    /// burn cores the other teams could use (the small beds' slow turns in interleaved benchmark
    /// runs were something else: a woken worker left on member 0's core, CoreSeparation.h). The
    /// next run() wakes them, and pays for it (70-200 us on the 2-core test machine). Called
    /// inside a job, it lets them sleep at once after that job.
    void rest() { resting_.store(true, std::memory_order_relaxed); }

    /// How often a worker went to sleep between jobs because rest() asked it to, rather than after
    /// waiting PassSignal::yieldSeconds, since the team was made.
    std::uint64_t restsTaken() const { return restsTaken_.load(std::memory_order_relaxed); }
    /// How often a worker went to sleep between jobs after waiting PassSignal::yieldSeconds
    /// without being asked to (a long pause between jobs), since the team was made.
    std::uint64_t sleepsAfterLongWaits() const {
        return sleepsAfterLongWaits_.load(std::memory_order_relaxed);
    }

    /// How often a worker found itself on member 0's core at the start of a job and moved off it
    /// (CoreSeparation), since the team was made.
    std::uint64_t movesOffMemberZerosCore() const {
        return movesOffMemberZerosCore_.load(std::memory_order_relaxed);
    }

private:
    /// What only one member writes, on a cache line of its own.
    struct alignas(64) MemberState {
        std::uint64_t barriersPassed = 0; ///< barrier() calls so far
        std::exception_ptr failure;       ///< what its part of the last job threw
    };

    void workerLoop(unsigned member);

    unsigned size_;
    const std::function<void(unsigned)>* job_ = nullptr;
    std::uint64_t jobsStarted_ = 0;    ///< written by member 0 only
    int memberZeroCore_ = -1;          ///< where member 0 started the current job; written by it only
    bool stopping_ = false;            ///< set before the last "job", which ends the workers
    std::atomic<bool> resting_{false}; ///< see rest(); cleared by run()
    PassSignal started_;               ///< member 0 has started job n
    std::vector<PassSignal> finished_; ///< member m has finished job n
    std::vector<PassSignal> arrived_;  ///< member m has reached its n-th barrier
    std::vector<MemberState> members_;
    CoreSeparation cores_;
    std::atomic<std::uint64_t> movesOffMemberZerosCore_{0};
    std::atomic<std::uint64_t> restsTaken_{0};
    std::atomic<std::uint64_t> sleepsAfterLongWaits_{0};
    std::vector<std::thread> workers_;
};

/// A thread team made on first use, for objects that must stay copyable: a copy starts without a
/// team of its own (threads are not copied) and makes one when it first needs it.
class LazyThreadTeam {
public:
    LazyThreadTeam() = default;
    /// Starts without a team.
    LazyThreadTeam(const LazyThreadTeam&) {}
    /// Keeps its own team.
    LazyThreadTeam& operator=(const LazyThreadTeam&) { return *this; }

    /// Lets the team's workers sleep until its next job (ThreadTeam::rest), if there is a team.
    void rest() {
        if (team_) {
            team_->rest();
        }
    }
    /// ThreadTeam::movesOffMemberZerosCore, or 0 without a team.
    std::uint64_t movesOffMemberZerosCore() const { return team_ ? team_->movesOffMemberZerosCore() : 0; }
    /// Wakes resting workers now with an empty job, if there is a team, so that the next real job
    /// does not pay for their wake-up.
    void wake() {
        if (team_) {
            team_->run([](unsigned) {});
        }
    }

    /// The team of `size` members, made (or remade for another size) now if needed.
    ThreadTeam& get(unsigned size) {
        if (!team_ || team_->size() != size) {
            team_.reset(); // the old workers stop before new ones start
            team_ = std::make_unique<ThreadTeam>(size);
        }
        return *team_;
    }

private:
    std::unique_ptr<ThreadTeam> team_;
};

} // namespace janssen
