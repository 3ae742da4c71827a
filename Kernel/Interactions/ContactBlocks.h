#pragma once
/// \file ContactBlocks.h
/// The contact laws of ContactKernels.h evaluated for a block of touching contacts at once, in a
/// loop the compiler vectorises (structure of arrays, every branch turned into a select).
///
/// A step's force loop walks the neighbour list, gathers each touching pair's inputs into a block,
/// evaluates the block in one vector loop, and adds the block's forces to the particles in list
/// order. Each lane performs exactly the operations of pairContactForce / wallContactForce, in the
/// same order and without contraction into fused multiply-adds, so the forces are bit for bit those
/// of the scalar kernels (Tests/Unit/ContactBlocksTest.cpp checks it), and so are the particles'
/// sums, whose order is unchanged. The scalar kernels remain the readable reference, used by the
/// analysis visitor (InteractionHandler::forEachContact). The serial and the parallel force loops
/// (InteractionHandler.cpp, ParallelForces.cpp) both use the blocks.

#include "Interactions/WallBlockSums.h"
#include "Particles/ParticleHandler.h"
#include "Particles/ParticleSide.h"
#include "Species/SpeciesHandler.h"
#include "Walls/InfiniteWall.h"

#include <bit>
#include <cstddef>
#include <cstdint>

namespace janssen {

/// The law of each contact of a block: one shared law when all contacts have the same (the usual
/// case, a single grain species), otherwise each contact's constants copied into lanes.
struct ContactLawLanes {
    /// Contacts per block: enough for the vector loop to pay, few enough that a block's arrays
    /// (about 40 doubles per contact) stay in the level-1 cache.
    static constexpr std::size_t capacity = 64;
    const LinearViscoelasticFrictionLaw* laws[capacity]; ///< each contact's law, set by the gather
    /// The law of every contact if they share one, else null (and the lanes below hold them).
    const LinearViscoelasticFrictionLaw* shared = nullptr;
    alignas(64) double usesReducedMass[capacity];  ///< 1 if the mass scale is the effective mass, else 0
    alignas(64) double referenceMass[capacity];    ///< the mass scale otherwise
    alignas(64) double stiffnessPerMass[capacity]; ///< k per unit mass scale
    alignas(64) double dampingPerMass[capacity];   ///< gamma per unit mass scale
    alignas(64) double tangentialStiffnessRatio[capacity]; ///< kt / kn
    alignas(64) double tangentialDampingRatio[capacity];   ///< gamma_t / gamma_n
    alignas(64) double slidingFriction[capacity];          ///< Coulomb mu

    /// With a `commonLaw` (the law of every contact, known to the caller: laws[] is then unset),
    /// takes it; otherwise, after laws[0, count) are set, finds whether they share one law, or
    /// copies them into lanes.
    void settle(std::size_t count, const LinearViscoelasticFrictionLaw* commonLaw) {
        if (commonLaw != nullptr) {
            shared = commonLaw;
            return;
        }
        shared = count > 0 ? laws[0] : nullptr;
        for (std::size_t k = 1; k < count; ++k) {
            if (laws[k] != shared) {
                shared = nullptr;
                break;
            }
        }
        if (shared != nullptr) {
            return;
        }
        for (std::size_t k = 0; k < count; ++k) {
            const LinearViscoelasticFrictionLaw& law = *laws[k];
            usesReducedMass[k] = law.usesReducedMass() ? 1.0 : 0.0;
            referenceMass[k] = law.referenceMass();
            stiffnessPerMass[k] = law.stiffnessPerMass();
            dampingPerMass[k] = law.dampingPerMass();
            tangentialStiffnessRatio[k] = law.tangentialStiffnessRatio();
            tangentialDampingRatio[k] = law.tangentialDampingRatio();
            slidingFriction[k] = law.slidingFriction();
        }
    }
};

/// What the Coulomb pass of a block needs of each contact (ContactBlocks.cpp): the vector pass
/// evaluates every contact as if it sticks, and the contacts whose sticking force exceeds the
/// Coulomb limit are corrected afterwards, one by one. In a bed at rest few slide (0.2 % of the
/// paper's bed's pair contacts), and the vector pass saves the cut's square root and four
/// divisions for all the others (PerformanceLog.md, "Sliding contacts in a pass of their own").
struct CoulombLanes {
    static constexpr std::size_t capacity = ContactLawLanes::capacity; ///< contacts per block
    alignas(64) double stickingX[capacity];   ///< the tangential force if the contact sticks, x
    alignas(64) double stickingY[capacity];   ///< the same, y
    alignas(64) double stickingZ[capacity];   ///< the same, z
    alignas(64) double dampingX[capacity];    ///< gamma_t v_t, x (the tangential damping force)
    alignas(64) double dampingY[capacity];    ///< the same, y
    alignas(64) double dampingZ[capacity];    ///< the same, z
    alignas(64) double stiffness[capacity];   ///< k_t
    alignas(64) double limit[capacity];       ///< mu |F_n|
    alignas(64) double normalForce[capacity]; ///< F_n along n (positive: repulsive)
    alignas(64) double normalX[capacity];     ///< n, x
    alignas(64) double normalY[capacity];     ///< the same, y
    alignas(64) double normalZ[capacity];     ///< the same, z
    alignas(64) double armOfFirst[capacity];  ///< lever arm of i (or of the wall's particle)
    alignas(64) double armOfSecond[capacity]; ///< lever arm of j (pairs only)
    /// 1 if the sticking force exceeds the limit, else 0: a double, as a byte would make the vector
    /// loop take 64 contacts per iteration (a byte vector's width) and leave most blocks to its
    /// two-lane remainder loop.
    alignas(64) double slides[capacity];
};

/// A block of touching particle pairs (i, j): their inputs, and after evaluatePairBlock the force
/// on i (j feels minus it), the torques on i and j and the advanced springs.
struct PairContactBlock {
    static constexpr std::size_t capacity = ContactLawLanes::capacity; ///< contacts per block
    std::size_t count = 0;                                             ///< contacts in the block now
    std::uint32_t first[capacity];                                     ///< particle i
    std::uint32_t second[capacity];                                    ///< particle j
    std::uint32_t entry[capacity]; ///< the pair's index in the neighbour list (its spring)
    /// 0 if j belongs to another thread's range and gets its share elsewhere (parallel loops only).
    std::uint8_t updatesPartner[capacity];

    alignas(64) double separationX[capacity];         ///< x_i - x_j, x
    alignas(64) double separationY[capacity];         ///< the same, y
    alignas(64) double separationZ[capacity];         ///< the same, z
    alignas(64) double radiusI[capacity];             ///< r_i
    alignas(64) double radiusJ[capacity];             ///< r_j
    alignas(64) double reducedMass[capacity];         ///< 1 / (1/m_i + 1/m_j), the list's
    alignas(64) double velocityDifferenceX[capacity]; ///< v_i - v_j, x
    alignas(64) double velocityDifferenceY[capacity]; ///< the same, y
    alignas(64) double velocityDifferenceZ[capacity]; ///< the same, z
    alignas(64) double angularVelocityIX[capacity];   ///< omega_i, x
    alignas(64) double angularVelocityIY[capacity];   ///< the same, y
    alignas(64) double angularVelocityIZ[capacity];   ///< the same, z
    alignas(64) double angularVelocityJX[capacity];   ///< omega_j, x
    alignas(64) double angularVelocityJY[capacity];   ///< the same, y
    alignas(64) double angularVelocityJZ[capacity];   ///< the same, z
    alignas(64) double springX[capacity];             ///< in: the stored spring; out: the advanced one
    alignas(64) double springY[capacity];             ///< the same, y
    alignas(64) double springZ[capacity];             ///< the same, z
    ContactLawLanes law;                              ///< the law constants of each contact

    alignas(64) double forceX[capacity];   ///< out: the force on i
    alignas(64) double forceY[capacity];   ///< the same, y
    alignas(64) double forceZ[capacity];   ///< the same, z
    alignas(64) double torqueIX[capacity]; ///< out: the torque on i
    alignas(64) double torqueIY[capacity]; ///< the same, y
    alignas(64) double torqueIZ[capacity]; ///< the same, z
    alignas(64) double torqueJX[capacity]; ///< out: the torque on j
    alignas(64) double torqueJY[capacity]; ///< the same, y
    alignas(64) double torqueJZ[capacity]; ///< the same, z
    CoulombLanes coulomb;                  ///< scratch of the Coulomb pass

    /// True when no further contact fits.
    bool full() const { return count == capacity; }
};

/// A block of touching contacts between particles and one planar wall.
struct WallContactBlock {
    static constexpr std::size_t capacity = ContactLawLanes::capacity; ///< contacts per block
    std::size_t count = 0;                                             ///< contacts in the block now
    std::uint32_t particle[capacity];                                  ///< particle i
    std::uint32_t entry[capacity]; ///< the contact's index in the wall's candidate list

    alignas(64) double positionX[capacity];           ///< x_i, x
    alignas(64) double positionY[capacity];           ///< the same, y
    alignas(64) double positionZ[capacity];           ///< the same, z
    alignas(64) double overlap[capacity];             ///< r_i - distance to the wall
    alignas(64) double radius[capacity];              ///< r_i
    alignas(64) double mass[capacity];                ///< m_i
    alignas(64) double velocityDifferenceX[capacity]; ///< v_i - v_wall, x
    alignas(64) double velocityDifferenceY[capacity]; ///< the same, y
    alignas(64) double velocityDifferenceZ[capacity]; ///< the same, z
    alignas(64) double angularVelocityX[capacity];    ///< omega_i, x
    alignas(64) double angularVelocityY[capacity];    ///< the same, y
    alignas(64) double angularVelocityZ[capacity];    ///< the same, z
    alignas(64) double springX[capacity];             ///< in: the stored spring; out: the advanced one
    alignas(64) double springY[capacity];             ///< the same, y
    alignas(64) double springZ[capacity];             ///< the same, z
    ContactLawLanes law;                              ///< the law constants of each contact

    alignas(64) double forceX[capacity];      ///< out: the force on the particle
    alignas(64) double forceY[capacity];      ///< the same, y
    alignas(64) double forceZ[capacity];      ///< the same, z
    alignas(64) double torqueX[capacity];     ///< out: the torque on the particle
    alignas(64) double torqueY[capacity];     ///< the same, y
    alignas(64) double torqueZ[capacity];     ///< the same, z
    alignas(64) double wallTorqueX[capacity]; ///< out: (contact point - wall origin) x force
    alignas(64) double wallTorqueY[capacity]; ///< the same, y
    alignas(64) double wallTorqueZ[capacity]; ///< the same, z
    CoulombLanes coulomb;                     ///< scratch of the Coulomb pass

    /// True when no further contact fits.
    bool full() const { return count == capacity; }
};

/// Writes pair (i, j)'s index and separation into slot k of the block. (The kernel computes the
/// distance and r_i + r_j again, with the same operations: storing them cost more, as every list
/// pair is staged.)
[[gnu::always_inline]] inline void stagePairAt(PairContactBlock& b, std::size_t k, std::uint32_t i,
                                               std::uint32_t j, std::uint32_t e, const Vec3& separation) {
    b.first[k] = i;
    b.second[k] = j;
    b.entry[k] = e;
    b.separationX[k] = separation.x();
    b.separationY[k] = separation.y();
    b.separationZ[k] = separation.z();
}

/// Writes pair (i, j)'s index and separation into the next free slot without taking it.
[[gnu::always_inline]] inline void stagePair(PairContactBlock& b, std::uint32_t i, std::uint32_t j,
                                             std::uint32_t e, const Vec3& separation) {
    stagePairAt(b, b.count, i, j, e, separation);
}

/// What a pair needs of its first particle i, read once for its whole row of partners.
struct RowParticle {
    /// Reads particle i from its side of the arrays (Particles/ParticleSide.h).
    RowParticle(const ParticleSide& side, std::uint32_t i)
        : index(i), radius(side.radius[i]), velocity(side.velocity[i]),
          angularVelocity(side.angularVelocity[i]), species(side.species[i]) {}
    std::uint32_t index;  ///< i
    double radius;        ///< r_i
    Vec3 velocity;        ///< v_i
    Vec3 angularVelocity; ///< omega_i
    SpeciesIndex species; ///< the species of i
};

/// Appends the touching pair (i, j), entry e of the neighbour list with reduced mass `reducedMass`
/// and spring `spring`, to the block; j is read from `partners`, its side of the arrays. `separation`
/// is x_i - x_j as the caller's touch test computed it. With a `commonLaw` (the law of every pair: all
/// particles of one species), the pair's law is not looked up; the block is then evaluated with that law.
template <bool Friction>
[[gnu::always_inline]] inline void
appendPair(PairContactBlock& b, const ParticleSide& partners, const SpeciesHandler& species,
           const LinearViscoelasticFrictionLaw* commonLaw, const RowParticle& first, std::uint32_t j,
           std::uint32_t e, const Vec3& separation, double reducedMass, const Vec3& spring) {
    stagePair(b, first.index, j, e, separation);
    const std::size_t k = b.count++;
    b.radiusI[k] = first.radius;
    b.radiusJ[k] = partners.radius[j];
    b.reducedMass[k] = reducedMass;
    const Vec3& vj = partners.velocity[j];
    b.velocityDifferenceX[k] = first.velocity.x() - vj.x();
    b.velocityDifferenceY[k] = first.velocity.y() - vj.y();
    b.velocityDifferenceZ[k] = first.velocity.z() - vj.z();
    if constexpr (Friction) {
        const Vec3& wj = partners.angularVelocity[j];
        b.angularVelocityIX[k] = first.angularVelocity.x();
        b.angularVelocityIY[k] = first.angularVelocity.y();
        b.angularVelocityIZ[k] = first.angularVelocity.z();
        b.angularVelocityJX[k] = wj.x();
        b.angularVelocityJY[k] = wj.y();
        b.angularVelocityJZ[k] = wj.z();
        b.springX[k] = spring.x();
        b.springY[k] = spring.y();
        b.springZ[k] = spring.z();
    }
    if (commonLaw == nullptr) {
        b.law.laws[k] = &species.pairLaw(first.species, partners.species[j]);
    }
}

/// Adds an evaluated block to the particles in block order (+force and torque to i, -force and
/// torque to j), stores the springs back into `springs` (the list's, by entry), and empties it.
/// With SomePartnersElsewhere, slots whose updatesPartner is 0 add nothing to j.
template <bool Friction, bool SomePartnersElsewhere = false>
[[gnu::always_inline]] inline void addPairBlock(PairContactBlock& b, const ParticleSide& side,
                                                Vec3* springs) {
    Vec3* force = side.force;
    Vec3* torque = side.torque;
    // Consecutive contacts mostly share i (a row of the list): its sums stay in registers while
    // they do, and are added in the same order as one at a time (no j of the row equals i).
    std::size_t k = 0;
    while (k < b.count) {
        const std::uint32_t i = b.first[k];
        Vec3 forceOnI = force[i];
        Vec3 torqueOnI = torque[i];
        for (; k < b.count && b.first[k] == i; ++k) {
            const std::uint32_t j = b.second[k];
            const Vec3 f(b.forceX[k], b.forceY[k], b.forceZ[k]);
            forceOnI += f;
            if constexpr (Friction) {
                torqueOnI += Vec3(b.torqueIX[k], b.torqueIY[k], b.torqueIZ[k]);
                springs[b.entry[k]] = Vec3(b.springX[k], b.springY[k], b.springZ[k]);
            }
            if (!SomePartnersElsewhere || b.updatesPartner[k] != 0) {
                force[j] -= f;
                if constexpr (Friction) {
                    torque[j] += Vec3(b.torqueJX[k], b.torqueJY[k], b.torqueJZ[k]);
                }
            }
        }
        force[i] = forceOnI;
        if constexpr (Friction) {
            torque[i] = torqueOnI;
        }
    }
    b.count = 0;
}

/// `value` if `keep`, else +0.0, by a bit mask: a select on a flag the branch predictor cannot
/// guess is otherwise often compiled as a jump.
[[gnu::always_inline]] inline double keptOrZero(bool keep, double value) {
    const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(keep);
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(value) & mask);
}

/// `spring` if `keep`, else zero, without a branch.
[[gnu::always_inline]] inline Vec3 keptOrZero(bool keep, const Vec3& spring) {
    return Vec3(keptOrZero(keep, spring.x()), keptOrZero(keep, spring.y()), keptOrZero(keep, spring.z()));
}

/// Stores two lanes' values, `first` at lane k and `second` at lane k + 1 of `lanes`, with one
/// 16-byte store.
[[gnu::always_inline]] inline void storeTwoLanes(double* lanes, std::size_t k, double first, double second) {
    Eigen::Map<Eigen::Vector2d>(lanes + k) = Eigen::Vector2d(first, second);
}

/// The vectors a (lane k) and b (lane k + 1) into the x, y and z lanes.
[[gnu::always_inline]] inline void storeTwoLanes(double* x, double* y, double* z, std::size_t k,
                                                 const Vec3& a, const Vec3& b) {
    storeTwoLanes(x, k, a.x(), b.x());
    storeTwoLanes(y, k, a.y(), b.y());
    storeTwoLanes(z, k, a.z(), b.z());
}

/// Fills in the inputs of the block's staged pairs (stagePair set their indices and separation):
/// radii, the list's reduced masses, velocities, with friction the angular velocities and the
/// stored springs, and each pair's law, or `commonLaw` for all if it is not null.
template <bool Friction>
inline void gatherPairInputs(PairContactBlock& b, const ParticleSide& side, const SpeciesHandler& species,
                             const LinearViscoelasticFrictionLaw* commonLaw, const double* reducedMass,
                             const Vec3* springs) {
    const Vec3* const velocity = side.velocity;
    const Vec3* const angularVelocity = side.angularVelocity;
    const double* const radius = side.radius;
    const SpeciesIndex* const speciesOf = side.species;
    // Two contacts at a time: each array gets one 16-byte store for both instead of two 8-byte
    // ones (the gather is bound by its stores). With an odd count, the lane after the last
    // contact gets a copy of it, which nothing reads.
    const std::size_t count = b.count;
    for (std::size_t k = 0; k < count; k += 2) {
        const std::size_t k1 = k + 1 < count ? k + 1 : k; // an odd count: lane k twice
        const std::uint32_t i0 = b.first[k];
        const std::uint32_t j0 = b.second[k];
        const std::uint32_t i1 = b.first[k1];
        const std::uint32_t j1 = b.second[k1];
        storeTwoLanes(b.radiusI, k, radius[i0], radius[i1]);
        storeTwoLanes(b.radiusJ, k, radius[j0], radius[j1]);
        storeTwoLanes(b.reducedMass, k, reducedMass[b.entry[k]], reducedMass[b.entry[k1]]);
        storeTwoLanes(b.velocityDifferenceX, b.velocityDifferenceY, b.velocityDifferenceZ, k,
                      velocity[i0] - velocity[j0], velocity[i1] - velocity[j1]);
        if constexpr (Friction) {
            storeTwoLanes(b.angularVelocityIX, b.angularVelocityIY, b.angularVelocityIZ, k,
                          angularVelocity[i0], angularVelocity[i1]);
            storeTwoLanes(b.angularVelocityJX, b.angularVelocityJY, b.angularVelocityJZ, k,
                          angularVelocity[j0], angularVelocity[j1]);
            storeTwoLanes(b.springX, b.springY, b.springZ, k, springs[b.entry[k]], springs[b.entry[k1]]);
        }
    }
    if (commonLaw == nullptr) {
        for (std::size_t k = 0; k < count; ++k) {
            b.law.laws[k] = &species.pairLaw(speciesOf[b.first[k]], speciesOf[b.second[k]]);
        }
    }
}

/// addPairBlock contact by contact: the same sums in the same order, without keeping a row's sums
/// in registers, so without a branch on where a row ends.
template <bool Friction>
[[gnu::always_inline]] inline void addPairBlockContactByContact(PairContactBlock& b, const ParticleSide& side,
                                                                Vec3* springs) {
    Vec3* force = side.force;
    Vec3* torque = side.torque;
    for (std::size_t k = 0; k < b.count; ++k) {
        const std::uint32_t i = b.first[k];
        const std::uint32_t j = b.second[k];
        const Vec3 f(b.forceX[k], b.forceY[k], b.forceZ[k]);
        force[i] += f;
        force[j] -= f;
        if constexpr (Friction) {
            torque[i] += Vec3(b.torqueIX[k], b.torqueIY[k], b.torqueIZ[k]);
            torque[j] += Vec3(b.torqueJX[k], b.torqueJY[k], b.torqueJZ[k]);
            springs[b.entry[k]] = Vec3(b.springX[k], b.springY[k], b.springZ[k]);
        }
    }
    b.count = 0;
}

/// Appends the touching contact of particle i with `wall` (entry e of the wall's candidate list,
/// spring `spring`) to the block. With a `commonLaw` (the law of every particle with this wall),
/// the contact's law is not looked up.
template <bool Friction>
[[gnu::always_inline]] inline void
appendWallContact(WallContactBlock& b, const ParticleSide& side, const SpeciesHandler& species,
                  const InfiniteWall& wall, const LinearViscoelasticFrictionLaw* commonLaw, std::uint32_t i,
                  std::uint32_t e, double overlap, const Vec3& spring) {
    const std::size_t k = b.count++;
    b.particle[k] = i;
    b.entry[k] = e;
    b.overlap[k] = overlap;
    const Vec3& x = side.position[i];
    b.positionX[k] = x.x();
    b.positionY[k] = x.y();
    b.positionZ[k] = x.z();
    b.radius[k] = side.radius[i];
    b.mass[k] = side.mass[i];
    const Vec3& v = side.velocity[i];
    const Vec3& wallVelocity = wall.velocity();
    b.velocityDifferenceX[k] = v.x() - wallVelocity.x();
    b.velocityDifferenceY[k] = v.y() - wallVelocity.y();
    b.velocityDifferenceZ[k] = v.z() - wallVelocity.z();
    if constexpr (Friction) {
        const Vec3& w = side.angularVelocity[i];
        b.angularVelocityX[k] = w.x();
        b.angularVelocityY[k] = w.y();
        b.angularVelocityZ[k] = w.z();
        b.springX[k] = spring.x();
        b.springY[k] = spring.y();
        b.springZ[k] = spring.z();
    }
    if (commonLaw == nullptr) {
        b.law.laws[k] = &species.pairLaw(side.species[i], wall.species());
    }
}

/// Adds an evaluated wall block to its particles in block order, hands the wall's shares to the
/// wall's block sums (WallBlockSums.h), stores the springs back, and empties it.
template <bool Friction>
[[gnu::always_inline]] inline void addWallBlock(WallContactBlock& b, const ParticleSide& side, Vec3* springs,
                                                WallBlockAccumulator& wallSums) {
    Vec3* const force = side.force;
    Vec3* const torque = side.torque;
    for (std::size_t k = 0; k < b.count; ++k) {
        const std::uint32_t i = b.particle[k];
        const Vec3 f(b.forceX[k], b.forceY[k], b.forceZ[k]);
        force[i] += f;
        if constexpr (Friction) {
            torque[i] += Vec3(b.torqueX[k], b.torqueY[k], b.torqueZ[k]);
            springs[b.entry[k]] = Vec3(b.springX[k], b.springY[k], b.springZ[k]);
        }
        wallSums.subtract(i, f, Vec3(b.wallTorqueX[k], b.wallTorqueY[k], b.wallTorqueZ[k]));
    }
    b.count = 0;
}

/// Evaluates every contact of the block (the frictional law with rotation, or the frictionless
/// one) and advances the springs by timeStep. Bit for bit pairContactForce<Friction>. `commonLaw`:
/// the law of every contact, if the block was filled without a law per contact (see
/// appendPair), else null.
void evaluatePairBlock(PairContactBlock& block, const LinearViscoelasticFrictionLaw* commonLaw, bool friction,
                       double timeStep);

/// The same for a wall block; `wall` gives the normal and origin. Bit for bit
/// wallContactForce<Friction>, and the wall's torque as the serial wall loop computes it.
void evaluateWallBlock(WallContactBlock& block, const InfiniteWall& wall,
                       const LinearViscoelasticFrictionLaw* commonLaw, bool friction, double timeStep);

/// Evaluates a block of wall contacts (if it holds any) and adds it (addWallBlock). `commonLaw`:
/// as for appendWallContact.
template <bool Friction>
void evaluateAndAddWallBlock(WallContactBlock& block, const ParticleSide& side, const InfiniteWall& wall,
                             const LinearViscoelasticFrictionLaw* commonLaw, Vec3* springs,
                             WallBlockAccumulator& wallSums, double timeStep) {
    if (block.count == 0) {
        return;
    }
    evaluateWallBlock(block, wall, commonLaw, Friction, timeStep);
    addWallBlock<Friction>(block, side, springs, wallSums);
}

} // namespace janssen
