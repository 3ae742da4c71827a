#pragma once
/// \file InteractionHandler.h
/// Finds the contacts and computes their forces. It owns the contact lists (and with them the
/// tangential springs) and rebuilds them from linked cells when the skin criterion asks for it;
/// springs survive every rebuild and vanish when their contact opens.

#include "Interactions/ContactLists.h"
#include "Interactions/LinkedCellGrid.h"
#include "Particles/ParticleHandler.h"
#include "Species/SpeciesHandler.h"
#include "Walls/WallHandler.h"

#include <cstdint>
#include <vector>

namespace janssen {

/// Quantities that describe the current contact network; computed on demand, never in the force loop.
struct ContactStatistics {
    std::size_t particleContacts = 0;
    std::size_t wallContacts = 0;
    double maxOverlap = 0.0;               ///< [m]
    double maxRelativeOverlap = 0.0;       ///< overlap / diameter of the smaller partner
    double meanRelativeOverlap = 0.0;      ///< over all contacts
    double elasticEnergy = 0.0;            ///< [J], normal and tangential springs
};

class InteractionHandler {
public:
    /// The Verlet skin [m]: extra distance beyond contact that the lists include. Non-positive
    /// means "choose": 0.1 times the largest particle diameter, set at the next rebuild.
    void setSkin(double skin) { requestedSkin_ = skin; }
    double skin() const { return skin_; }

    /// Marks the lists stale (particles were added, removed or moved by hand).
    void invalidate() { valid_ = false; }
    /// Rebuilds the lists if they are stale, a particle moved more than half the skin since the last
    /// build, or a wall's plane moved so far that a particle could have reached it unseen.
    /// Returns true if it rebuilt. Throws NumericalInstability on a non-finite position.
    bool rebuildIfNeeded(const ParticleHandler& particles, const WallHandler& walls);
    void rebuild(const ParticleHandler& particles, const WallHandler& walls);

    /// Sets every particle's force to m g plus its contact forces and its torque to the contact
    /// torques, sets each wall's force and torque, and advances the tangential springs by dt.
    void computeForces(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                       const Vec3& gravity, double timeStep);

    ContactStatistics statistics(const ParticleHandler& particles, const WallHandler& walls,
                                 const SpeciesHandler& species) const;

    /// The tangential spring between particles i and j (zero if they do not touch).
    Vec3 pairSpring(std::uint32_t i, std::uint32_t j) const;
    /// The tangential spring between wall w and particle i.
    Vec3 wallSpring(std::size_t w, std::uint32_t i) const;

    /// All non-zero springs, for restart files. Pairs have first < second.
    std::vector<StoredSpring> pairSprings() const;
    std::vector<StoredSpring> wallSprings() const;
    /// Springs to be put back at the next rebuild (which this call forces).
    void restoreSprings(std::vector<StoredSpring> pairs, std::vector<StoredSpring> walls);

    const PairList& pairList() const { return pairs_; }
    std::size_t rebuildCount() const { return rebuildCount_; }

private:
    template <bool Friction>
    void computePairForces(ParticleHandler& particles, const SpeciesHandler& species, double timeStep);
    template <bool Friction>
    void computeWallForces(ParticleHandler& particles, WallHandler& walls, const SpeciesHandler& species,
                           double timeStep);
    void rebuildPairs(const ParticleHandler& particles, std::vector<StoredSpring>& carried);
    void rebuildWalls(const ParticleHandler& particles, const WallHandler& walls,
                      std::vector<StoredSpring>& carried);

    double requestedSkin_ = 0.0;
    double skin_ = 0.0;
    bool valid_ = false;
    std::size_t rebuildCount_ = 0;
    LinkedCellGrid grid_;
    PairList pairs_;
    std::vector<WallCandidateList> wallLists_;
    std::vector<Vec3> positionAtBuild_;
    std::vector<double> wallOffsetAtBuild_; ///< n . origin of each wall at the last build
    std::vector<StoredSpring> pendingPairSprings_;
    std::vector<StoredSpring> pendingWallSprings_;
};

} // namespace janssen
