// Restart files: a run continued from one is the same run, bit for bit, and a file that is
// missing, foreign, of another version, truncated or corrupt is refused with a message that names
// the file and says why.

#include "DPMBase.h"
#include "IO/RestartFile.h"
#include "Particles/RandomInsertion.h"
#include "SameBits.h"
#include "Walls/FreeWall.h"

#include <boost/crc.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using namespace janssen;

namespace {

// ---- The scene: a frictional bed poured into a box whose right wall moves ----

constexpr double boxWidth = 0.03; // [m]

void addSpecies(DPMBase& simulation) {
    LinearViscoelasticFrictionLaw::Parameters law;
    law.contactTime = 1e-3;
    law.restitution = 0.5;
    law.slidingFriction = 0.5;
    const SpeciesIndex glass =
        simulation.species().add({"glass", 2500.0, LinearViscoelasticFrictionLaw(law)});
    law.slidingFriction = 0.3;
    const SpeciesIndex wall = simulation.species().add({"wall", 0.0, LinearViscoelasticFrictionLaw(law)});
    simulation.species().setPairLaw(glass, wall, LinearViscoelasticFrictionLaw(law));
}

enum class WallOrder { AsWritten, Reversed };
/// The right wall either moves inwards at a constant velocity or is a free wall the bed pushes out.
enum class RightWall { ConstantVelocity, Free };

/// The five walls of the box. A restart matches walls by name, so the order may differ.
void addWalls(DPMBase& simulation, WallOrder order = WallOrder::AsWritten,
              RightWall rightWall = RightWall::ConstantVelocity) {
    const SpeciesIndex wall = 1;
    std::vector<std::string> names = {"base", "left", "right", "front", "back"};
    if (order == WallOrder::Reversed) {
        std::reverse(names.begin(), names.end());
    }
    for (const std::string& name : names) {
        if (name == "base") {
            simulation.walls().emplace<InfiniteWall>(name, wall, Vec3(0, 0, -1), Vec3(0, 0, 0));
        } else if (name == "left") {
            simulation.walls().emplace<InfiniteWall>(name, wall, Vec3(-1, 0, 0), Vec3(0, 0, 0));
        } else if (name == "right" && rightWall == RightWall::Free) {
            simulation.walls().emplace<FreeWall>(name, wall, Vec3(1, 0, 0), Vec3(boxWidth, 0, 0), 0.05, 0.1,
                                                 simulation.gravity());
        } else if (name == "right") {
            auto& right =
                simulation.walls().emplace<InfiniteWall>(name, wall, Vec3(1, 0, 0), Vec3(boxWidth, 0, 0));
            right.setConstantVelocity(Vec3(-0.05, 0, 0));
        } else if (name == "front") {
            simulation.walls().emplace<InfiniteWall>(name, wall, Vec3(0, -1, 0), Vec3(0, 0, 0));
        } else {
            simulation.walls().emplace<InfiniteWall>(name, wall, Vec3(0, 1, 0), Vec3(0, boxWidth, 0));
        }
    }
}

void pour(DPMBase& simulation, std::size_t count) {
    RandomInsertionSettings insertion;
    insertion.count = count;
    insertion.species = 0;
    insertion.initialVelocity = Vec3(0, 0, -1.0);
    insertRandomSpheres(simulation.particles(), {Vec3(0, 0, 0), Vec3(boxWidth, boxWidth, 0.1)}, insertion,
                        simulation.random());
}

void run(DPMBase& simulation, std::size_t steps) {
    for (std::size_t s = 0; s < steps; ++s) {
        simulation.timeStep();
    }
}

const std::string sceneConfig = "[scene]\nparticles = 300\nboxWidth = 0.03\n";

void expectSameParticles(const ParticleHandler& a, const ParticleHandler& b) {
    EXPECT_TRUE(sameBits(a.position, b.position)) << "positions";
    EXPECT_TRUE(sameBits(a.velocity, b.velocity)) << "velocities";
    EXPECT_TRUE(sameBits(a.angularVelocity, b.angularVelocity)) << "angular velocities";
    EXPECT_TRUE(sameBits(a.force, b.force)) << "forces";
    EXPECT_TRUE(sameBits(a.torque, b.torque)) << "torques";
    EXPECT_TRUE(sameBits(a.radius, b.radius)) << "radii";
    EXPECT_TRUE(sameBits(a.mass, b.mass)) << "masses";
    EXPECT_TRUE(sameBits(a.inverseMass, b.inverseMass)) << "inverse masses";
    EXPECT_TRUE(sameBits(a.inverseInertia, b.inverseInertia)) << "inverse inertias";
    EXPECT_TRUE(sameBits(a.species, b.species)) << "species";
    EXPECT_EQ(a.id, b.id) << "ids";
    EXPECT_EQ(a.nextId(), b.nextId()) << "next id";
}

bool sameSprings(const std::vector<StoredSpring>& a, const std::vector<StoredSpring>& b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a[k].first != b[k].first || a[k].second != b[k].second ||
            std::memcmp(a[k].spring.data(), b[k].spring.data(), sizeof(Vec3)) != 0) {
            return false;
        }
    }
    return true;
}

/// Every wall's force and origin after every step, by wall name so that wall order does not matter.
struct WallHistory {
    std::vector<std::string> names = {"base", "left", "right", "front", "back"};
    std::vector<Vec3> forces;
    std::vector<Vec3> origins;

    void record(DPMBase& simulation) {
        for (const std::string& name : names) {
            forces.push_back(simulation.walls().find(name)->force());
            origins.push_back(simulation.walls().find(name)->origin());
        }
    }
};

WallHistory runRecordingWalls(DPMBase& simulation, std::size_t steps) {
    WallHistory history;
    for (std::size_t s = 0; s < steps; ++s) {
        simulation.timeStep();
        history.record(simulation);
    }
    return history;
}

// ---- Files ----

/// A fresh directory for each test's files, removed afterwards.
class RestartFileTest : public ::testing::Test {
protected:
    void SetUp() override {
        // Under the working directory (the build tree under CTest), so that builds do not share it.
        directory_ = std::filesystem::current_path() / "restart-test-files" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
        std::filesystem::remove_all(directory_);
        std::filesystem::create_directories(directory_);
    }
    void TearDown() override { std::filesystem::remove_all(directory_); }

    std::string pathOf(const std::string& name) const { return (directory_ / name).string(); }

    /// A small scene run a few steps, written to a restart file; returns its path.
    std::string writeSmallRestartFile(const std::string& name = "small.restart") {
        DPMBase simulation;
        addSpecies(simulation);
        addWalls(simulation);
        pour(simulation, 40);
        simulation.initialize();
        run(simulation, 200);
        const std::string path = pathOf(name);
        writeRestartFile(path, simulation, sceneConfig);
        return path;
    }

    std::filesystem::path directory_;
};

std::vector<unsigned char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// Replaces the trailing CRC-32 so that the file passes its checksum again after an edit.
void resealChecksum(std::vector<unsigned char>& bytes) {
    boost::crc_32_type crc;
    crc.process_bytes(bytes.data(), bytes.size() - 4);
    const std::uint32_t checksum = crc.checksum();
    for (std::size_t b = 0; b < 4; ++b) {
        bytes[bytes.size() - 4 + b] = static_cast<unsigned char>(checksum >> (8 * b));
    }
}

/// Reads `path` expecting a RestartError; returns its message ("" if none was thrown).
std::string refusalOf(const std::string& path) {
    try {
        readRestartFile(path);
    } catch (const RestartError& error) {
        return error.what();
    }
    return "";
}

constexpr std::size_t magicBytes = 16;
constexpr std::size_t headerBytes = magicBytes + 4 + 8;

} // namespace

// ---- Continuing from a restart ----

namespace {
/// Pours a bed, writes a restart after `stepsBefore` steps and runs on for `stepsAfter`; then
/// resumes a fresh simulation from the file, runs the same steps, and compares everything bitwise.
void expectBitwiseContinuation(const std::string& path, RightWall rightWall, std::uint64_t sortInterval = 0) {
    const std::size_t stepsBefore = 4000;
    const std::size_t stepsAfter = 2000;

    DPMBase original;
    original.setSortInterval(sortInterval);
    addSpecies(original);
    addWalls(original, WallOrder::AsWritten, rightWall);
    pour(original, 300);
    original.initialize();
    run(original, stepsBefore);
    writeRestartFile(path, original, sceneConfig);
    // The scene must exercise what a restart has to carry: many sticking and sliding contacts.
    ASSERT_GT(original.interactions().pairSprings().size(), 150u);
    ASSERT_GT(original.interactions().wallSprings().size(), 40u);
    const InfiniteWall& right = *original.walls().find("right");
    ASSERT_GT(right.force().norm(), 0.0) << "the right wall should touch the bed";
    ASSERT_NE(right.origin().x(), boxWidth) << "the right wall should have moved";
    ::testing::Test::RecordProperty("pair_springs",
                                    std::to_string(original.interactions().pairSprings().size()));
    ::testing::Test::RecordProperty("wall_springs",
                                    std::to_string(original.interactions().wallSprings().size()));
    const std::size_t rebuildsBefore = original.interactions().rebuildCount();
    const WallHistory expected = runRecordingWalls(original, stepsAfter);
    ASSERT_GT(original.interactions().rebuildCount(), rebuildsBefore + 5) << "the lists should be rebuilt";
    ::testing::Test::RecordProperty("rebuilds_after_restart",
                                    std::to_string(original.interactions().rebuildCount() - rebuildsBefore));

    DPMBase resumed;
    resumed.setSortInterval(sortInterval);
    addSpecies(resumed);
    addWalls(resumed, WallOrder::AsWritten, rightWall); // a particle sums its wall forces in wall order
    applyRestart(readRestartFile(path), resumed);
    EXPECT_TRUE(resumed.isInitialized());
    const WallHistory actual = runRecordingWalls(resumed, stepsAfter);

    EXPECT_EQ(resumed.step(), original.step());
    EXPECT_EQ(resumed.time(), original.time());
    EXPECT_EQ(resumed.timeStepSize(), original.timeStepSize());
    expectSameParticles(resumed.particles(), original.particles());
    EXPECT_TRUE(sameBits(actual.forces, expected.forces)) << "wall forces after every step";
    EXPECT_TRUE(sameBits(actual.origins, expected.origins)) << "wall positions after every step";
    for (std::size_t k = 0; k < expected.forces.size(); ++k) {
        for (int axis = 0; axis < 3; ++axis) {
            ASSERT_EQ(actual.forces[k][axis], expected.forces[k][axis]) << "wall force entry " << k;
        }
    }
    for (std::size_t i = 0; i < original.particles().size(); ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            ASSERT_EQ(resumed.particles().position[i][axis], original.particles().position[i][axis]);
            ASSERT_EQ(resumed.particles().velocity[i][axis], original.particles().velocity[i][axis]);
            ASSERT_EQ(resumed.particles().angularVelocity[i][axis],
                      original.particles().angularVelocity[i][axis]);
        }
    }
    EXPECT_TRUE(sameSprings(resumed.interactions().pairSprings(), original.interactions().pairSprings()));
    EXPECT_TRUE(sameSprings(resumed.interactions().wallSprings(), original.interactions().wallSprings()));
    EXPECT_EQ(resumed.random().uniform01(), original.random().uniform01()) << "the random stream continues";
}
} // namespace

TEST_F(RestartFileTest, ContinuingFromARestartIsBitwiseTheSameRun) {
    expectBitwiseContinuation(pathOf("bed.restart"), RightWall::ConstantVelocity);
}

TEST_F(RestartFileTest, ContinuingARenumberedRunIsBitwiseTheSameRun) {
    // Renumbered every 700 steps: the file holds the particles in their current order, with ids,
    // and the springs under the current indices; the resumed run renumbers at the same steps.
    expectBitwiseContinuation(pathOf("renumbered-run.restart"), RightWall::ConstantVelocity, 700);
}

TEST_F(RestartFileTest, ContinuingWithAFreeWallIsBitwiseTheSameRun) {
    expectBitwiseContinuation(pathOf("free-wall.restart"), RightWall::Free);
}

TEST_F(RestartFileTest, ReadingGivesBackEveryValueBitwise) {
    DPMBase simulation;
    addSpecies(simulation);
    addWalls(simulation);
    pour(simulation, 60);
    simulation.initialize();
    run(simulation, 1500);
    const std::string path = pathOf("state.restart");
    writeRestartFile(path, simulation, sceneConfig);

    const RestartData data = readRestartFile(path);
    EXPECT_EQ(data.path, path);
    EXPECT_EQ(data.formatVersion, restartFormatVersion);
    EXPECT_EQ(data.time, simulation.time());
    EXPECT_EQ(data.step, simulation.step());
    EXPECT_EQ(data.timeStep, simulation.timeStepSize());
    expectSameParticles(data.particles, simulation.particles());
    ASSERT_EQ(data.walls.size(), simulation.walls().size());
    for (std::size_t w = 0; w < data.walls.size(); ++w) {
        const InfiniteWall& wall = simulation.walls()[w];
        EXPECT_EQ(data.walls[w].name, wall.name());
        EXPECT_EQ(data.walls[w].normal, wall.normal());
        EXPECT_EQ(data.walls[w].origin, wall.origin());
        EXPECT_EQ(data.walls[w].velocity, wall.velocity());
        EXPECT_EQ(data.walls[w].force, wall.force());
        EXPECT_EQ(data.walls[w].torque, wall.torque());
        EXPECT_TRUE(data.walls[w].extra.empty());
    }
    EXPECT_FALSE(data.pairSprings.empty());
    EXPECT_TRUE(sameSprings(data.pairSprings, simulation.interactions().pairSprings()));
    EXPECT_TRUE(sameSprings(data.wallSprings, simulation.interactions().wallSprings()));
    EXPECT_EQ(data.randomState, simulation.random().state());
    EXPECT_EQ(data.config, sceneConfig);
}

TEST_F(RestartFileTest, AResumedSimulationHoldsTheSavedStateBeforeItsFirstStep) {
    DPMBase simulation;
    addSpecies(simulation);
    addWalls(simulation);
    pour(simulation, 60);
    simulation.initialize();
    run(simulation, 1500);
    const std::string path = pathOf("state.restart");
    writeRestartFile(path, simulation, sceneConfig);

    DPMBase resumed;
    addSpecies(resumed);
    addWalls(resumed, WallOrder::Reversed);
    applyRestart(readRestartFile(path), resumed);
    expectSameParticles(resumed.particles(), simulation.particles());
    EXPECT_TRUE(sameSprings(resumed.interactions().pairSprings(), simulation.interactions().pairSprings()));
    EXPECT_EQ(resumed.interactions().wallSprings().size(), simulation.interactions().wallSprings().size());
    EXPECT_EQ(resumed.walls().find("right")->origin(), simulation.walls().find("right")->origin());
    EXPECT_EQ(resumed.walls().find("right")->force(), simulation.walls().find("right")->force());
    const ContactStatistics before = simulation.contactStatistics();
    const ContactStatistics after = resumed.contactStatistics();
    EXPECT_EQ(after.particleContacts, before.particleContacts);
    EXPECT_EQ(after.wallContacts, before.wallContacts);
}

// ---- Walls ----

namespace {
/// A wall with state of its own beyond origin and velocity, as a free wall would have.
class WallWithMemory : public InfiniteWall {
public:
    using InfiniteWall::InfiniteWall;
    std::vector<double> memory;
    std::vector<double> extraState() const override { return memory; }
    void setExtraState(const std::vector<double>& state) override {
        if (state.size() != 2) {
            throw std::invalid_argument("wall '" + name() + "' needs 2 extra values, got " +
                                        std::to_string(state.size()));
        }
        memory = state;
    }
};
} // namespace

TEST_F(RestartFileTest, AWallsExtraStateIsStoredAndRestored) {
    DPMBase simulation;
    addSpecies(simulation);
    auto& wall =
        simulation.walls().add(std::make_unique<WallWithMemory>("base", 1, Vec3(0, 0, -1), Vec3::Zero()));
    wall.memory = {0.25, -0.0};
    pour(simulation, 10);
    simulation.initialize();
    const std::string path = pathOf("extra.restart");
    writeRestartFile(path, simulation, "");

    const RestartData data = readRestartFile(path);
    ASSERT_EQ(data.walls.size(), 1u);
    EXPECT_TRUE(sameBits(data.walls[0].extra, wall.memory));

    DPMBase resumed;
    addSpecies(resumed);
    auto& restored =
        resumed.walls().add(std::make_unique<WallWithMemory>("base", 1, Vec3(0, 0, -1), Vec3::Zero()));
    applyRestart(data, resumed);
    EXPECT_TRUE(sameBits(restored.memory, wall.memory)) << "the sign of zero survives too";

    // A plain wall has no extra state to take.
    DPMBase plain;
    addSpecies(plain);
    plain.walls().emplace<InfiniteWall>("base", 1, Vec3(0, 0, -1), Vec3::Zero());
    try {
        applyRestart(data, plain);
        ADD_FAILURE() << "a plain wall accepted extra state";
    } catch (const RestartError& error) {
        EXPECT_NE(std::string(error.what()).find("extra state"), std::string::npos) << error.what();
    }
}

TEST_F(RestartFileTest, AMissingOrExtraWallIsRefusedByName) {
    const RestartData data = readRestartFile(writeSmallRestartFile());

    DPMBase withoutRight;
    addSpecies(withoutRight);
    withoutRight.walls().emplace<InfiniteWall>("base", 1, Vec3(0, 0, -1), Vec3(0, 0, 0));
    withoutRight.walls().emplace<InfiniteWall>("left", 1, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    withoutRight.walls().emplace<InfiniteWall>("front", 1, Vec3(0, -1, 0), Vec3(0, 0, 0));
    withoutRight.walls().emplace<InfiniteWall>("back", 1, Vec3(0, 1, 0), Vec3(0, boxWidth, 0));
    try {
        applyRestart(data, withoutRight);
        ADD_FAILURE() << "a restart with a wall the simulation lacks was accepted";
    } catch (const RestartError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("'right'"), std::string::npos) << message;
        EXPECT_NE(message.find("does not have"), std::string::npos) << message;
        EXPECT_NE(message.find(data.path), std::string::npos) << message;
    }

    DPMBase withLid;
    addSpecies(withLid);
    addWalls(withLid);
    withLid.walls().emplace<InfiniteWall>("lid", 1, Vec3(0, 0, 1), Vec3(0, 0, 0.2));
    try {
        applyRestart(data, withLid);
        ADD_FAILURE() << "a simulation with a wall the restart lacks was accepted";
    } catch (const RestartError& error) {
        EXPECT_NE(std::string(error.what()).find("'lid'"), std::string::npos) << error.what();
    }
}

TEST_F(RestartFileTest, AWallFacingAnotherWayIsRefused) {
    const RestartData data = readRestartFile(writeSmallRestartFile());
    DPMBase turned;
    addSpecies(turned);
    turned.walls().emplace<InfiniteWall>("base", 1, Vec3(0, 0, 1), Vec3(0, 0, 0)); // upside down
    turned.walls().emplace<InfiniteWall>("left", 1, Vec3(-1, 0, 0), Vec3(0, 0, 0));
    turned.walls().emplace<InfiniteWall>("right", 1, Vec3(1, 0, 0), Vec3(boxWidth, 0, 0));
    turned.walls().emplace<InfiniteWall>("front", 1, Vec3(0, -1, 0), Vec3(0, 0, 0));
    turned.walls().emplace<InfiniteWall>("back", 1, Vec3(0, 1, 0), Vec3(0, boxWidth, 0));
    try {
        applyRestart(data, turned);
        ADD_FAILURE() << "a wall with another normal was accepted";
    } catch (const RestartError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("'base' faces"), std::string::npos) << message;
    }
}

// ---- Refusing bad files ----

TEST_F(RestartFileTest, AMissingFileIsRefused) {
    const std::string path = pathOf("nowhere.restart");
    const std::string message = refusalOf(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
}

TEST_F(RestartFileTest, AFileThatIsNoRestartFileIsRefused) {
    const std::string path = pathOf("config.ini");
    std::ofstream(path) << "[scene]\nparticles = 300\n";
    const std::string message = refusalOf(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("not a restart file"), std::string::npos) << message;
}

TEST_F(RestartFileTest, AnotherFormatVersionIsRefusedWithBothVersions) {
    const std::string path = writeSmallRestartFile();
    std::vector<unsigned char> bytes = readBytes(path);
    bytes[magicBytes] = 7; // the version is the little-endian u32 after the magic bytes
    writeBytes(path, bytes);
    const std::string message = refusalOf(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("written by format version 7, this build reads versions 1 to 2"),
              std::string::npos)
        << message;
}

TEST_F(RestartFileTest, ParticleIdsSurviveRenumberingAndRestart) {
    // Renumbering by cell moves the particles to new indices; each keeps its id, and a restart
    // stores and gives back the ids with the particles.
    DPMBase simulation;
    addSpecies(simulation);
    addWalls(simulation);
    pour(simulation, 60);
    simulation.setSortInterval(100);
    simulation.initialize();
    std::vector<double> radiusOfId(60);
    for (std::size_t i = 0; i < 60; ++i) {
        radiusOfId[simulation.particles().id[i]] = simulation.particles().radius[i];
    }
    run(simulation, 1000);
    const ParticleHandler& particles = simulation.particles();
    std::vector<ParticleId> inIndexOrder(60);
    for (std::size_t i = 0; i < 60; ++i) {
        inIndexOrder[i] = i;
        EXPECT_EQ(particles.radius[i], radiusOfId[particles.id[i]]) << "particle " << i;
    }
    EXPECT_NE(particles.id, inIndexOrder) << "the particles should have been renumbered";
    const std::string path = pathOf("renumbered.restart");
    writeRestartFile(path, simulation, sceneConfig);
    DPMBase resumed;
    addSpecies(resumed);
    addWalls(resumed);
    applyRestart(readRestartFile(path), resumed);
    EXPECT_EQ(resumed.particles().id, particles.id);
    EXPECT_EQ(resumed.particles().nextId(), 60u);
    const ParticleIndex added = resumed.particles().add(Vec3(0.01, 0.01, 0.2), 0.001, 0, 2500.0);
    EXPECT_EQ(resumed.particles().id[added], 60u);
}

TEST_F(RestartFileTest, AVersion1FileReadsWithIdsInIndexOrder) {
    // Version 1 had no ids: take a version-2 file, cut its id array out and mark it version 1.
    const std::string path = writeSmallRestartFile();
    std::vector<unsigned char> bytes = readBytes(path);
    const RestartData written = readRestartFile(path);
    const std::size_t n = written.particles.size();
    ASSERT_GT(n, 1u);
    const std::size_t idsOffset = headerBytes + 3 * 8 + 8 + n * (5 * 24 + 4 * 8 + 4);
    bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(idsOffset),
                bytes.begin() + static_cast<std::ptrdiff_t>(idsOffset + 8 * n));
    bytes[magicBytes] = 1;
    const std::uint64_t payloadSize = bytes.size() - headerBytes - 4;
    for (std::size_t b = 0; b < 8; ++b) {
        bytes[magicBytes + 4 + b] = static_cast<unsigned char>(payloadSize >> (8 * b));
    }
    resealChecksum(bytes);
    writeBytes(path, bytes);
    const RestartData old = readRestartFile(path);
    EXPECT_EQ(old.formatVersion, 1u);
    EXPECT_TRUE(sameBits(old.particles.position, written.particles.position));
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(old.particles.id[i], i);
    }
    EXPECT_EQ(old.particles.nextId(), n);
}

TEST_F(RestartFileTest, TruncatedFilesAreRefused) {
    const std::string original = writeSmallRestartFile();
    const std::vector<unsigned char> bytes = readBytes(original);
    for (const std::size_t length : {std::size_t{0}, std::size_t{5}, magicBytes, headerBytes - 1, headerBytes,
                                     headerBytes + 3, bytes.size() / 2, bytes.size() - 5, bytes.size() - 1}) {
        const std::string path = pathOf("cut-at-" + std::to_string(length) + ".restart");
        writeBytes(path, std::vector<unsigned char>(bytes.begin(),
                                                    bytes.begin() + static_cast<std::ptrdiff_t>(length)));
        const std::string message = refusalOf(path);
        EXPECT_NE(message.find(path), std::string::npos) << message;
        EXPECT_NE(message.find("truncated"), std::string::npos) << "cut at " << length << ": " << message;
    }
}

TEST_F(RestartFileTest, AFlippedByteFailsTheChecksum) {
    const std::string path = writeSmallRestartFile();
    std::vector<unsigned char> bytes = readBytes(path);
    bytes[bytes.size() / 2] ^= 0x10;
    writeBytes(path, bytes);
    const std::string message = refusalOf(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("corrupt"), std::string::npos) << message;
    EXPECT_NE(message.find("checksum"), std::string::npos) << message;
}

TEST_F(RestartFileTest, AnImpossibleCountIsRefusedWithoutAllocatingIt) {
    // A file whose checksum is right but whose particle count is absurd (as a bug could write):
    // the count is checked against the bytes that follow before anything is allocated.
    const std::string path = writeSmallRestartFile();
    std::vector<unsigned char> bytes = readBytes(path);
    const std::size_t particleCountOffset = headerBytes + 3 * 8; // after time, step and time step
    for (std::size_t b = 0; b < 8; ++b) {
        bytes[particleCountOffset + b] = 0x7f;
    }
    resealChecksum(bytes);
    writeBytes(path, bytes);
    const std::string message = refusalOf(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("corrupt"), std::string::npos) << message;
    EXPECT_NE(message.find("particle count"), std::string::npos) << message;
}

TEST_F(RestartFileTest, CorruptedBytesAreRefusedCleanly) {
    // Flip one byte at a time (each of the first 64 and the last 8, and a sample in between): each
    // must give a RestartError, never a crash, a hang or a silently wrong state.
    DPMBase simulation;
    addSpecies(simulation);
    addWalls(simulation);
    pour(simulation, 3);
    simulation.initialize();
    const std::string path = pathOf("tiny.restart");
    writeRestartFile(path, simulation, "[a]\nb = 1\n");
    const std::vector<unsigned char> bytes = readBytes(path);
    std::size_t flipped = 0;
    std::size_t refused = 0;
    for (std::size_t k = 0; k < bytes.size(); k += (k < 64 || k + 8 > bytes.size()) ? 1 : 7) {
        std::vector<unsigned char> corrupted = bytes;
        corrupted[k] ^= 0x01;
        // A new file each time: rewriting one file in place makes some file systems flush it to disk.
        const std::string corruptedPath = pathOf("flipped-" + std::to_string(k) + ".restart");
        writeBytes(corruptedPath, corrupted);
        ++flipped;
        refused += refusalOf(corruptedPath).empty() ? 0 : 1;
        std::filesystem::remove(corruptedPath);
    }
    EXPECT_EQ(refused, flipped);
}

// ---- Writing ----

TEST_F(RestartFileTest, WritingReplacesTheFileAndLeavesNoTemporaryFile) {
    const std::string path = writeSmallRestartFile("run.restart");
    const auto firstSize = std::filesystem::file_size(path);
    writeSmallRestartFile("run.restart"); // overwrite in place
    EXPECT_EQ(std::filesystem::file_size(path), firstSize);
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(directory_)) {
        ++files;
    }
    EXPECT_EQ(files, 1u) << "only the restart file itself, no temporary file";
    EXPECT_NO_THROW(readRestartFile(path));
}

TEST_F(RestartFileTest, AnUninitialisedSimulationCannotBeWritten) {
    DPMBase simulation;
    addSpecies(simulation);
    EXPECT_THROW(writeRestartFile(pathOf("never.restart"), simulation, ""), RestartError);
    EXPECT_FALSE(std::filesystem::exists(pathOf("never.restart")));
}
