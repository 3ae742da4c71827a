#include "IO/RestartFile.h"

#include "DPMBase.h"
#include "IO/AtomicFile.h"
#include "IO/RestartFileEncoding.h"

#include <boost/crc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace janssen {

using restart_encoding::ByteReader;
using restart_encoding::ByteWriter;
using restart_encoding::MalformedBytes;

namespace {

// The frame around the payload. It is the same in every format version, so that a file of another
// version is still recognised as a restart file and its version reported:
//   magic (16 bytes) | format version (u32) | payload size (u64) | payload | CRC-32 of all before (u32)
constexpr std::array<unsigned char, 16> magic = {'J', 'A', 'N', 'S', 'S', 'E', 'N', ' ',
                                                 'R', 'E', 'S', 'T', 'A', 'R', 'T', '\n'};
constexpr std::size_t versionOffset = magic.size();
constexpr std::size_t payloadSizeOffset = versionOffset + 4;
constexpr std::size_t headerSize = payloadSizeOffset + 8;
constexpr std::size_t checksumSize = 4;

// Bytes one element takes in the payload, to check counts against the bytes left.
constexpr std::size_t vec3Bytes = 3 * 8;
constexpr std::size_t bytesPerParticleVersion1 = 5 * vec3Bytes + 4 * 8 + 4;
constexpr std::size_t bytesPerParticle = bytesPerParticleVersion1 + 8; // the id
constexpr std::size_t bytesPerSpring = 4 + 4 + vec3Bytes;
constexpr std::size_t minimumBytesPerWall = 8 + 5 * vec3Bytes + 8;

std::uint32_t crc32(const void* bytes, std::size_t size) {
    boost::crc_32_type crc;
    crc.process_bytes(bytes, size);
    return crc.checksum();
}

RestartError fileError(const std::string& path, const std::string& reason) {
    return RestartError("restart file '" + path + "' " + reason);
}

std::string hex(std::uint32_t value) {
    std::ostringstream out;
    out << "0x" << std::hex << std::setw(8) << std::setfill('0') << value;
    return out.str();
}

// ---------------------------------------------------------------------------------------------
// Writing

std::vector<WallState> wallStates(const WallHandler& walls) {
    std::vector<WallState> states;
    states.reserve(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const InfiniteWall& wall = walls[w];
        states.push_back({wall.name(), wall.normal(), wall.origin(), wall.velocity(), wall.force(),
                          wall.torque(), wall.extraState()});
    }
    return states;
}

// The particles go array by array, as they are held in memory.
void encodeParticles(ByteWriter& out, const ParticleHandler& particles) {
    out.u64(particles.size());
    for (const GappedArray<Vec3>* array : {&particles.position, &particles.velocity,
                                           &particles.angularVelocity, &particles.force, &particles.torque}) {
        for (const Vec3& v : *array) {
            out.vec3(v);
        }
    }
    for (const GappedArray<double>* array :
         {&particles.radius, &particles.mass, &particles.inverseMass, &particles.inverseInertia}) {
        for (const double value : *array) {
            out.f64(value);
        }
    }
    for (const SpeciesIndex species : particles.species) {
        out.u32(species);
    }
    for (const ParticleId id : particles.id) {
        out.u64(id);
    }
}

void encodeWalls(ByteWriter& out, const std::vector<WallState>& walls) {
    out.u64(walls.size());
    for (const WallState& wall : walls) {
        out.text(wall.name);
        out.vec3(wall.normal);
        out.vec3(wall.origin);
        out.vec3(wall.velocity);
        out.vec3(wall.force);
        out.vec3(wall.torque);
        out.u64(wall.extra.size());
        for (const double value : wall.extra) {
            out.f64(value);
        }
    }
}

void encodeSprings(ByteWriter& out, const std::vector<StoredSpring>& springs) {
    out.u64(springs.size());
    for (const StoredSpring& spring : springs) {
        out.u32(spring.first);
        out.u32(spring.second);
        out.vec3(spring.spring);
    }
}

std::string encodeRestartFile(const DPMBase& simulation, const std::string& resolvedConfig) {
    ByteWriter out;
    out.raw(magic);
    out.u32(restartFormatVersion);
    out.u64(0); // the payload size, filled in below
    out.f64(simulation.time());
    out.u64(simulation.step());
    out.f64(simulation.timeStepSize());
    encodeParticles(out, simulation.particles());
    encodeWalls(out, wallStates(simulation.walls()));
    encodeSprings(out, simulation.interactions().pairSprings());
    encodeSprings(out, simulation.interactions().wallSprings());
    out.text(simulation.random().state());
    out.text(resolvedConfig);
    out.patchU64(payloadSizeOffset, out.size() - headerSize);
    out.u32(crc32(out.bytes().data(), out.size()));
    return out.bytes();
}

// ---------------------------------------------------------------------------------------------
// Reading

std::vector<unsigned char> readWholeFile(const std::string& path) {
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (!std::filesystem::exists(status)) {
        throw fileError(path, "cannot be read: it does not exist");
    }
    if (!std::filesystem::is_regular_file(status)) {
        throw fileError(path, "cannot be read: it is not a regular file");
    }
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    std::ifstream in(path, std::ios::binary);
    if (error || !in) {
        throw fileError(path, "cannot be read: opening it failed");
    }
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (in.gcount() != static_cast<std::streamsize>(bytes.size())) {
        throw fileError(path, "cannot be read: reading it failed");
    }
    return bytes;
}

/// A file's payload and format version.
struct Payload {
    std::span<const unsigned char> bytes;
    std::uint32_t version;
};

/// Checks the frame (magic, version, size, checksum) and returns the payload inside it.
Payload checkedPayload(const std::string& path, std::span<const unsigned char> file) {
    const std::size_t signatureBytes = std::min(file.size(), magic.size());
    if (!std::equal(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(signatureBytes),
                    magic.begin())) {
        throw fileError(path, "is not a restart file (it does not begin with the restart file signature)");
    }
    if (file.size() < headerSize) {
        throw fileError(path, "is truncated: it ends inside its header, after " +
                                  std::to_string(file.size()) + " bytes");
    }
    ByteReader header(file.subspan(versionOffset, headerSize - versionOffset));
    const std::uint32_t version = header.u32();
    if (version < oldestReadableRestartVersion || version > restartFormatVersion) {
        throw fileError(path, "was written by format version " + std::to_string(version) +
                                  ", this build reads versions " +
                                  std::to_string(oldestReadableRestartVersion) + " to " +
                                  std::to_string(restartFormatVersion));
    }
    const std::uint64_t payloadSize = header.u64();
    const std::size_t afterHeader = file.size() - headerSize;
    if (afterHeader < checksumSize || payloadSize > afterHeader - checksumSize) {
        throw fileError(path, "is truncated: it has " + std::to_string(file.size()) +
                                  " bytes, too few for the payload of " + std::to_string(payloadSize) +
                                  " bytes its header announces");
    }
    if (payloadSize < afterHeader - checksumSize) {
        throw fileError(path, "is corrupt: it has " + std::to_string(file.size()) + " bytes, more than the " +
                                  std::to_string(headerSize + payloadSize + checksumSize) +
                                  " its header announces");
    }
    const std::size_t checkedBytes = file.size() - checksumSize;
    const std::uint32_t stored = ByteReader(file.subspan(checkedBytes)).u32();
    const std::uint32_t computed = crc32(file.data(), checkedBytes);
    if (stored != computed) {
        throw fileError(path, "is corrupt: its checksum does not match its contents (stored CRC-32 " +
                                  hex(stored) + ", computed " + hex(computed) + ")");
    }
    return {file.subspan(headerSize, static_cast<std::size_t>(payloadSize)), version};
}

ParticleHandler decodeParticles(ByteReader& in, std::uint32_t version) {
    const std::size_t n = in.count(version >= 2 ? bytesPerParticle : bytesPerParticleVersion1, "particle");
    ParticleHandler particles;
    for (GappedArray<Vec3>* array : {&particles.position, &particles.velocity, &particles.angularVelocity,
                                     &particles.force, &particles.torque}) {
        array->resize(n);
        for (Vec3& v : *array) {
            v = in.vec3();
        }
    }
    for (GappedArray<double>* array :
         {&particles.radius, &particles.mass, &particles.inverseMass, &particles.inverseInertia}) {
        array->resize(n);
        for (double& value : *array) {
            value = in.f64();
        }
    }
    particles.species.resize(n);
    for (SpeciesIndex& species : particles.species) {
        species = in.u32();
    }
    std::vector<ParticleId> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
        ids[i] = version >= 2 ? in.u64() : i;
    }
    try {
        particles.restoreIds(std::move(ids));
    } catch (const std::invalid_argument& error) {
        throw MalformedBytes(error.what());
    }
    return particles;
}

std::vector<WallState> decodeWalls(ByteReader& in) {
    std::vector<WallState> walls(in.count(minimumBytesPerWall, "wall"));
    for (WallState& wall : walls) {
        wall.name = in.text("wall name");
        wall.normal = in.vec3();
        wall.origin = in.vec3();
        wall.velocity = in.vec3();
        wall.force = in.vec3();
        wall.torque = in.vec3();
        wall.extra.resize(in.count(8, "wall extra state"));
        for (double& value : wall.extra) {
            value = in.f64();
        }
    }
    return walls;
}

std::vector<StoredSpring> decodeSprings(ByteReader& in) {
    std::vector<StoredSpring> springs(in.count(bytesPerSpring, "spring"));
    for (StoredSpring& spring : springs) {
        spring.first = in.u32();
        spring.second = in.u32();
        spring.spring = in.vec3();
    }
    return springs;
}

/// Checks that the particle arrays agree in length and that the springs and walls refer to what
/// exists: a file that passed its checksum can only fail this if it was written wrongly, but nothing
/// downstream may index out of bounds.
void checkReferences(const RestartData& data) {
    const ParticleHandler& particles = data.particles;
    const std::size_t n = particles.size();
    for (const std::size_t size :
         {particles.position.size(), particles.velocity.size(), particles.angularVelocity.size(),
          particles.force.size(), particles.torque.size(), particles.mass.size(),
          particles.inverseMass.size(), particles.inverseInertia.size(), particles.species.size(),
          particles.id.size()}) {
        if (size != n) {
            throw MalformedBytes("the particle arrays differ in length");
        }
    }
    for (const StoredSpring& spring : data.pairSprings) {
        if (!(spring.first < spring.second && spring.second < n)) {
            throw MalformedBytes("a pair spring joins particles " + std::to_string(spring.first) + " and " +
                                 std::to_string(spring.second) + " of " + std::to_string(n));
        }
    }
    for (const StoredSpring& spring : data.wallSprings) {
        if (!(spring.first < data.walls.size() && spring.second < n)) {
            throw MalformedBytes("a wall spring joins wall " + std::to_string(spring.first) + " of " +
                                 std::to_string(data.walls.size()) + " and particle " +
                                 std::to_string(spring.second) + " of " + std::to_string(n));
        }
    }
    for (std::size_t w = 0; w < data.walls.size(); ++w) {
        for (std::size_t earlier = 0; earlier < w; ++earlier) {
            if (data.walls[earlier].name == data.walls[w].name) {
                throw MalformedBytes("two walls are named '" + data.walls[w].name + "'");
            }
        }
    }
}

RestartData decodePayload(const std::string& path, const Payload& payload) {
    RestartData data;
    data.path = path;
    data.formatVersion = payload.version;
    ByteReader in(payload.bytes);
    data.time = in.f64();
    data.step = in.u64();
    data.timeStep = in.f64();
    data.particles = decodeParticles(in, payload.version);
    data.walls = decodeWalls(in);
    data.pairSprings = decodeSprings(in);
    data.wallSprings = decodeSprings(in);
    data.randomState = in.text("random generator state");
    data.config = in.text("config text");
    if (in.remaining() != 0) {
        throw MalformedBytes(std::to_string(in.remaining()) + " bytes follow the last section");
    }
    checkReferences(data);
    return data;
}

// ---------------------------------------------------------------------------------------------
// Applying

std::string describeVector(const Vec3& v) {
    std::ostringstream out;
    out << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
    return out.str();
}

/// For each wall of the restart state, the index of the simulation's wall of the same name.
std::vector<std::size_t> matchWalls(const RestartData& data, const WallHandler& walls,
                                    const std::string& source) {
    auto indexIn = [&](const std::string& name) {
        std::size_t found = walls.size();
        for (std::size_t w = 0; w < walls.size(); ++w) {
            if (walls[w].name() == name) {
                if (found != walls.size()) {
                    throw RestartError("the simulation has two walls named '" + name + "', so the walls of " +
                                       source + " cannot be matched by name");
                }
                found = w;
            }
        }
        return found;
    };
    std::vector<std::size_t> simulationIndex;
    for (const WallState& stored : data.walls) {
        const std::size_t w = indexIn(stored.name);
        if (w == walls.size()) {
            throw RestartError(source + " has a wall '" + stored.name +
                               "' that the simulation does not have");
        }
        if (walls[w].normal() != stored.normal) {
            throw RestartError("wall '" + stored.name + "' faces " + describeVector(walls[w].normal()) +
                               " in the simulation but " + describeVector(stored.normal) + " in " + source);
        }
        simulationIndex.push_back(w);
    }
    for (std::size_t w = 0; w < walls.size(); ++w) {
        if (std::find(simulationIndex.begin(), simulationIndex.end(), w) == simulationIndex.end()) {
            throw RestartError("the simulation has a wall '" + walls[w].name() + "' that " + source +
                               " does not have");
        }
    }
    return simulationIndex;
}

void checkSpeciesExist(const ParticleHandler& particles, const SpeciesHandler& species,
                       const std::string& source) {
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (particles.species[i] >= species.size()) {
            throw RestartError(source + ": particle " + std::to_string(i) + " has species " +
                               std::to_string(particles.species[i]) + ", but the simulation has only " +
                               std::to_string(species.size()) + " species");
        }
    }
}

} // namespace

void writeRestartFile(const std::string& path, const DPMBase& simulation, const std::string& resolvedConfig) {
    if (!simulation.isInitialized()) {
        throw fileError(path,
                        "cannot be written: the simulation is not initialised yet (no time step, no forces)");
    }
    try {
        // Written to a temporary name and renamed: a run killed meanwhile leaves the previous restart
        // file, or none, under `path`, never a half-written one.
        writeFileAtomically(path, encodeRestartFile(simulation, resolvedConfig));
    } catch (const std::runtime_error& error) {
        throw fileError(path, std::string("cannot be written: ") + error.what());
    }
}

RestartData readRestartFile(const std::string& path) {
    const std::vector<unsigned char> file = readWholeFile(path);
    const Payload payload = checkedPayload(path, file);
    try {
        return decodePayload(path, payload);
    } catch (const MalformedBytes& error) {
        throw fileError(path, std::string("is corrupt: ") + error.what());
    }
}

void applyRestart(const RestartData& data, DPMBase& simulation) {
    const std::string source = data.path.empty() ? "the restart state" : "restart file '" + data.path + "'";

    // Check everything that can be checked before changing anything.
    try {
        checkReferences(data);
    } catch (const MalformedBytes& error) {
        throw RestartError(source + " is inconsistent: " + error.what());
    }
    const std::vector<std::size_t> wallIndex = matchWalls(data, simulation.walls(), source);
    checkSpeciesExist(data.particles, simulation.species(), source);
    if (!(data.timeStep > 0.0) || !std::isfinite(data.timeStep)) {
        throw RestartError(source + " has an unusable time step " + std::to_string(data.timeStep) + " s");
    }
    try {
        RandomGenerator{}.setState(data.randomState);
    } catch (const std::invalid_argument&) {
        throw RestartError(source + " has a malformed random generator state");
    }

    if (!std::is_sorted(wallIndex.begin(), wallIndex.end())) {
        // Each particle sums its wall forces in wall order, and floating-point sums depend on order.
        std::cerr << "warning: the simulation's walls are in another order than in " << source
                  << "; the run continues correctly, but not bit for bit as if it had never stopped\n";
    }

    for (std::size_t k = 0; k < data.walls.size(); ++k) {
        InfiniteWall& wall = simulation.walls()[wallIndex[k]];
        try {
            wall.setExtraState(data.walls[k].extra);
        } catch (const std::invalid_argument& error) {
            throw RestartError(source + ": " + error.what());
        }
    }
    for (std::size_t k = 0; k < data.walls.size(); ++k) {
        InfiniteWall& wall = simulation.walls()[wallIndex[k]];
        wall.setState(data.walls[k].origin, data.walls[k].velocity);
        // 0 + f is f bit for bit: a wall's force, summed from +0, is never -0.
        wall.resetForce();
        wall.addForce(data.walls[k].force, data.walls[k].torque);
    }
    simulation.particles() = data.particles;

    // Wall springs name walls by their position in the file; the simulation may order them differently.
    std::vector<StoredSpring> wallSprings = data.wallSprings;
    for (StoredSpring& spring : wallSprings) {
        spring.first = static_cast<std::uint32_t>(wallIndex[spring.first]);
    }
    simulation.interactions().restoreSprings(data.pairSprings, std::move(wallSprings));
    simulation.setClock(data.time, data.step);
    simulation.random().setState(data.randomState);
    // The particles carry the forces of the step they were saved at; recomputing them would
    // advance the restored springs a second time.
    simulation.resumeWithoutForceEvaluation(data.timeStep);
}

} // namespace janssen
