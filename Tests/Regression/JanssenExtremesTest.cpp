// Very fast walls (1 and 5 m/s, 200 and 1000 d/s): nothing leaves the box, no grain is lost (the
// particle count and total mass at the end of the stroke are those at its start, to round-off),
// and the bed detaches from the wall, as the paper describes for its fastest wall (a gap opens).

#include "JanssenTestSupport.h"
#include "MovingWallJanssen.h"

#include <algorithm>

using namespace janssen;
using namespace janssen::testing;

namespace {
/// The moving-wall driver, noting the bed's particle count and mass when the stroke starts.
class ObservedMovingWall : public MovingWallJanssen {
public:
    std::size_t countAtStart = 0;
    double massAtStart = 0.0;

protected:
    bool startStroke() override {
        countAtStart = particles().size();
        massAtStart = particles().totalMass();
        return MovingWallJanssen::startStroke();
    }
};

void checkFastWall(double velocity, double minimumGap) {
    ObservedMovingWall run;
    auto settings = fastSettings(300);
    settings.push_back("wall.velocity=" + std::to_string(velocity));
    settings.push_back("wall.end_width=0.1");
    ASSERT_EQ(runDriver(run, freshDirectory("fast-wall-" + std::to_string(velocity)), settings), 0);
    const auto& particles = run.particles();
    ASSERT_EQ(particles.size(), 300u);
    EXPECT_EQ(run.countAtStart, 300u);
    EXPECT_NEAR(particles.totalMass(), run.massAtStart, 1e-12 * run.massAtStart);
    double rightmost = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const Vec3& x = particles.position[i];
        const double r = particles.radius[i];
        // Inside the box: no centre beyond any wall (an overlap of a few per cent of r is a contact).
        EXPECT_GT(x.x(), 0.0) << "particle " << i;
        EXPECT_LT(x.x(), run.width()) << "particle " << i;
        EXPECT_GT(x.y(), 0.0) << "particle " << i;
        EXPECT_LT(x.y(), run.depth()) << "particle " << i;
        EXPECT_GT(x.z(), 0.0) << "particle " << i;
        rightmost = std::max(rightmost, x.x() + r);
    }
    EXPECT_GT(run.width() - rightmost, minimumGap) << "the bed should have lost contact with the wall";
    EXPECT_EQ(run.walls().find("x1")->force().norm(), 0.0); // nothing touches the wall any more
}
} // namespace

TEST(JanssenExtremes, WallAtOneMetrePerSecondLeavesTheBedBehind) {
    checkFastWall(1.0, 0.01);
}

TEST(JanssenExtremes, WallAtFiveMetresPerSecondLeavesTheBedBehind) {
    checkFastWall(5.0, 0.04);
}
