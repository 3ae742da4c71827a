// The time step: by default tc/50 of the smallest contact time among the species pairs the scene
// uses; a step above tc/5 is refused with a message naming dt and tc; and a NaN in the state makes
// solve() stop with exit code 3 and dump the state, instead of crashing or writing NaN as output.

#include "DPMBase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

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

TEST(TimeStep, NaNStopsTheRunWithCode3AndDumpsTheState) {
    // solve() returns 3 in the step the NaN appears, writes <output>/<name>_blowup.csv with one row
    // per particle (the NaN visible in it), and never hands a non-finite state to writeOutput.
    std::string pattern = (std::filesystem::temp_directory_path() / "janssen_timestep_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    const std::filesystem::path directory = pattern;
    NaNInjection sim;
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
