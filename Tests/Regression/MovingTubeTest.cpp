// The sign of the moving-tube effect (Bertho et al. 2003; Drivers/Tutorials/MovingTube): side walls
// sliding up along a resting bed hold part of its weight, so the base carries less than M g; walls
// sliding down drag the grains onto the base, which then carries more than M g.

#include "MovingTube.h"
#include "JanssenTestSupport.h"

#include <numeric>

using namespace janssen;
using namespace janssen::testing;

namespace {

/// A small, fast tube: 300 grains (a bed about two tube widths tall), soft contacts (tc = 1e-3 s).
std::vector<std::string> smallTube() {
    return {"particles.count=300",   "species.contact_time=1e-3", "output.csv_interval=0.005",
            "output.vtk_interval=0", "output.progress=false",     "random.seed=7"};
}

/// The mean of the CSV's apparent_mass_over_mass over the rows in the second half of the move.
double meanOverSecondHalf(const std::map<std::string, std::vector<double>>& csv) {
    const auto& ratio = csv.at("apparent_mass_over_mass");
    const std::size_t begin = ratio.size() / 2;
    return std::accumulate(ratio.begin() + static_cast<std::ptrdiff_t>(begin), ratio.end(), 0.0) /
           static_cast<double>(ratio.size() - begin);
}

} // namespace

TEST(MovingTube, WallsMovingUpLightenTheBaseAndWallsMovingDownLoadIt) {
    const auto directory = freshDirectory("moving-tube");
    MovingTube pour;
    ASSERT_EQ(runDriver(pour, directory / "bed", smallTube()), 0);
    const std::string bed = (directory / "bed" / "MovingTube_bed.restart").string();
    const double settled = pour.apparentMass() / pour.mass();

    auto moving = [&](const std::string& velocity, const std::string& folder) {
        MovingTube run;
        auto settings = smallTube();
        settings.push_back("tube.bed_file=" + bed);
        settings.push_back("tube.wall_velocity=" + velocity);
        settings.push_back("tube.move_time=0.1");
        EXPECT_EQ(runDriver(run, directory / folder, settings), 0);
        // The walls moved at exactly the set velocity for the set time (to within one step).
        EXPECT_NEAR(run.wallShift(), std::stod(velocity) * 0.1, std::abs(std::stod(velocity)) * 2e-5 + 1e-15);
        return meanOverSecondHalf(readCsv(directory / folder / "MovingTube.csv"));
    };
    const double up = moving("1e-2", "up");
    const double down = moving("-1e-2", "down");
    std::printf("apparent mass / mass: settled %.3f, walls up %.3f, walls down %.3f\n", settled, up, down);

    // Tolerances: a margin of 10 % of the weight on each side of M g, far outside the row-to-row
    // noise of these means (measured: below 1 %), and far inside the Janssen predictions.
    EXPECT_LT(up, 0.9);
    EXPECT_GT(down, 1.1);
    // Moving the walls moves the load away from the settled value in the direction of the drag.
    EXPECT_LT(up, settled);
    EXPECT_GT(down, settled);
}

TEST(MovingTube, ABedOfAnotherWidthIsRefused) {
    const auto directory = freshDirectory("moving-tube-width");
    MovingTube pour;
    auto settings = smallTube();
    settings.push_back("particles.count=20");
    ASSERT_EQ(runDriver(pour, directory / "bed", settings), 0);
    MovingTube run;
    settings.push_back("tube.bed_file=" + (directory / "bed" / "MovingTube_bed.restart").string());
    settings.push_back("tube.width=0.03");
    EXPECT_EQ(runDriver(run, directory / "run", settings), 2);
}
