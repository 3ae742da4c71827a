#pragma once
/// \file CoreSeparation.h
/// Keeps a thread team's workers off the core member 0 runs on. Linux at times wakes a sleeping
/// worker on member 0's core although another allowed core has nothing of the team to run, and
/// then leaves both threads on one core until its load balancer parts them, milliseconds later.
/// Every wait of the team then lasts until the spinning thread yields the core (PassSignal), so
/// each step costs several times what it does on two cores: on the 2-core test machine this was
/// the small beds' collapse in interleaved benchmark runs (Documentation/PerformanceLog.md, tenth
/// session). A worker that finds itself on member 0's core at the start of a job restricts itself
/// to the other allowed cores, which moves it at once; on Linux only, and only where the team has
/// a core per member.

#ifdef __linux__
#include <sched.h>
#endif

namespace janssen {

/// The cores a team may use, and the move of a worker off member 0's core (see the file comment).
class CoreSeparation {
public:
    /// Reads the cores the calling thread (member 0, whose mask new threads inherit) may run on.
    /// With fewer than `teamSize` of them the members must share cores, and nothing is moved.
    explicit CoreSeparation(unsigned teamSize);

    /// The core the calling thread runs on now, or -1 where that is not known.
    static int currentCore();

    /// Called by a worker: if it runs on `memberZeroCore`, it restricts itself to the allowed
    /// cores but that one (the scheduler moves it before this returns) and returns true.
    bool moveOffCore(int memberZeroCore) const;

private:
    bool enabled_ = false;
#ifdef __linux__
    cpu_set_t allowed_{}; ///< the cores member 0 could run on when the team was made
#endif
};

} // namespace janssen
