#include "Parallel/ThreadTeam.h"

#include <algorithm>

namespace janssen {

ThreadTeam::ThreadTeam(unsigned size)
    : size_(std::max(size, 1U)), finished_(size_), arrived_(size_), members_(size_), cores_(size_) {
    workers_.reserve(size_ - 1);
    for (unsigned member = 1; member < size_; ++member) {
        workers_.emplace_back([this, member] { workerLoop(member); });
    }
}

ThreadTeam::~ThreadTeam() {
    stopping_ = true;
    started_.raise(++jobsStarted_);
    for (std::thread& worker : workers_) {
        worker.join();
    }
}

void ThreadTeam::run(const std::function<void(unsigned member)>& job) {
    job_ = &job;
    const std::uint64_t number = ++jobsStarted_;
    resting_.store(false, std::memory_order_relaxed);
    memberZeroCore_ = size_ > 1 ? CoreSeparation::currentCore() : -1;
    started_.raise(number);
    members_[0].failure = nullptr;
    try {
        job(0);
    } catch (...) {
        members_[0].failure = std::current_exception();
    }
    for (unsigned member = 1; member < size_; ++member) {
        finished_[member].waitFor(number);
    }
    job_ = nullptr;
    for (const MemberState& member : members_) {
        if (member.failure) {
            std::rethrow_exception(member.failure);
        }
    }
}

void ThreadTeam::barrier(unsigned member) {
    const std::uint64_t pass = ++members_[member].barriersPassed;
    arrived_[member].raise(pass);
    for (unsigned other = 0; other < size_; ++other) {
        if (other != member) {
            arrived_[other].waitFor(pass);
        }
    }
}

void ThreadTeam::workerLoop(unsigned member) {
    for (std::uint64_t number = 1;; ++number) {
        const PassSignal::Waited waited = started_.waitFor(number, &resting_);
        if (waited == PassSignal::Waited::sleptWhenAsked) {
            restsTaken_.fetch_add(1, std::memory_order_relaxed);
        } else if (waited == PassSignal::Waited::sleptWhenLong) {
            sleepsAfterLongWaits_.fetch_add(1, std::memory_order_relaxed);
        }
        if (stopping_) {
            return;
        }
        if (cores_.moveOffCore(memberZeroCore_)) {
            movesOffMemberZerosCore_.fetch_add(1, std::memory_order_relaxed);
        }
        members_[member].failure = nullptr;
        try {
            (*job_)(member);
        } catch (...) {
            members_[member].failure = std::current_exception();
        }
        finished_[member].raise(number);
    }
}

} // namespace janssen
