// The thread team that runs the parallel force loops (Kernel/Parallel/ThreadTeam.h): every member
// runs each job once, barriers order the members' writes, exceptions come out of run(), more
// members than cores still finish, idle workers sleep instead of spinning, and a worker does not
// stay on member 0's core.

#include "Parallel/ThreadTeam.h"

#include <gtest/gtest.h>

#include <sched.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace janssen;

namespace {

/// CPU time this process has used, all threads [s].
double processCpuSeconds() {
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// Restores the calling thread's allowed cores when it goes out of scope.
class AllowedCoresGuard {
public:
    AllowedCoresGuard() { sched_getaffinity(0, sizeof(original_), &original_); }
    ~AllowedCoresGuard() { sched_setaffinity(0, sizeof(original_), &original_); }
    AllowedCoresGuard(const AllowedCoresGuard&) = delete;
    AllowedCoresGuard& operator=(const AllowedCoresGuard&) = delete;
    const cpu_set_t& original() const { return original_; }

private:
    cpu_set_t original_{};
};

/// The lowest core in `cores`.
int firstCore(const cpu_set_t& cores) {
    for (int core = 0; core < CPU_SETSIZE; ++core) {
        if (CPU_ISSET(core, &cores)) {
            return core;
        }
    }
    return -1;
}

/// Restricts the calling thread to `core` (the kernel moves it there before this returns).
void runOnlyOn(int core) {
    cpu_set_t only;
    CPU_ZERO(&only);
    CPU_SET(core, &only);
    sched_setaffinity(0, sizeof(only), &only);
}

} // namespace

TEST(ThreadTeam, EveryMemberRunsEachJobOnceAndMemberZeroIsTheCaller) {
    ThreadTeam team(3);
    std::vector<std::atomic<int>> runs(3);
    std::thread::id memberZero;
    for (int job = 0; job < 100; ++job) {
        team.run([&](unsigned member) {
            runs[member].fetch_add(1);
            if (member == 0) {
                memberZero = std::this_thread::get_id();
            }
        });
    }
    for (unsigned member = 0; member < 3; ++member) {
        EXPECT_EQ(runs[member].load(), 100) << "member " << member;
    }
    EXPECT_EQ(memberZero, std::this_thread::get_id());
}

TEST(ThreadTeam, ABarrierMakesEveryMembersWritesVisibleToAll) {
    // Each member writes its slot, meets the others, and checks all slots; then they meet again
    // before the next round overwrites them. Any missing ordering shows as a stale value.
    constexpr unsigned members = 4; // more than the test machine's cores, too
    ThreadTeam team(members);
    std::vector<long> slot(members * 16, 0); // a cache line apart
    std::vector<long> mismatches(members * 16, 0);
    team.run([&](unsigned member) {
        for (long round = 1; round <= 2000; ++round) {
            slot[member * 16] = round * 10 + member;
            team.barrier(member);
            for (unsigned other = 0; other < members; ++other) {
                if (slot[other * 16] != round * 10 + other) {
                    ++mismatches[member * 16];
                }
            }
            team.barrier(member);
        }
    });
    for (unsigned member = 0; member < members; ++member) {
        EXPECT_EQ(mismatches[member * 16], 0) << "member " << member;
    }
}

TEST(ThreadTeam, AnExceptionOfAMemberComesOutOfRunAndTheTeamStaysUsable) {
    ThreadTeam team(2);
    EXPECT_THROW(team.run([](unsigned member) {
        if (member == 1) {
            throw std::runtime_error("member 1 failed");
        }
    }),
                 std::runtime_error);
    int ran = 0;
    team.run([&](unsigned member) {
        if (member == 0) {
            ran = 1;
        }
    });
    EXPECT_EQ(ran, 1);
}

TEST(ThreadTeam, ATeamOfOneRunsOnTheCaller) {
    ThreadTeam team(1);
    unsigned seen = 99;
    team.run([&](unsigned member) {
        team.barrier(member); // alone: returns at once
        seen = member;
    });
    EXPECT_EQ(seen, 0u);
}

TEST(ThreadTeam, IdleWorkersSleepInsteadOfSpinning) {
    // After a job, three workers wait at most PassSignal::yieldSeconds (2 ms) and then sleep: over
    // 200 ms of idling they use well under the 600 ms of CPU time that spinning would take.
    ThreadTeam team(4);
    team.run([](unsigned) {});
    const double cpuBefore = processCpuSeconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double idleCpu = processCpuSeconds() - cpuBefore;
    EXPECT_LT(idleCpu, 0.05);
    // And a sleeping team wakes for the next job.
    std::atomic<int> runs{0};
    team.run([&](unsigned) { runs.fetch_add(1); });
    EXPECT_EQ(runs.load(), 4);
}

TEST(ThreadTeam, ARestingTeamSleepsWhenAskedAndWakesForTheNextJob) {
    // Without rest() an idle worker spins and then yields its core for 2 ms after each job before
    // it sleeps; with it, a worker sleeps at its next clock check (a few microseconds). A worker
    // counts either sleep when the next job wakes it. Here member 0 asks for the rest inside each
    // job, before a barrier, so that every worker's wait after the job sees the request at its
    // first clock check, however late this thread or that worker runs: none of the 40 pauses of
    // 3 ms may end in a sleep after a long wait, and nearly all end in a rest taken (80 of 80 here
    // with 0, 2 or 4 busy processes on the two cores; a worker that got no core for a whole pause
    // would be found awake by the next job instead). Pauses without rest() take no rest. This
    // counts sleeps instead of the workers' CPU time, which ThreadSanitizer and a loaded machine
    // stretch and shrink by more than the gap between resting and yielding.
    ThreadTeam team(3);
    std::atomic<int> runs{0};
    const auto countAndRest = [&](unsigned member) {
        if (member == 0) {
            team.rest();
        }
        team.barrier(member);
        runs.fetch_add(1);
    };
    const auto count = [&](unsigned) { runs.fetch_add(1); };
    team.run(countAndRest);
    // The wait for the first job, from the team's start, was not a rest and may have been long.
    const std::uint64_t longWaitsBefore = team.sleepsAfterLongWaits();
    for (int pause = 1; pause <= 40; ++pause) {
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
        if (pause < 40) {
            team.run(countAndRest);
        } else {
            team.run(count); // ends the last rest
        }
    }
    const std::uint64_t restsTaken = team.restsTaken();
    EXPECT_GE(restsTaken, 40u) << "of 80";
    EXPECT_LE(restsTaken, 80u);
    EXPECT_EQ(team.sleepsAfterLongWaits(), longWaitsBefore);
    for (int pause = 0; pause < 10; ++pause) {
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
        team.run(count);
    }
    EXPECT_EQ(team.restsTaken(), restsTaken);
    EXPECT_EQ(runs.load(), 153);
}

TEST(ThreadTeam, AWorkerThatStartsAJobOnMemberZerosCoreMovesOffIt) {
    // Linux at times wakes a worker on member 0's core and leaves both there for milliseconds
    // (Parallel/CoreSeparation.h). Here the worker is put there on purpose: member 0 is held on one
    // core, and in a job the worker restricts itself to that core too. At the start of the next job
    // it must find itself there and move to another core, once.
    const AllowedCoresGuard guard;
    if (CPU_COUNT(&guard.original()) < 2) {
        GTEST_SKIP() << "needs two cores";
    }
    const int shared = firstCore(guard.original());
    ThreadTeam team(2);
    runOnlyOn(shared);
    int workerCoreBefore = -1;
    team.run([&](unsigned member) {
        if (member == 1) {
            runOnlyOn(shared);
            workerCoreBefore = sched_getcpu();
        }
    });
    ASSERT_EQ(workerCoreBefore, shared);
    const std::uint64_t movesBefore = team.movesOffMemberZerosCore();
    int workerCoreAfter = -1;
    team.run([&](unsigned member) {
        if (member == 1) {
            workerCoreAfter = sched_getcpu();
        }
    });
    EXPECT_NE(workerCoreAfter, shared);
    EXPECT_TRUE(CPU_ISSET(workerCoreAfter, &guard.original())) << "core " << workerCoreAfter;
    EXPECT_EQ(team.movesOffMemberZerosCore() - movesBefore, 1u);
}

TEST(ThreadTeam, ATeamAllowedFewerCoresThanMembersSharesThemAndMovesNoWorker) {
    // Made while member 0 may use one core only, the team has nowhere to move a worker to: its
    // members share that core, finish their jobs, and no move is tried.
    const AllowedCoresGuard guard;
    const int only = firstCore(guard.original());
    runOnlyOn(only);
    ThreadTeam team(2);
    std::atomic<int> runs{0};
    int workerCore = -1;
    for (int job = 0; job < 20; ++job) {
        team.run([&](unsigned member) {
            runs.fetch_add(1);
            if (member == 1) {
                workerCore = sched_getcpu();
            }
        });
    }
    EXPECT_EQ(runs.load(), 40);
    EXPECT_EQ(workerCore, only);
    EXPECT_EQ(team.movesOffMemberZerosCore(), 0u);
}
