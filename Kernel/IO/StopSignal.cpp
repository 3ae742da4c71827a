#include "IO/StopSignal.h"

namespace janssen {

namespace {

volatile std::sig_atomic_t receivedSignal = 0;

extern "C" void onStopSignal(int signalNumber) {
    receivedSignal = signalNumber;
}

struct sigaction install(int signalNumber) {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND; // the second signal gets the default action: it kills
    struct sigaction previous {};
    sigaction(signalNumber, &action, &previous);
    return previous;
}

} // namespace

StopSignalHandler::StopSignalHandler() {
    reset();
    previousInterrupt_ = install(SIGINT);
    previousTerminate_ = install(SIGTERM);
}

StopSignalHandler::~StopSignalHandler() {
    sigaction(SIGINT, &previousInterrupt_, nullptr);
    sigaction(SIGTERM, &previousTerminate_, nullptr);
}

int StopSignalHandler::received() {
    return receivedSignal;
}

void StopSignalHandler::reset() {
    receivedSignal = 0;
}

} // namespace janssen
