/// \file PouredColumn.cpp
/// A small demonstration driver: particles poured into a narrow square box settle under gravity,
/// and the base carries only part of their weight because the frictional side walls hold the rest
/// (the Janssen effect). Prints the force balance when the bed is at rest.

#include "DPMBase.h"
#include "Particles/RandomInsertion.h"

#include <cstdio>
#include <iostream>

using namespace janssen;

class PouredColumn : public DPMBase {
public:
    double width = 0.025;          // box width and depth [m]
    std::size_t particleCount = 400;
    double wallFriction = 0.5;

    void setupInitialConditions() override {
        setName("PouredColumn");
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-4;
        law.restitution = 0.8;
        law.slidingFriction = 0.5;
        const SpeciesIndex glass = species().add({"glass", 2500.0, LinearViscoelasticFrictionLaw(law)});
        law.slidingFriction = wallFriction;
        const SpeciesIndex wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        species().setPairLaw(glass, wall, LinearViscoelasticFrictionLaw(law));

        walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("left", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("right", wall, Vec3(1, 0, 0), Vec3(width, 0, 0));
        walls().emplace<InfiniteWall>("front", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("back", wall, Vec3(0, 1, 0), Vec3(0, width, 0));

        RandomInsertionSettings insertion;
        insertion.count = particleCount;
        insertion.species = glass;
        insertion.density = 2500.0;
        const double height = 0.2;
        insertRandomSpheres(particles(), {Vec3(0, 0, 0.005), Vec3(width, width, 0.005 + height)}, insertion, random());
        setTimeMax(1.5);
        setOutputInterval(0.1);
    }

    void writeOutput() override {
        const double weight = particles().totalMass() * gravity().norm();
        std::printf("t = %5.2f s  kinetic energy %.3e J  F_base / M g = %.4f\n", time(), particles().kineticEnergy(),
                    -walls()[0].force().z() / weight);
    }

    bool continueSolve() const override {
        // At rest: kinetic energy below 1e-8 of the bed's weight times a diameter, after the pour.
        const double scale = particles().totalMass() * gravity().norm() * 5e-3;
        return time() < 0.3 || particles().kineticEnergy() > 1e-8 * scale;
    }
};

int main() {
    PouredColumn run;
    const int status = run.solve();
    if (status != 0) {
        return status;
    }
    const double weight = run.particles().totalMass() * run.gravity().norm();
    double sideFriction = 0.0;
    for (std::size_t w = 1; w < run.walls().size(); ++w) {
        sideFriction += run.walls()[w].force().z();
    }
    const double base = -run.walls()[0].force().z();
    std::printf("settled after %.3f s (%llu steps of %.2e s), %zu particles, weight M g = %.4f N\n", run.time(),
                static_cast<unsigned long long>(run.step()), run.timeStepSize(), run.particles().size(), weight);
    std::printf("base force F_base = %.4f N = %.4f M g; side walls carry %.4f N; balance error %.2e\n", base,
                base / weight, -sideFriction, (base - sideFriction - weight) / weight);
    return 0;
}
