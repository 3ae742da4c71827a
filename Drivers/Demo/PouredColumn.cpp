/// \file PouredColumn.cpp
/// A small demonstration driver: particles poured into a narrow square box settle under gravity,
/// and the base carries only part of their weight because the frictional side walls hold the rest
/// (the Janssen effect). Prints the force balance when the bed is at rest.
///
///     PouredColumn --config Drivers/Demo/PouredColumn.ini --output out --set walls.friction=0.3
///
/// Its keys are in [column], [particles], [species] and [walls]; `PouredColumn --help` lists them.

#include "DPMBase.h"
#include "Particles/RandomInsertion.h"

#include <cstdio>

using namespace janssen;

class PouredColumn : public DPMBase {
public:
    void declareConfig(ConfigSchema& schema) override {
        DPMBase::declareConfig(schema);
        schema.setDefault("output.name", std::string("PouredColumn"));
        schema.setDefault("time.max", 1.5);

        schema.addDouble("column.width", 0.025, "m", "width and depth of the square box", Range::positive());
        schema.addDouble("column.fill_height", 0.2, "m", "height of the region the particles start in",
                         Range::positive());
        schema.addDouble("column.pour_time", 0.3, "s",
                         "time before the run may end because the bed is at rest", Range::nonNegative());
        schema.addDouble("column.rest_threshold", 1e-8, "",
                         "the bed is at rest below this kinetic energy / (M g d)", Range::positive());

        schema.addInteger("particles.count", 400, "", "number of particles", Range::atLeast(1));
        schema.addDouble("particles.diameter", 5e-3, "m", "mean particle diameter", Range::positive());
        schema.addDouble("particles.polydispersity", 0.05, "",
                         "diameters uniform in diameter x (1 -+ polydispersity)", Range::rightOpen(0.0, 1.0));
        schema.addDouble("particles.density", 2500.0, "kg/m^3", "particle density", Range::positive());

        schema.addDouble("species.contact_time", 1e-4, "s", "contact duration of a collision",
                         Range::positive());
        schema.addDouble("species.restitution", 0.8, "", "normal coefficient of restitution",
                         Range::leftOpen(0.0, 1.0));
        schema.addDouble("species.friction", 0.5, "", "particle-particle sliding friction",
                         Range::nonNegative());
        schema.addDouble("walls.friction", 0.5, "", "particle-wall sliding friction", Range::nonNegative());
    }

    void setupInitialConditions() override {
        const double width = config().get<double>("column.width");
        const double diameter = config().get<double>("particles.diameter");
        const double density = config().get<double>("particles.density");

        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = config().get<double>("species.contact_time");
        law.restitution = config().get<double>("species.restitution");
        law.slidingFriction = config().get<double>("species.friction");
        const SpeciesIndex glass = species().add({"glass", density, LinearViscoelasticFrictionLaw(law)});
        law.slidingFriction = config().get<double>("walls.friction");
        const SpeciesIndex wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        species().setPairLaw(glass, wall, LinearViscoelasticFrictionLaw(law));

        walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("left", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("right", wall, Vec3(1, 0, 0), Vec3(width, 0, 0));
        walls().emplace<InfiniteWall>("front", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("back", wall, Vec3(0, 1, 0), Vec3(0, width, 0));

        RandomInsertionSettings insertion;
        insertion.count = config().get<std::size_t>("particles.count");
        insertion.meanDiameter = diameter;
        insertion.polydispersity = config().get<double>("particles.polydispersity");
        insertion.species = glass;
        insertion.density = density;
        const double top = diameter + config().get<double>("column.fill_height");
        insertRandomSpheres(particles(), {Vec3(0, 0, diameter), Vec3(width, width, top)}, insertion,
                            random());
        setDomain({Vec3(0, 0, 0), Vec3(width, width, top)});

        csv().addColumn("base_load_ratio", "", [this] { return baseLoadRatio(); });
    }

    bool continueSolve() const override {
        // At rest: kinetic energy below a small fraction of the bed's weight times a diameter.
        const double scale = weight() * config().get<double>("particles.diameter");
        return time() < config().get<double>("column.pour_time") ||
               particles().kineticEnergy() > config().get<double>("column.rest_threshold") * scale;
    }

    void actionsAfterSolve() override {
        double sideFriction = 0.0;
        for (std::size_t w = 1; w < walls().size(); ++w) {
            sideFriction += walls()[w].force().z();
        }
        const double base = -walls()[0].force().z();
        std::printf("%s after %.3f s (%llu steps of %.2e s), %zu particles, weight M g = %.4f N\n",
                    continueSolve() ? "not yet at rest" : "settled", time(),
                    static_cast<unsigned long long>(step()), timeStepSize(), particles().size(), weight());
        std::printf("base force F_base = %.4f N = %.4f M g; side walls carry %.4f N; balance error %.2e\n",
                    base, base / weight(), -sideFriction, (base - sideFriction - weight()) / weight());
    }

private:
    double weight() const { return particles().totalMass() * gravity().norm(); }
    /// The fraction of the weight the base carries (1 without wall friction).
    double baseLoadRatio() const { return -walls()[0].force().z() / weight(); }
};

int main(int argc, char** argv) {
    PouredColumn run;
    return run.solve(argc, argv);
}
