/// \file StaticBed.cpp
/// The StaticBedJanssen program: see StaticBedJanssen.h.

#include "StaticBedJanssen.h"

int main(int argc, char** argv) {
    janssen::StaticBedJanssen run;
    return run.solve(argc, argv);
}
