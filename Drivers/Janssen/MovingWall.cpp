/// \file MovingWall.cpp
/// The MovingWallJanssen program: see MovingWallJanssen.h.

#include "MovingWallJanssen.h"

int main(int argc, char** argv) {
    janssen::MovingWallJanssen run;
    return run.solve(argc, argv);
}
