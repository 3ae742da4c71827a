#pragma once
/// \file StopSignal.h
/// SIGINT (Ctrl-C) and SIGTERM (a batch system's time limit) ask a run to stop: the handler only
/// sets a std::sig_atomic_t flag, which the time loop checks after every step; the run then writes
/// its restart file and output and exits. A second signal is not caught (the handler resets
/// itself), so a second Ctrl-C still kills a run that is stuck.

#include <csignal>

namespace janssen {

/// Installs the handlers for its lifetime and restores the previous ones afterwards.
class StopSignalHandler {
public:
    StopSignalHandler();
    ~StopSignalHandler();
    StopSignalHandler(const StopSignalHandler&) = delete;
    StopSignalHandler& operator=(const StopSignalHandler&) = delete;

    /// The signal that asked the run to stop, or 0.
    static int received();
    /// Forgets a received signal (a new run starts).
    static void reset();

private:
    struct sigaction previousInterrupt_ {};
    struct sigaction previousTerminate_ {};
};

} // namespace janssen
