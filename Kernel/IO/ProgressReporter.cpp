#include "IO/ProgressReporter.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace janssen {

namespace {

constexpr auto redrawEvery = std::chrono::milliseconds(250);

/// "41 s", "12 min", "3.2 h".
std::string duration(double seconds) {
    char text[32];
    if (!std::isfinite(seconds)) {
        return "?";
    }
    if (seconds < 120.0) {
        std::snprintf(text, sizeof text, "%.0f s", seconds);
    } else if (seconds < 7200.0) {
        std::snprintf(text, sizeof text, "%.0f min", seconds / 60.0);
    } else {
        std::snprintf(text, sizeof text, "%.1f h", seconds / 3600.0);
    }
    return text;
}

} // namespace

ProgressReporter::ProgressReporter(std::ostream& out, bool interactive, double startTime, double endTime,
                                   std::uint64_t startStep)
    : out_(out), interactive_(interactive), startTime_(startTime), endTime_(endTime), started_(Clock::now()),
      lastPrinted_(started_), startStep_(startStep) {}

bool ProgressReporter::stderrIsTerminal() {
    return isatty(STDERR_FILENO) == 1;
}

void ProgressReporter::update(double time, std::uint64_t step, std::size_t particleCount) {
    steps_ = step - startStep_;
    const double span = endTime_ - startTime_;
    const double fractionDone = span > 0.0 ? std::clamp((time - startTime_) / span, 0.0, 1.0) : 1.0;
    if (interactive_) {
        const auto now = Clock::now();
        if (now - lastPrinted_ >= redrawEvery) {
            lastPrinted_ = now;
            print(time, particleCount, fractionDone);
        }
    } else if (fractionDone * 10.0 >= nextTenth_ - 1e-9) {
        nextTenth_ = static_cast<int>(std::floor(fractionDone * 10.0 + 1e-9)) + 1;
        print(time, particleCount, fractionDone);
    }
}

void ProgressReporter::finish(double /*time*/, std::uint64_t /*step*/, std::size_t /*particleCount*/) {
    if (interactive_ && printedInPlace_) {
        out_ << '\n' << std::flush;
        printedInPlace_ = false;
    }
}

void ProgressReporter::print(double time, std::size_t particleCount, double fractionDone) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
    const double rate =
        elapsed > 0.0 ? static_cast<double>(particleCount) * static_cast<double>(steps_) / elapsed : 0.0;
    const double left = fractionDone > 0.0 ? elapsed * (1.0 - fractionDone) / fractionDone : INFINITY;
    char line[160];
    std::snprintf(line, sizeof line, "t = %.4g s of %.4g s (%.0f%%), %.3g particle-steps/s, %s left", time,
                  endTime_, 100.0 * fractionDone, rate, duration(left).c_str());
    if (interactive_) {
        out_ << '\r' << line << "\x1b[K" << std::flush; // clear what a longer earlier line left
        printedInPlace_ = true;
    } else {
        out_ << "progress: " << line << '\n' << std::flush;
    }
}

} // namespace janssen
