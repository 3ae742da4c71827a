// Static force balance of a settled column in a box (base at z = 0 plus four side walls).
//  - Frictionless walls and grains: the side walls can only push horizontally, so the base carries
//    the whole weight M g.
//  - Frictional walls (mu_w = 0.5) in a narrow box, after the base has been lowered slightly so
//    that the column slides down along the walls and their friction is mobilised upwards (as in a
//    Janssen experiment): the base and the walls' vertical forces together carry M g, and the base
//    carries only part of it.
// "Settled": translational kinetic energy below 1e-8 M g d (checked every 500 steps; capped in
// time), after which the wall forces are averaged over 500 steps (10 tc) to remove the remaining
// contact vibrations from the reading.

#include "DPMBase.h"
#include "Particles/RandomInsertion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace janssen;

namespace {

constexpr double diameter = 4e-3; // mean grain diameter [m]

/// Walls: 0 base (z = 0), 1-4 the sides of a width x width box.
void buildColumn(DPMBase& sim, double width, std::size_t count, double insertionHeight, double mu,
                 double wallMu) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = 1e-3;
    p.restitution = 0.5;
    p.slidingFriction = mu;
    const SpeciesIndex grain = sim.species().add({"grain", 2500.0, LinearViscoelasticFrictionLaw(p)});
    p.slidingFriction = wallMu;
    const SpeciesIndex wall = sim.species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(p)});
    sim.species().setPairLaw(grain, wall, LinearViscoelasticFrictionLaw(p));
    sim.walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
    sim.walls().emplace<InfiniteWall>("left", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    sim.walls().emplace<InfiniteWall>("right", wall, Vec3(1, 0, 0), Vec3(width, 0, 0));
    sim.walls().emplace<InfiniteWall>("front", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
    sim.walls().emplace<InfiniteWall>("back", wall, Vec3(0, 1, 0), Vec3(0, width, 0));
    RandomInsertionSettings insertion;
    insertion.count = count;
    insertion.meanDiameter = diameter;
    insertion.polydispersity = 0.1;
    insertion.species = grain;
    insertRandomSpheres(sim.particles(), {Vec3(0, 0, 0), Vec3(width, width, insertionHeight)}, insertion,
                        sim.random());
    sim.initialize(); // dt = tc/50, gravity (0, 0, -9.81)
}

double weight(const DPMBase& sim) {
    return sim.particles().totalMass() * sim.gravity().norm();
}

/// Steps until the translational kinetic energy is below 1e-8 M g d (at least 0.05 s, at most
/// maxDuration). Returns that energy in units of M g d.
double settle(DPMBase& sim, double maxDuration) {
    const double start = sim.time();
    const double scale = weight(sim) * diameter;
    for (;;) {
        for (int k = 0; k < 500; ++k) {
            sim.timeStep();
        }
        const double kinetic = sim.particles().translationalKineticEnergy() / scale;
        if ((kinetic < 1e-8 && sim.time() > start + 0.05) || sim.time() > start + maxDuration) {
            return kinetic;
        }
    }
}

struct WallLoad {
    double base = 0.0;        ///< vertical force the grains exert on the base, downwards positive [N]
    double sides = 0.0;       ///< the same summed over the four side walls [N]
    double sidesNormal = 0.0; ///< horizontal (normal) force on the four side walls, summed [N]
};

/// The vertical wall loads averaged over the next `steps` steps.
WallLoad averageLoad(DPMBase& sim, int steps) {
    WallLoad load;
    for (int k = 0; k < steps; ++k) {
        sim.timeStep();
        load.base -= sim.walls()[0].force().z();
        for (std::size_t w = 1; w < sim.walls().size(); ++w) {
            load.sides -= sim.walls()[w].force().z();
            load.sidesNormal += std::hypot(sim.walls()[w].force().x(), sim.walls()[w].force().y());
        }
    }
    load.base /= steps;
    load.sides /= steps;
    load.sidesNormal /= steps;
    return load;
}

} // namespace

TEST(Column, FrictionlessBaseCarriesTheWholeWeight) {
    // 60 grains (d = 4 mm +- 10 %) in a 16 mm box, mu = 0 between grains and with the walls: once
    // settled the base carries M g within 0.1 %, and the side walls feel no vertical force at all.
    DPMBase sim;
    buildColumn(sim, 0.016, 60, 0.05, 0.0, 0.0);
    const double kinetic = settle(sim, 2.0);
    const WallLoad load = averageLoad(sim, 500);
    const double w = weight(sim);
    std::printf("[ measured ] frictionless column after %.2f s (E_kin,trans = %.1e M g d): base / M g = %.6f "
                "(tolerance 1e-3), side walls %.1e M g\n",
                sim.time(), kinetic, load.base / w, load.sides / w);
    EXPECT_NEAR(load.base / w, 1.0, 1e-3);
    EXPECT_EQ(load.sides, 0.0);
    for (std::size_t k = 1; k < sim.walls().size(); ++k) {
        EXPECT_EQ(sim.walls()[k].force().z(), 0.0) << sim.walls()[k].name();
        EXPECT_GT(sim.walls()[k].force().norm(), 0.0) << sim.walls()[k].name() << " is touched";
    }
}

namespace {
/// 60 grains (mu = 0.5) in a 12 mm (3 d) box with wall friction wallMu, filled and settled; then the
/// base is lowered by 0.5 mm at 5 mm/s, so that the column slides down along the walls and their
/// friction is mobilised upwards, and the column settles again. Returns the loads over 500 steps.
WallLoad loweredColumn(DPMBase& sim, double wallMu) {
    sim.random() = RandomGenerator(3);
    buildColumn(sim, 0.012, 60, 0.1, 0.5, wallMu);
    settle(sim, 1.5);
    const double start = sim.time(), drop = 0.5e-3, speed = 5e-3, duration = drop / speed;
    sim.walls()[0].setPrescribedMotion(
        [=](double t) { return Vec3(0, 0, -speed * std::clamp(t - start, 0.0, duration)); },
        [=](double t) { return Vec3(0, 0, t > start && t < start + duration ? -speed : 0.0); });
    while (sim.time() < start + duration) {
        sim.timeStep();
    }
    const double kinetic = settle(sim, 1.5);
    EXPECT_EQ(sim.walls()[0].velocity().z(), 0.0) << "the base has stopped";
    const WallLoad load = averageLoad(sim, 500);
    const double w = weight(sim);
    std::printf(
        "[ measured ] mu_w = %g column after %.2f s (E_kin,trans = %.1e M g d): base %.5f M g + sides "
        "%.5f M g = %.6f M g (tolerance 1e-3); side walls: vertical / normal force %.4f\n",
        wallMu, sim.time(), kinetic, load.base / w, load.sides / w, (load.base + load.sides) / w,
        load.sides / load.sidesNormal);
    return load;
}
} // namespace

TEST(Column, FrictionalWallsShareTheWeightWithTheBase) {
    // mu = mu_w = 0.5, the base lowered: base + side-wall vertical forces = M g within 0.1 %, and the
    // base carries clearly less than the weight (below 0.9 M g).
    DPMBase sim;
    const WallLoad load = loweredColumn(sim, 0.5);
    const double w = weight(sim);
    EXPECT_NEAR((load.base + load.sides) / w, 1.0, 1e-3);
    EXPECT_LT(load.base / w, 0.9);
    EXPECT_GT(load.sides / w, 0.1);
}

TEST(Column, FrictionlessWallsLeaveTheWholeWeightToTheBase) {
    // Frictional grains (mu = 0.5) but mu_w = 0, the same lowering of the base: Janssen's limit
    // mu_w -> 0, no wall can hold grains up, so the base carries M g within 0.1 % and the side walls'
    // vertical force is below 1e-9 M g.
    DPMBase sim;
    const WallLoad load = loweredColumn(sim, 0.0);
    const double w = weight(sim);
    EXPECT_NEAR(load.base / w, 1.0, 1e-3);
    EXPECT_LT(std::abs(load.sides) / w, 1e-9);
}

TEST(Column, VeryLargeWallFrictionIsLimitedByTheGrains) {
    // mu_w = 10, the same lowering. Janssen's formula with mu_w = 10 (lambda = W / (4 K mu_w), about
    // a twentieth of the width) would put almost no load on the base; but Janssen assumes the wall
    // friction fully mobilised, and a grain at a wall can roll and slide on its neighbours (mu = 0.5),
    // so the friction actually mobilised, vertical over normal wall force, stays far below mu_w:
    // below 1 (measured 0.12, and 0.20 at mu_w = 0.5; the base then carries 0.48 and 0.34 M g: more
    // wall friction does not mean less load on the base in one lowered packing). What holds: force
    // balance (base + walls = M g within 0.1 %) and a clear share on the walls (base below 0.9 M g).
    DPMBase sim;
    const WallLoad load = loweredColumn(sim, 10.0);
    const double w = weight(sim);
    EXPECT_NEAR((load.base + load.sides) / w, 1.0, 1e-3);
    EXPECT_LT(load.base / w, 0.9);
    EXPECT_GT(load.sides / load.sidesNormal, 0.0);
    EXPECT_LT(load.sides / load.sidesNormal, 1.0);
}
