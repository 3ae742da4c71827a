/// \file MovingTube.cpp
/// The MovingTube program: see MovingTube.h and Documentation/WritingADriver.md.

#include "MovingTube.h"

int main(int argc, char** argv) {
    janssen::MovingTube run;
    return run.solve(argc, argv); // --help, --config, --set, --output, --restart, one-line errors
}
