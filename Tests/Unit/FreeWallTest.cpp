// The free wall's equation of motion: static friction holds it, kinetic friction decelerates it at
// mu g, it sticks when it stops, and grains dragging it down raise its friction.

#include "Walls/FreeWall.h"

#include <gtest/gtest.h>

using namespace janssen;

namespace {
const Vec3 gravity(0, 0, -9.81);

/// One velocity-Verlet step of the wall alone under a constant particle force.
void step(FreeWall& wall, const Vec3& particleForce, double dt) {
    wall.resetForce();
    wall.addForce(particleForce, Vec3::Zero());
    wall.kick(0.5 * dt);
    wall.drift(0.0, dt);
    wall.kick(0.5 * dt);
}
} // namespace

TEST(FreeWall, StaticFrictionHoldsAWallPushedLessThanMuMg) {
    // Mass 1 kg, mu 0.5: the wall holds against pushes up to 4.905 N. Pushed with 4.9 N it must not
    // move at all (exactly zero velocity and displacement).
    FreeWall wall("free", 0, Vec3(1, 0, 0), Vec3(0.025, 0, 0), 1.0, 0.5, gravity);
    for (int s = 0; s < 1000; ++s) {
        step(wall, Vec3(4.9, 0, 0), 1e-4);
    }
    EXPECT_EQ(wall.normalSpeed(), 0.0);
    EXPECT_EQ(wall.origin().x(), 0.025);
}

TEST(FreeWall, SlidesWithNetForceThenStopsAtMuGAndSticks) {
    const double mass = 0.5, mu = 0.5, dt = 1e-5, push = 10.0;
    FreeWall wall("free", 0, Vec3(1, 0, 0), Vec3(0, 0, 0), mass, mu, gravity);
    const double friction = mu * mass * 9.81;
    // Pushed for 0.1 s: v = (F - mu M g)/M t, to round-off of the velocity-Verlet sum (1e-9 relative).
    for (int s = 0; s < 10000; ++s) {
        step(wall, Vec3(push, 0, 0), dt);
    }
    const double expectedSpeed = (push - friction) / mass * 0.1;
    EXPECT_NEAR(wall.normalSpeed(), expectedSpeed, 1e-9 * expectedSpeed);
    EXPECT_NEAR(wall.origin().x(), 0.5 * expectedSpeed * 0.1, 1e-6 * expectedSpeed * 0.1);
    // Released, it decelerates at mu g and stops after v / (mu g); then it stays put, never reversing.
    const double stopTime = expectedSpeed / (mu * 9.81);
    const auto stepsToStop = static_cast<int>(stopTime / dt);
    for (int s = 0; s < stepsToStop - 2; ++s) {
        step(wall, Vec3::Zero(), dt);
    }
    EXPECT_GT(wall.normalSpeed(), 0.0);
    for (int s = 0; s < 10; ++s) {
        step(wall, Vec3::Zero(), dt);
    }
    EXPECT_EQ(wall.normalSpeed(), 0.0);
    const double restingPosition = wall.origin().x();
    for (int s = 0; s < 1000; ++s) {
        step(wall, Vec3::Zero(), dt);
    }
    EXPECT_EQ(wall.origin().x(), restingPosition);
}

TEST(FreeWall, GrainsDraggingItDownRaiseTheSupportLoad) {
    // The particles pull the wall down with 3 N: the support carries M g + 3 N, so a push of
    // mu (M g + 3 N) - 0.01 N is held, and one 0.01 N above it is not.
    const double mass = 1.0, mu = 0.5;
    const Vec3 drag(0, 0, -3.0);
    const double limit = mu * (mass * 9.81 + 3.0);
    FreeWall held("free", 0, Vec3(1, 0, 0), Vec3::Zero(), mass, mu, gravity);
    step(held, drag + Vec3(limit - 0.01, 0, 0), 1e-4);
    EXPECT_NEAR(held.supportLoad(), mass * 9.81 + 3.0, 1e-12);
    EXPECT_EQ(held.normalSpeed(), 0.0);
    FreeWall pushed("free", 0, Vec3(1, 0, 0), Vec3::Zero(), mass, mu, gravity);
    step(pushed, drag + Vec3(limit + 0.01, 0, 0), 1e-4);
    EXPECT_GT(pushed.normalSpeed(), 0.0);
}

TEST(FreeWall, RefusesNonPositiveMass) {
    EXPECT_THROW(FreeWall("free", 0, Vec3(1, 0, 0), Vec3::Zero(), 0.0, 0.5, gravity), std::invalid_argument);
    EXPECT_THROW(FreeWall("free", 0, Vec3(1, 0, 0), Vec3::Zero(), 1.0, -0.1, gravity), std::invalid_argument);
}

TEST(FreeWall, NotesWhenItLastMovedAndKeepsItInItsRestartState) {
    // Pushed for 100 steps of 1e-5 s and then left to friction, the wall stops within 0.01 s; the
    // end of the last step in which it moved is the time it notes, and it keeps it while at rest.
    const double dt = 1e-5;
    FreeWall wall("free", 0, Vec3(1, 0, 0), Vec3::Zero(), 0.5, 0.5, gravity);
    EXPECT_EQ(wall.timeLastMoved(), 0.0);
    double lastSeenMoving = -1.0;
    for (int s = 1; s <= 2000; ++s) {
        wall.resetForce();
        wall.addForce(Vec3(s <= 100 ? 10.0 : 0.0, 0, 0), Vec3::Zero());
        wall.kick(0.5 * dt);
        const double time = s * dt;
        if (wall.isMoving()) {
            lastSeenMoving = time; // it moves in this step's drift
        }
        wall.drift(time, dt);
        wall.kick(0.5 * dt);
    }
    EXPECT_FALSE(wall.isMoving());
    EXPECT_GT(lastSeenMoving, 100 * dt);
    EXPECT_LT(lastSeenMoving, 0.01);
    EXPECT_EQ(wall.timeLastMoved(), lastSeenMoving);
    // A restart keeps it; files written before it was stored give 0; other counts are refused.
    FreeWall restored("free", 0, Vec3(1, 0, 0), Vec3::Zero(), 1.0, 0.5, gravity);
    restored.setExtraState(wall.extraState());
    EXPECT_EQ(restored.timeLastMoved(), lastSeenMoving);
    EXPECT_EQ(restored.mass(), 0.5);
    restored.setExtraState({0.5, 0.0});
    EXPECT_EQ(restored.timeLastMoved(), 0.0);
    EXPECT_THROW(restored.setExtraState({0.5, 0.0, 1.0, 2.0}), std::invalid_argument);
}
