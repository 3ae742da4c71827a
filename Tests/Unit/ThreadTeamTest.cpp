// The thread team that runs the parallel force loops (Kernel/Parallel/ThreadTeam.h): every member
// runs each job once, barriers order the members' writes, exceptions come out of run(), more
// members than cores still finish, and idle workers sleep instead of spinning.

#include "Parallel/ThreadTeam.h"

#include <gtest/gtest.h>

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

TEST(ThreadTeam, ARestingTeamSleepsAtOnceAndWakesForTheNextJob) {
    // Without rest() an idle worker spins and then yields its core for up to 2 ms after each job;
    // with it, a worker sleeps at its next clock check (a few microseconds). 40 pauses of 3 ms
    // then cost two workers well under the 160 ms of CPU time that yielding through them would,
    // and every job still runs on every member.
    ThreadTeam team(3);
    std::atomic<int> runs{0};
    const double cpuBefore = processCpuSeconds();
    for (int pause = 0; pause < 40; ++pause) {
        team.run([&](unsigned) { runs.fetch_add(1); });
        team.rest();
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    const double cpu = processCpuSeconds() - cpuBefore;
    EXPECT_EQ(runs.load(), 120);
    EXPECT_LT(cpu, 0.04);
}
