// Physical checks of the Janssen drivers on small, fast beds (paper's box and grains, soft
// contacts): where the weight goes in a settled bed, and what the moving and free walls do.

#include "FreeWallJanssen.h"
#include "JanssenTestSupport.h"
#include "MovingWallJanssen.h"
#include "StaticBedJanssen.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <numeric>

using namespace janssen;
using namespace janssen::testing;

namespace {

/// One bed of 600 grains, poured once and shared by the dynamic tests through its bed file.
class JanssenDriver : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        directory_ = freshDirectory("shared-bed");
        StaticBedJanssen bed;
        ASSERT_EQ(runDriver(bed, directory_, fastSettings(600)), 0);
        bedFile_ = (directory_ / "StaticBed_bed.restart").string();
        settledBaseRatio_ = bed.baseForce() / bed.weight();
        settledBalance_ = (bed.baseForce() + bed.sideWallVerticalForce() - bed.weight()) / bed.weight();
    }
    static std::vector<std::string> fromBed(std::vector<std::string> extra) {
        auto settings = fastSettings(600);
        settings.push_back("fill.bed_file=" + bedFile_);
        settings.insert(settings.end(), extra.begin(), extra.end());
        return settings;
    }
    static inline std::filesystem::path directory_;
    static inline std::string bedFile_;
    static inline double settledBaseRatio_ = 0.0;
    static inline double settledBalance_ = 0.0;
};

double mean(const std::vector<double>& values, std::size_t begin, std::size_t end) {
    return std::accumulate(values.begin() + static_cast<std::ptrdiff_t>(begin),
                           values.begin() + static_cast<std::ptrdiff_t>(end), 0.0) /
           static_cast<double>(end - begin);
}

std::string fileText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs `Driver` with `settings` twice, with quiet stretches and without, and expects the same CSV
/// bytes and the same final grains, and most steps taken in stretches.
template <class Driver>
void expectQuietStretchesChangeNothing(const std::string& name, std::vector<std::string> settings) {
    Driver single;
    Driver quiet;
    const auto singleDirectory = freshDirectory(name + "-single");
    const auto quietDirectory = freshDirectory(name + "-quiet");
    settings.push_back("time.quiet_stretches=false");
    ASSERT_EQ(runDriver(single, singleDirectory, settings), 0);
    settings.back() = "time.quiet_stretches=true";
    ASSERT_EQ(runDriver(quiet, quietDirectory, settings), 0);
    EXPECT_EQ(single.stepsInQuietStretches(), 0u);
    // All steps but those at the CSV's ten samples per 250-step row and the drivers' checks.
    EXPECT_GT(static_cast<double>(quiet.stepsInQuietStretches()), 0.8 * static_cast<double>(quiet.step()));
    ASSERT_EQ(single.step(), quiet.step());
    const std::string csvName = single.name() + ".csv";
    const std::string csv = fileText(singleDirectory / csvName);
    EXPECT_GT(csv.size(), 1000u);
    EXPECT_TRUE(csv == fileText(quietDirectory / csvName)) << "the CSV files differ";
    ASSERT_EQ(single.particles().size(), quiet.particles().size());
    for (std::size_t i = 0; i < single.particles().size(); ++i) {
        ASSERT_EQ(single.particles().position[i], quiet.particles().position[i]) << "particle " << i;
        ASSERT_EQ(single.particles().velocity[i], quiet.particles().velocity[i]) << "particle " << i;
        ASSERT_EQ(single.particles().angularVelocity[i], quiet.particles().angularVelocity[i])
            << "particle " << i;
    }
}

} // namespace

TEST(JanssenStaticBed, FrictionlessWallsPutTheWholeWeightOnTheBase) {
    // With mu_w = 0 the side walls can hold no weight: F_base = M g within 1 % once at rest.
    StaticBedJanssen bed;
    auto settings = fastSettings(300);
    settings.push_back("species.wall_friction=0");
    ASSERT_EQ(runDriver(bed, freshDirectory("frictionless"), settings), 0);
    EXPECT_NEAR(bed.baseForce() / bed.weight(), 1.0, 0.01);
}

TEST_F(JanssenDriver, FrictionalWallsCarryPartOfTheWeightAndTheForcesBalance) {
    // mu_w = 0.5 in the paper's box, bed ~4 box widths tall: the walls hold a clear share of the
    // weight (the base carries less than 90 %), and F_base + side-wall friction = M g within 1 %.
    EXPECT_LT(settledBaseRatio_, 0.9);
    EXPECT_GT(settledBaseRatio_, 0.2);
    EXPECT_LT(std::abs(settledBalance_), 0.01);
}

TEST_F(JanssenDriver, MovingWallMovesAtExactlyTheSetVelocityAndTheBaseLoadRises) {
    MovingWallJanssen run;
    const auto directory = freshDirectory("moving");
    ASSERT_EQ(runDriver(run, directory, fromBed({"wall.velocity=0.1", "wall.end_width=0.075"})), 0);
    const auto csv = readCsv(directory / "MovingWall.csv");
    const auto& time = csv.at("time");
    const auto& width = csv.at("W");
    const auto& base = csv.at("F_base_over_weight");
    ASSERT_GT(time.size(), 20u);
    // W is linear in time, so its interval average is its value at the interval's mean time: every
    // full row lies on W0 + v (t - t0) to round-off (1e-9 m), t0 the start of the stroke.
    ASSERT_TRUE(run.settledTime().has_value());
    const double start = *run.settledTime();
    for (std::size_t k = 0; k + 1 < time.size(); ++k) {
        EXPECT_NEAR(width[k], 0.025 + 0.1 * (time[k] - start), 1e-9) << "row " << k;
    }
    EXPECT_NEAR(run.width(), 0.075, 0.1 * 2e-5 + 1e-12); // stops within one step of the end width
    // The bed spreads and gets lower, so the walls hold less: F_base / M g over the last fifth of
    // the stroke exceeds that over the first fifth.
    const std::size_t fifth = time.size() / 5;
    EXPECT_GT(mean(base, time.size() - fifth, time.size()), mean(base, 0, fifth) + 0.05);
}

TEST_F(JanssenDriver, QuietStretchesGiveTheCsvAndTrajectoryOfSingleStepsBitForBit) {
    // The time loop takes the steps in which neither the driver's hooks nor the output have work as
    // quiet stretches (DPMBase::quietTimeSteps) and reads the CSV's wall columns between their
    // steps. That must change nothing: the same CSV bytes and the same final grains, on one and two
    // threads, in a stroke (from the shared bed) and in a pour (which checks for rest every 1 ms).
    for (const std::string threads : {"1", "2"}) {
        SCOPED_TRACE(threads + " thread(s)");
        expectQuietStretchesChangeNothing<MovingWallJanssen>(
            "stroke-" + threads, fromBed({"wall.end_width=0.03", "parallel.threads=" + threads}));
        auto pour = fastSettings(150);
        pour.push_back("parallel.threads=" + threads);
        expectQuietStretchesChangeNothing<StaticBedJanssen>("pour-" + threads, pour);
    }
}

TEST_F(JanssenDriver, QuietStretchesGiveAFreeWallsRunBitForBit) {
    // The free wall's stroke takes quiet stretches too: the wall notes in every step when it last
    // moved, so the earliest end of its rest is known, and W is compared with the end width at the
    // 1 ms checks only. A light wall that is pushed out and comes to rest, on one and two threads,
    // and one that the end width stops. The CSV's rows are ten times longer than in the other
    // tests, so that its samples (every 250 steps) do not end the stretches before the checks
    // (every 50) and the rest's end falls inside a stretch unless it is foretold.
    for (const std::string threads : {"1", "2"}) {
        SCOPED_TRACE(threads + " thread(s)");
        expectQuietStretchesChangeNothing<FreeWallJanssen>(
            "free-" + threads, fromBed({"free_wall.mass_ratio=0.0625", "output.csv_interval=0.05",
                                        "parallel.threads=" + threads}));
    }
    expectQuietStretchesChangeNothing<FreeWallJanssen>(
        "free-end",
        fromBed({"free_wall.mass_ratio=0.0625", "free_wall.end_width=0.03", "output.csv_interval=0.05"}));
}

TEST_F(JanssenDriver, HeavyFreeWallStaysLightFreeWallMovesThenStops) {
    // This poured bed pushes on the wall with about 2.3 M_p g (measured), so a wall ten times heavier
    // than the bed is held by its base friction (0.5 x 10 M_p g): it never moves.
    FreeWallJanssen heavy;
    ASSERT_EQ(runDriver(heavy, freshDirectory("free-heavy"), fromBed({"free_wall.mass_ratio=10"})), 0);
    EXPECT_EQ(heavy.width(), 0.025);
    // One sixteenth of the bed's mass: pushed out by more than a diameter, then at rest.
    FreeWallJanssen light;
    ASSERT_EQ(runDriver(light, freshDirectory("free-light"), fromBed({"free_wall.mass_ratio=0.0625"})), 0);
    EXPECT_GT(light.width(), 0.025 + 5e-3);
    EXPECT_LT(light.width(), 0.25);
    EXPECT_EQ(light.freeWall().normalSpeed(), 0.0);
}

TEST(JanssenStaticBed, BadConfigIsRefusedWithExitCodeTwo) {
    StaticBedJanssen bed;
    auto settings = fastSettings(300);
    settings.push_back("species.restitution=1.5");
    EXPECT_EQ(runDriver(bed, freshDirectory("bad-config"), settings), 2);
}

TEST(JanssenStaticBed, ParticlesThatCannotFitAreAnError) {
    // A box 4 mm wide cannot hold 5 mm grains: the run refuses to start (non-zero exit, no crash).
    StaticBedJanssen bed;
    auto settings = fastSettings(300);
    settings.push_back("box.width=0.004");
    EXPECT_NE(runDriver(bed, freshDirectory("overfull"), settings), 0);
}

TEST(JanssenStaticBed, WritesCoarseGrainedProfilesWhenAsked) {
    // With cg.profiles on, the settled bed's sigma_zz profile, at the lowest point that is a full
    // kernel cutoff (3 w) above the base, times the base area, is within 15 % of F_base: between
    // there and the base the walls carry only a thin layer's share of the weight (6 % of the bed).
    StaticBedJanssen bed;
    const auto directory = freshDirectory("cg-profiles");
    auto settings = fastSettings(300);
    settings.push_back("cg.profiles=true");
    settings.push_back("cg.interval=10");
    ASSERT_EQ(runDriver(bed, directory, settings), 0);
    std::ifstream in(directory / "StaticBed_settled_profile.csv");
    ASSERT_TRUE(in.good());
    std::string line;
    std::vector<std::string> header;
    double sigmaAtCutoff = -1.0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        std::stringstream row(line);
        std::vector<std::string> cells;
        for (std::string cell; std::getline(row, cell, ',');) {
            cells.push_back(cell);
        }
        if (header.empty()) {
            header = cells;
            continue;
        }
        const auto column = [&](const std::string& name) {
            const auto found = std::find(header.begin(), header.end(), name);
            EXPECT_NE(found, header.end()) << name;
            return std::stod(cells[static_cast<std::size_t>(found - header.begin())]);
        };
        if (sigmaAtCutoff < 0.0 && column("z") >= 3 * 2.5e-3) {
            sigmaAtCutoff = column("sigma_zz");
            EXPECT_GT(column("volumeFraction"), 0.3);
        }
    }
    const double area = 0.025 * 0.025;
    EXPECT_NEAR(sigmaAtCutoff * area / bed.baseForce(), 1.0, 0.15);
}

TEST_F(JanssenDriver, LoadedBedSettlesAgainUnderStifferContactsWhenAsked) {
    // fill.resettle: the tc = 1e-3 s bed, loaded with tc = 3e-4 s, must come to rest again before
    // the run goes on, and its overlaps shrink with the stiffness, as (tc'/tc)^2 = 0.09 for the
    // same forces. The forces need not stay the same: the re-settled bed can lock with the walls
    // pulling it down (one fill of this bed carried 4.5 M g on the base afterwards, another 0.96).
    // The largest overlap sits at the base, so it is compared per unit of base load: below 0.2
    // of the loaded bed's (measured 0.09 and 0.16 for those two fills).
    const auto loaded = readCsv(directory_ / "StaticBed.csv").at("max_relative_overlap").back();
    StaticBedJanssen bed;
    const auto directory = freshDirectory("resettle");
    ASSERT_EQ(runDriver(bed, directory, fromBed({"species.contact_time=3e-4", "fill.resettle=true"})), 0);
    ASSERT_TRUE(bed.settledTime().has_value());
    EXPECT_GE(*bed.settledTime(), 0.05); // at least fill.rest_time at rest
    const auto resettled = readCsv(directory / "StaticBed.csv").at("max_relative_overlap").back();
    const double resettledBaseRatio = bed.baseForce() / bed.weight();
    EXPECT_LT(resettled / resettledBaseRatio, 0.2 * loaded / settledBaseRatio_);
    EXPECT_TRUE(std::filesystem::exists(directory / "StaticBed_bed.restart"));
    EXPECT_LT(std::abs(bed.baseForce() + bed.sideWallVerticalForce() - bed.weight()) / bed.weight(), 0.01);
    // Without fill.resettle the loaded bed counts as settled after its first step, and is not
    // written again.
    StaticBedJanssen asLoaded;
    const auto other = freshDirectory("no-resettle");
    ASSERT_EQ(runDriver(asLoaded, other, fromBed({"species.contact_time=3e-4"})), 0);
    EXPECT_DOUBLE_EQ(*asLoaded.settledTime(), asLoaded.timeStepSize());
    EXPECT_FALSE(std::filesystem::exists(other / "StaticBed_bed.restart"));
}
