#pragma once
/// \file ContactLists.h
/// The persistent lists that the force loops walk: a Verlet list of particle pairs and, per wall,
/// the particles near it. Each entry carries its contact's tangential spring, which is zero while
/// the pair does not touch. The lists hold every pair closer than the interaction distance plus a
/// skin, so they stay valid until some particle has moved half the skin.

#include "Math/CacheLineArray.h"
#include "Math/Vec3.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace janssen {

/// Half Verlet list in compressed-row form: the partners j > i of particle i are
/// partner[rowStart[i] .. rowStart[i+1]), in increasing order of j.
struct PairList {
    /// Row offsets: particle i's partners start at rowStart[i] (size: particles + 1).
    CacheLineArray<std::uint32_t> rowStart;
    /// The partner j of each entry.
    CacheLineArray<std::uint32_t> partner;
    /// The row i of each entry (the serial loop walks entries, not rows: no branch where a row ends).
    CacheLineArray<std::uint32_t> owner;
    /// Each entry's tangential spring.
    CacheLineArray<Vec3> spring;
    /// Each entry's reduced mass, 1 / (1/m_i + 1/m_j), as the scalar kernel computes it: worked out
    /// once per build, it spares the vector kernel a division per contact and step, one on its
    /// longest chain (mass, k_n, F_n, the Coulomb limit; PerformanceLog.md, fifth session).
    CacheLineArray<double> reducedMass;
    /// The largest j - i of any entry: rows further than this below an index have no partner at
    /// or beyond it (the parallel loop's crossing-pair scan starts there).
    std::uint32_t longestReach = 0;

    /// The number of pairs in the list.
    std::size_t size() const { return partner.size(); }
};

/// How far the particles moved in a drift: if the drift was given a reference (the neighbour
/// list's build positions), their largest displacement from it, else their largest speed.
struct DisplacementCheck {
    double maxSquared = 0.0;      ///< the largest |x - x_reference|^2 [m^2], if measured
    double maxSpeedSquared = 0.0; ///< the largest |v|^2 of the drift [m^2/s^2], if not measured
    bool nonFinite = false;       ///< some velocity or measured position is NaN or infinite
    /// The move also set its range's force to m g and its torque to zero, once its kick had used
    /// them (kickDriftAndStartForcesParticleRange): the force loop need not set them.
    bool forcesStarted = false;

    /// Takes in another range's check: the larger values, and non-finite if either is (the
    /// ranges' forcesStarted is left as it is: the callers combine that themselves).
    void include(const DisplacementCheck& other) {
        maxSquared = std::max(maxSquared, other.maxSquared);
        maxSpeedSquared = std::max(maxSpeedSquared, other.maxSpeedSquared);
        nonFinite = nonFinite || other.nonFinite;
    }
};

/// Particles near one wall, in increasing index order, each with its tangential spring.
struct WallCandidateList {
    /// The particles near the wall.
    std::vector<std::uint32_t> particle;
    /// Each one's tangential spring with the wall.
    std::vector<Vec3> spring;
};

/// A tangential spring recorded outside the lists (for restart files, and to carry springs over a
/// change of particle numbering).
struct StoredSpring {
    std::uint32_t first = 0;  ///< particle i (pairs) or wall index (wall contacts)
    std::uint32_t second = 0; ///< particle j > i (pairs) or the particle (wall contacts)
    /// The spring's stretch xi [m].
    Vec3 spring = Vec3::Zero();
};

} // namespace janssen
