/// \file FreeWall.cpp
/// The FreeWallJanssen program: see FreeWallJanssen.h.

#include "FreeWallJanssen.h"

int main(int argc, char** argv) {
    janssen::FreeWallJanssen run;
    return run.solve(argc, argv);
}
