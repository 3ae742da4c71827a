// The time step: by default tc/50 of the smallest contact time among the species pairs the scene
// uses; a step above tc/5 is refused with a message naming dt and tc; and a NaN in the state makes
// solve() stop with exit code 3 and dump the state, instead of crashing or writing NaN as output.

#include "DPMBase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace janssen;

namespace {

LinearViscoelasticFrictionLaw makeLaw(double tc, double e = 0.8, double mu = 0.5) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = tc;
    p.restitution = e;
    p.slidingFriction = mu;
    return LinearViscoelasticFrictionLaw(p);
}

/// One particle of species A and one of species B resting apart on a base of species W.
void twoSpeciesScene(DPMBase& sim, double tcA, double tcB, double tcWall) {
    const SpeciesIndex a = sim.species().add({"a", 2500.0, makeLaw(tcA)});
    const SpeciesIndex b = sim.species().add({"b", 2500.0, makeLaw(tcB)});
    const SpeciesIndex w = sim.species().add({"wall", 0.0, makeLaw(tcWall)});
    sim.walls().emplace<InfiniteWall>("base", w, Vec3(0, 0, -1), Vec3(0, 0, 0));
    sim.particles().add(Vec3(0, 0, 1e-3), 1e-3, a, 2500.0);
    sim.particles().add(Vec3(0.01, 0, 2e-3), 2e-3, b, 7800.0);
}

std::string format(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

} // namespace

TEST(TimeStep, DefaultIsOneFiftiethOfTheSmallestContactTime) {
    // Species tc: a 1e-3 s, b 5e-4 s, wall 1e-3 s; mixed pairs take the mean (a-b 7.5e-4 s, b-wall
    // 7.5e-4 s). A fourth species with tc = 1e-6 s that no particle or wall uses does not count.
    // Smallest: b-b, 5e-4 s, so dt = 1e-5 s (to round-off, 1e-12 relative).
    DPMBase sim;
    twoSpeciesScene(sim, 1e-3, 5e-4, 1e-3);
    sim.species().add({"unused", 2500.0, makeLaw(1e-6)});
    sim.initialize();
    EXPECT_NEAR(sim.smallestContactTime(), 5e-4, 1e-12 * 5e-4);
    EXPECT_NEAR(sim.timeStepSize(), 1e-5, 1e-12 * 1e-5);
}

TEST(TimeStep, WallPairCanBeTheSmallest) {
    // With a particle-wall law of tc = 2e-4 s set explicitly, that pair sets dt = 4e-6 s.
    DPMBase sim;
    twoSpeciesScene(sim, 1e-3, 5e-4, 1e-3);
    sim.species().setPairLaw(0, 2, makeLaw(2e-4));
    sim.initialize();
    EXPECT_NEAR(sim.timeStepSize(), 2e-4 / 50.0, 1e-12 * 2e-4 / 50.0);
}

TEST(TimeStep, AboveOneFifthOfTheContactTimeIsRefused) {
    // dt = tc/4 with tc = 5e-4 s: initialize() throws std::invalid_argument whose message names the
    // time step (1.25e-4 s) and the contact time (5e-4 s). dt = tc/5 exactly is accepted.
    DPMBase tooLarge;
    twoSpeciesScene(tooLarge, 1e-3, 5e-4, 1e-3);
    tooLarge.setTimeStep(5e-4 / 4.0);
    std::string message;
    try {
        tooLarge.initialize();
    } catch (const std::invalid_argument& error) {
        message = error.what();
    }
    ASSERT_FALSE(message.empty()) << "dt = tc/4 was accepted";
    EXPECT_NE(message.find("time step"), std::string::npos) << message;
    EXPECT_NE(message.find(format(1.25e-4)), std::string::npos) << message;
    EXPECT_NE(message.find("tc"), std::string::npos) << message;
    EXPECT_NE(message.find(format(5e-4)), std::string::npos) << message;
    EXPECT_FALSE(tooLarge.isInitialized());

    DPMBase limit;
    twoSpeciesScene(limit, 1e-3, 5e-4, 1e-3);
    limit.setTimeStep(5e-4 / 5.0);
    EXPECT_NO_THROW(limit.initialize());
    EXPECT_DOUBLE_EQ(limit.timeStepSize(), 1e-4);
}

TEST(TimeStep, NonPositiveTimeStepIsRefused) {
    // setTimeStep refuses 0, negative and NaN values with std::invalid_argument.
    DPMBase sim;
    EXPECT_THROW(sim.setTimeStep(0.0), std::invalid_argument);
    EXPECT_THROW(sim.setTimeStep(-1e-5), std::invalid_argument);
    EXPECT_THROW(sim.setTimeStep(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

namespace {

/// Particles bouncing on a base; at step 100 a NaN is put into a velocity before the step.
class NaNInjection : public DPMBase {
public:
    bool outputSawNonFinite = false;
    int outputCalls = 0;

    void setupInitialConditions() override {
        setName("nan_injection");
        const SpeciesIndex s = species().add({"grain", 2500.0, makeLaw(1e-3)});
        walls().emplace<InfiniteWall>("base", s, Vec3(0, 0, -1), Vec3(0, 0, 0));
        for (int i = 0; i < 5; ++i) {
            particles().add(Vec3(3e-3 * i, 0, 2e-3 + 1e-3 * i), 1e-3, s, 2500.0);
        }
        setTimeMax(1.0);
        setTimeStep(2e-5);
        setOutputInterval(2e-5); // every step
    }
    void actionsBeforeTimeStep() override {
        if (step() == 100) {
            particles().velocity[2].y() = std::numeric_limits<double>::quiet_NaN();
        }
    }
    void writeOutput() override {
        ++outputCalls;
        for (std::size_t i = 0; i < particles().size(); ++i) {
            if (!particles().position[i].allFinite() || !particles().velocity[i].allFinite()) {
                outputSawNonFinite = true;
            }
        }
    }
    std::string dumpPath() const { return stateDumpPath(); }
};

} // namespace

namespace {

/// solve() returns 3 in the step the NaN appears, writes <output>/<name>_blowup.csv with one row
/// per particle (the NaN visible in it), and never hands a non-finite state to writeOutput.
void expectTheNaNStopsTheRun(unsigned threads) {
    std::string pattern = (std::filesystem::temp_directory_path() / "janssen_timestep_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    const std::filesystem::path directory = pattern;
    NaNInjection sim;
    sim.interactions().setThreadCount(threads);
    sim.setOutputDirectory(directory.string());
    const int status = sim.solve();
    EXPECT_EQ(status, 3);
    EXPECT_EQ(sim.step(), 101u) << "the run stops in the step that met the NaN";
    EXPECT_FALSE(sim.outputSawNonFinite);
    EXPECT_GE(sim.outputCalls, 100);

    const std::string dump = sim.dumpPath();
    EXPECT_EQ(std::filesystem::path(dump).parent_path(), directory);
    ASSERT_TRUE(std::filesystem::exists(dump)) << dump;
    std::ifstream in(dump);
    std::string line, text;
    int dataRows = 0;
    bool header = false;
    while (std::getline(in, line)) {
        text += line + "\n";
        if (line.rfind("index,", 0) == 0) {
            header = true;
        } else if (header && !line.empty() && line[0] != '#') {
            ++dataRows;
        }
    }
    EXPECT_TRUE(header) << text;
    EXPECT_EQ(dataRows, 5) << text;
    EXPECT_NE(text.find("nan"), std::string::npos) << text;
    std::filesystem::remove_all(directory);
}

} // namespace

TEST(TimeStep, NaNStopsTheRunWithCode3AndDumpsTheState) {
    expectTheNaNStopsTheRun(1);
}

TEST(TimeStep, NaNStopsATwoThreadRunTheSameWay) {
    // Two threads find it inside the step's parallel region, where no exception may leave: the
    // region must end first, computing no forces, and then throw.
    expectTheNaNStopsTheRun(2);
}

TEST(TimeStep, StrongDampingAtOneFifthOfTheContactTimeIsRefused) {
    // e = 0.01: k/m = (pi^2 + ln^2 e)/tc^2 and gamma/m = -2 ln e / tc make the explicit step
    // unstable above dt = 0.169 tc for a single contact (w^2 dt^2 + 2 c dt < 4), below tc/5. Half
    // that limit is allowed: dt = tc/5 is refused with a message naming the stability limit and the
    // species pair, dt = tc/12 (0.083 tc) is accepted.
    auto scene = [](DPMBase& sim) {
        const SpeciesIndex s = sim.species().add({"grain", 2500.0, makeLaw(1e-3, 0.01)});
        sim.walls().emplace<InfiniteWall>("base", s, Vec3(0, 0, -1), Vec3(0, 0, 0));
        sim.particles().add(Vec3(0, 0, 2e-3), 1e-3, s, 2500.0);
    };
    DPMBase tooLarge;
    scene(tooLarge);
    tooLarge.setTimeStepFraction(0.2);
    std::string message;
    try {
        tooLarge.initialize();
    } catch (const std::invalid_argument& error) {
        message = error.what();
    }
    ASSERT_FALSE(message.empty()) << "dt = tc/5 at e = 0.01 was accepted";
    EXPECT_NE(message.find("stability limit"), std::string::npos) << message;
    EXPECT_NE(message.find("'grain'-'grain'"), std::string::npos) << message;

    DPMBase accepted;
    scene(accepted);
    accepted.setTimeStepFraction(1.0 / 12.0);
    EXPECT_NO_THROW(accepted.initialize());
}

namespace {
/// Stiffness mode: k and gamma fixed by the mass of a 1 mm grain, so a grain of 0.1 mm (1/1000 of
/// the mass) sees gamma/m 1000 times larger: overdamped (no contact time at all), and unstable
/// at the big grains' dt = tc/50, where c dt = 1000 x 2 ln 2 / 50 = 27.7.
LinearViscoelasticFrictionLaw stiffnessModeLaw() {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = 1e-3;
    p.restitution = 0.5;
    p.slidingFriction = 0.0;
    p.stiffnessMode = StiffnessMode::ConstantStiffness;
    p.referenceMass = 2500.0 * 4.0 / 3.0 * 3.14159265358979 * 1e-9;
    return LinearViscoelasticFrictionLaw(p);
}
} // namespace

TEST(TimeStep, OverdampedLightPairInStiffnessModeIsRefused) {
    // The light grain's pairs have no contact time (overdamped), so the tc/5 rule alone would let
    // them through; the stability limit refuses dt = tc/50 of the big grains.
    DPMBase sim;
    const SpeciesIndex s = sim.species().add({"grain", 2500.0, stiffnessModeLaw()});
    sim.walls().emplace<InfiniteWall>("base", s, Vec3(0, 0, -1), Vec3(0, 0, 0));
    sim.particles().add(Vec3(0, 0, 1e-3), 1e-3, s, 2500.0);
    sim.particles().add(Vec3(5e-3, 0, 1e-4), 1e-4, s, 2500.0);
    EXPECT_FALSE(std::isfinite(sim.species().pairLaw(s, s).contactTime(sim.particles().mass[1])));
    sim.setTimeStep(1e-3 / 50.0);
    EXPECT_THROW(sim.initialize(), std::invalid_argument);
}

namespace {
/// Big grains resting on a base at a stable dt; at step 100 a 0.1 mm grain is put on the base with
/// a big grain resting on it, exactly above it, so that it cannot escape sideways. The time step
/// was checked at initialisation, before the light grain existed, so its contacts run at an
/// unstable step. CSV every step.
class LateLightGrain : public DPMBase {
public:
    void setupInitialConditions() override {
        const SpeciesIndex s = species().add({"grain", 2500.0, stiffnessModeLaw()});
        walls().emplace<InfiniteWall>("base", s, Vec3(0, 0, -1), Vec3(0, 0, 0));
        for (int i = 0; i < 3; ++i) {
            particles().add(Vec3(3e-3 * i, 0, 1e-3), 1e-3, s, 2500.0);
        }
    }
    void actionsBeforeTimeStep() override {
        if (step() == 100) {
            particles().add(Vec3(0.02, 0, 0.99e-4), 1e-4, 0, 2500.0);
            particles().add(Vec3(0.02, 0, 1.197e-3), 1e-3, 0, 2500.0);
        }
    }
    std::string dumpPath() const { return stateDumpPath(); }
};
} // namespace

TEST(TimeStep, UnstableStepStopsWithCode3AndNeverWritesNaN) {
    // Through the command line with a CSV row every step: the run stops with exit code 3, names the
    // blow-up on stderr, dumps the state, and its CSV (every row written) holds only finite numbers.
    std::string pattern = (std::filesystem::temp_directory_path() / "janssen_unstable_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    const std::filesystem::path directory = pattern;
    LateLightGrain sim;
    std::vector<std::string> arguments{
        "late-light-grain", "--output", directory.string(),         "--set", "time.max=0.1",          "--set",
        "time.step=2e-5",   "--set",    "output.csv_interval=2e-5", "--set", "output.progress=false", "--set",
        "output.name=late"};
    std::vector<char*> argv;
    for (auto& argument : arguments) {
        argv.push_back(argument.data());
    }
    ::testing::internal::CaptureStderr();
    const int status = sim.solve(static_cast<int>(argv.size()), argv.data());
    const std::string messages = ::testing::internal::GetCapturedStderr();
    std::printf("[ measured ] stopped at step %llu: %s\n", static_cast<unsigned long long>(sim.step()),
                messages.c_str());
    EXPECT_EQ(status, 3) << messages;
    EXPECT_NE(messages.find("numerical blow-up"), std::string::npos) << messages;
    EXPECT_NE(messages.find("state dumped to"), std::string::npos) << messages;
    EXPECT_TRUE(std::filesystem::exists(sim.dumpPath())) << sim.dumpPath();
    EXPECT_LE(sim.step(), 1000u) << "detected by the first stability check (every 1000 steps by default)";

    std::ifstream csv(directory / "late.csv");
    ASSERT_TRUE(csv.good()) << "no CSV written";
    std::string line;
    int rows = 0;
    std::getline(csv, line); // header
    while (std::getline(csv, line)) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        ++rows;
        std::stringstream cells(line);
        for (std::string cell; std::getline(cells, cell, ',');) {
            EXPECT_TRUE(std::isfinite(std::stod(cell))) << "row " << rows << ": " << line;
        }
    }
    EXPECT_GE(rows, 100) << "the rows before the light grain came";
    std::filesystem::remove_all(directory);
}
