#pragma once
/// \file PourScene.h
/// A scene of the unit tests: 400 grains poured into a 0.03 x 0.03 m box with frictional walls,
/// one of which (x1) may move out. The grains fall, collide and pack, so the run exercises
/// friction, wall contacts and list rebuilds whose lists grow as the grains pack.

#include "DPMBase.h"
#include "Particles/RandomInsertion.h"

namespace janssen {

/// The pour (see the file comment) on `threads` threads, renumbered every `sortInterval` steps
/// (0: never), with or without friction, with the x1 wall moving out at 0.05 m/s or fixed.
class Pour : public DPMBase {
public:
    explicit Pour(unsigned threads, std::uint64_t sortInterval = 0, bool friction = true,
                  bool movingWall = true)
        : friction_(friction), movingWall_(movingWall) {
        interactions().setThreadCount(threads);
        setSortInterval(sortInterval);
    }
    void setupInitialConditions() override {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-3;
        law.restitution = 0.5;
        law.slidingFriction = friction_ ? 0.5 : 0.0;
        const auto grain = species().add({"grain", 2500.0, LinearViscoelasticFrictionLaw(law)});
        law.slidingFriction = friction_ ? 0.3 : 0.0;
        const auto wall = species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
        species().setPairLaw(grain, wall, LinearViscoelasticFrictionLaw(law));
        walls().emplace<InfiniteWall>("base", wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("x0", wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        InfiniteWall& x1 = walls().emplace<InfiniteWall>("x1", wall, Vec3(1, 0, 0), Vec3(0.03, 0, 0));
        if (movingWall_) {
            x1.setConstantVelocity(Vec3(0.05, 0, 0));
        }
        walls().emplace<InfiniteWall>("y0", wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        walls().emplace<InfiniteWall>("y1", wall, Vec3(0, 1, 0), Vec3(0, 0.03, 0));
        RandomInsertionSettings insertion;
        insertion.count = 400;
        insertion.species = grain;
        random() = RandomGenerator(3);
        insertRandomSpheres(particles(), {Vec3(0, 0, 0), Vec3(0.03, 0.03, 0.12)}, insertion, random());
    }

private:
    bool friction_;
    bool movingWall_;
};

} // namespace janssen
