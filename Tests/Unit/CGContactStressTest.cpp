// The contact terms of the CG fields for single contacts, where every sum can be done by hand:
// a compressed pair gives a compression-positive stress f (x) r_ij / V over all space, and a grain
// pressed against a wall that forms a face of the CG domain gives the wall force density and the
// stress of its branch vector from the centre to the wall's surface.

#include "CG/CoarseGraining.h"
#include "DPMBase.h"

#include <gtest/gtest.h>

using namespace janssen;

namespace {

constexpr double radius = 2.5e-3;
const AxisAlignedBox box{Vec3::Zero(), Vec3(0.02, 0.02, 0.02)};

/// A scene without gravity whose forces are computed once, at rest.
class StaticScene : public DPMBase {
public:
    StaticScene() {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-3;
        law.restitution = 0.5;
        law.slidingFriction = 0.5;
        species().add({"glass", 2500.0, LinearViscoelasticFrictionLaw(law)});
        setGravity(Vec3::Zero());
    }
    void computeForcesNow() { refreshForces(); }
};

} // namespace

TEST(CGContactStress, CompressedPairGivesPositiveStressAlongItsBranch) {
    // Fact: over all space (O coordinates, volume V) the contact stress of one pair is f (x) r_ij / V
    // with f the force on i and r_ij = r_i - r_j; for a repulsive contact along x this is
    // sigma_xx = |f| |r_ij| / V > 0: compression positive. Exact up to round-off (1e-12).
    StaticScene scene;
    const double overlap = 1e-5;
    scene.particles().add(Vec3(0.01 + radius - 0.5 * overlap, 0.01, 0.01), radius, 0, 2500.0);
    scene.particles().add(Vec3(0.01 - radius + 0.5 * overlap, 0.01, 0.01), radius, 0, 2500.0);
    scene.computeForcesNow();
    const CGFieldGrid all =
        CoarseGraining(CGGrid(CGCoordinates::O, box, {1, 1, 1}), GaussianFunction(radius)).evaluate(scene);
    const Vec3 force = scene.particles().force[0];
    const Vec3 branch = scene.particles().position[0] - scene.particles().position[1];
    ASSERT_GT(force.x(), 0.0); // particle 0 is pushed away from particle 1, along +x
    const Matrix3 expected = force * branch.transpose() / box.volume();
    EXPECT_LT((all[0].contactStress - expected).norm(), 1e-12 * expected.norm());
    EXPECT_GT(all[0].stress()(0, 0), 0.0);
    EXPECT_TRUE(all[0].interactionForceDensity.isZero(0.0)); // no wall, no boundary force
}

TEST(CGContactStress, WallOnADomainFaceIsCountedAtItsSurface) {
    // Fact: a grain pressed against a side wall at x = 0, with the CG domain's face on that wall.
    // Along averaged directions only what lies inside the domain counts, and the wall's contact is
    // placed on its surface (x = 0), so over all space (O):
    //   int t dV = force of the wall on the grain, and
    //   sigma^c V = f (x) b with b = r_i - c from the wall surface to the centre, |b| = r - delta.
    // With the overlap's midpoint (half an overlap inside the wall) the force would be lost.
    // Exact up to round-off (1e-12). A Z profile (x averaged) likewise integrates to the force, up to
    // the midpoint rule's error for Lucy: its third derivative jumps by 24 C / c^3 at r = +-c and by
    // 96 C / c^3 at r = 0 (the |r|^3 term), C = 5 / 4c, so by Euler-Maclaurin the error is at most
    // (1/30) / 4! x 144 x 5/4 x (h/c)^4 = 0.25 (h/c)^4 = 1.6e-6 at h/c = 1/20: tolerance 2e-6.
    StaticScene scene;
    scene.walls().emplace<InfiniteWall>("left", 0, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    const double overlap = 2e-5;
    scene.particles().add(Vec3(radius - overlap, 0.01, 0.01), radius, 0, 2500.0);
    scene.computeForcesNow();
    const Vec3 wallOnGrain = -scene.walls()[0].force();
    ASSERT_GT(wallOnGrain.x(), 0.0);

    const CGFieldGrid all =
        CoarseGraining(CGGrid(CGCoordinates::O, box, {1, 1, 1}), GaussianFunction(radius)).evaluate(scene);
    EXPECT_LT((all[0].interactionForceDensity * box.volume() - wallOnGrain).norm(),
              1e-12 * wallOnGrain.norm());
    const Vec3 branch(radius - overlap, 0.0, 0.0);
    const Matrix3 expected = wallOnGrain * branch.transpose() / box.volume();
    EXPECT_LT((all[0].contactStress - expected).norm(), 1e-12 * expected.norm());

    const CGFieldGrid profile =
        CoarseGraining(CGGrid(CGCoordinates::Z, box, {1, 1, 80}), LucyFunction(2.0 * radius)).evaluate(scene);
    EXPECT_LT((profile.integral().interactionForceDensity - wallOnGrain).norm(), 2e-6 * wallOnGrain.norm());
}
