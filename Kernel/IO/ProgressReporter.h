#pragma once
/// \file ProgressReporter.h
/// The progress line of a long run, on stderr:
///
///     t = 0.4213 s of 1.5 s (28%), 2.1e+06 particle-steps/s, 41 s left
///
/// On a terminal it is redrawn in place (`\r`) at most four times a second; otherwise (a log file)
/// a plain line is printed each time another 10 % of the run is done.

#include <chrono>
#include <cstdint>
#include <ostream>

namespace janssen {

/// Prints the progress line of a run on a stream (see the file comment).
class ProgressReporter {
public:
    /// `interactive`: redraw in place (stderr is a terminal); the run goes from startTime to endTime
    /// and starts after step `startStep`.
    ProgressReporter(std::ostream& out, bool interactive, double startTime, double endTime,
                     std::uint64_t startStep);

    /// Call after a step (not necessarily every one: the rate counts the steps since startStep);
    /// cheap when it prints nothing (one clock read).
    void update(double time, std::uint64_t step, std::size_t particleCount);
    /// Ends the in-place line with a newline (on a terminal).
    void finish(double time, std::uint64_t step, std::size_t particleCount);

    /// True when stderr is a terminal.
    static bool stderrIsTerminal();

private:
    void print(double time, std::size_t particleCount, double fractionDone);

    using Clock = std::chrono::steady_clock;
    std::ostream& out_;
    bool interactive_;
    double startTime_;
    double endTime_;
    Clock::time_point started_;
    Clock::time_point lastPrinted_;
    std::uint64_t startStep_;
    std::uint64_t steps_ = 0; ///< taken since startStep, at the last update
    int nextTenth_ = 1;       ///< the next multiple of 10 % a non-interactive report waits for
    bool printedInPlace_ = false;
};

} // namespace janssen
