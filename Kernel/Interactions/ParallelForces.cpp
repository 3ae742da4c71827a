// The force loops on several threads (OpenMP), giving the serial loops' result bit for bit.
//
// In the serial loops a particle's force is m g, then its contacts as the partner j of
// lower-numbered particles (in increasing order of those), then its own row (increasing j), then
// its walls (in wall order). Here every pair's force is first computed into a buffer (pairs write
// only their own entry and spring, so rows can be split among threads), then each particle sums
// its buffers in exactly that order. Floating-point addition is not associative, so the order is
// what makes the result independent of the thread count.

#include "Interactions/ContactKernels.h"
#include "Interactions/InteractionHandler.h"
#include "Math/FloatingPoint.h"

#include <algorithm>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace janssen {

void InteractionHandler::buildIncomingIndex(std::size_t particleCount) {
    // A transposed copy of the pair list: for each particle, the pairs in which it is the partner j,
    // in increasing order of i (a counting sort, filled row by row).
    incomingStart_.assign(particleCount + 1, 0);
    for (std::uint32_t j : pairs_.partner) {
        ++incomingStart_[j + 1];
    }
    for (std::size_t p = 0; p < particleCount; ++p) {
        incomingStart_[p + 1] += incomingStart_[p];
    }
    incomingPair_.resize(pairs_.partner.size());
    incomingRow_.resize(pairs_.partner.size());
    std::vector<std::uint32_t> fill(incomingStart_.begin(), incomingStart_.end() - 1);
    for (std::size_t i = 0; i + 1 < pairs_.rowStart.size(); ++i) {
        for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
            const std::uint32_t slot = fill[pairs_.partner[e]]++;
            incomingPair_[slot] = e;
            incomingRow_[slot] = static_cast<std::uint32_t>(i);
        }
    }
}

template <bool Friction>
void InteractionHandler::computeForcesInParallel(ParticleHandler& particles, WallHandler& walls,
                                                 const SpeciesHandler& species, const Vec3& gravity,
                                                 double timeStep) {
    const auto n = static_cast<std::int64_t>(particles.size());
    pairForce_.resize(pairs_.size());
    pairTouching_.resize(pairs_.size());
    if constexpr (Friction) {
        pairTorqueOnFirst_.resize(pairs_.size());
        pairTorqueOnSecond_.resize(pairs_.size());
    }
    wallBuffers_.resize(walls.size());

    // Thread t owns the particles [first[t], first[t+1]). A pair whose partner j lies beyond the
    // owner's range ("crossing") is computed first, into a buffer; then every thread sums its own
    // particles in the serial order: crossing contributions from lower ranges (their rows i precede
    // the whole range), then its rows one by one, computing the pairs inside its range directly and
    // taking the crossing ones from the buffer.
    const unsigned teams = threads_;
    std::vector<std::int64_t>& first = rangeStart_;
    first.resize(teams + 1);
    for (unsigned t = 0; t <= teams; ++t) {
        first[t] = n * static_cast<std::int64_t>(t) / static_cast<std::int64_t>(teams);
    }
#pragma omp parallel num_threads(teams)
    {
        flushSubnormalsToZero(); // per thread, as the serial loop does (Math/FloatingPoint.h)
#if defined(_OPENMP)
        const auto team = static_cast<unsigned>(omp_get_thread_num());
#else
        const unsigned team = 0;
#endif
        const std::int64_t begin = first[team];
        const std::int64_t end = first[team + 1];
        // 1. The crossing pairs of this range's rows.
        for (std::int64_t row = begin; row < end; ++row) {
            const auto i = static_cast<std::uint32_t>(row);
            for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
                if (pairs_.partner[e] < end) {
                    continue;
                }
                const ContactForce contact = pairContactForce<Friction>(particles, i, pairs_.partner[e],
                                                                        pairs_.spring[e], species, timeStep);
                pairTouching_[e] = contact.touching;
                pairForce_[e] = contact.force;
                if constexpr (Friction) {
                    pairTorqueOnFirst_[e] = contact.torqueOnFirst;
                    pairTorqueOnSecond_[e] = contact.torqueOnSecond;
                }
            }
        }
#pragma omp barrier
        // 2. Gravity, the crossing contributions from lower ranges, then the rows in order.
        for (std::int64_t row = begin; row < end; ++row) {
            const auto p = static_cast<std::uint32_t>(row);
            Vec3 force = particles.mass[p] * gravity;
            Vec3 torque = Vec3::Zero();
            for (std::uint32_t k = incomingStart_[p]; k < incomingStart_[p + 1] && incomingRow_[k] < begin;
                 ++k) {
                const std::uint32_t e = incomingPair_[k];
                if (pairTouching_[e]) {
                    force -= pairForce_[e];
                    if constexpr (Friction) {
                        torque += pairTorqueOnSecond_[e];
                    }
                }
            }
            particles.force[p] = force;
            particles.torque[p] = torque;
        }
        Vec3* f = particles.force.data();
        Vec3* t = particles.torque.data();
        for (std::int64_t row = begin; row < end; ++row) {
            const auto i = static_cast<std::uint32_t>(row);
            for (std::uint32_t e = pairs_.rowStart[i]; e < pairs_.rowStart[i + 1]; ++e) {
                const std::uint32_t j = pairs_.partner[e];
                if (j >= end) {
                    if (pairTouching_[e]) {
                        f[i] += pairForce_[e];
                        if constexpr (Friction) {
                            t[i] += pairTorqueOnFirst_[e];
                        }
                    }
                    continue;
                }
                addPairContact<Friction>(particles, i, j, pairs_.spring[e], species, timeStep);
            }
        }
        // 3. Walls: each wall's contacts into its own buffers, a wall per thread at a time.
#pragma omp for schedule(dynamic)
        for (std::int64_t wall = 0; wall < static_cast<std::int64_t>(walls.size()); ++wall) {
            const auto wi = static_cast<std::size_t>(wall);
            WallCandidateList& list = wallLists_[wi];
            WallContactBuffer& buffer = wallBuffers_[wi];
            buffer.resize(list.particle.size());
            for (std::size_t k = 0; k < list.particle.size(); ++k) {
                const std::uint32_t i = list.particle[k];
                const ContactForce contact =
                    wallContactForce<Friction>(particles, i, walls[wi], list.spring[k], species, timeStep);
                buffer.touching[k] = contact.touching;
                if (contact.touching) {
                    buffer.force[k] = contact.force;
                    buffer.torqueOnParticle[k] = contact.torqueOnFirst;
                    buffer.torqueOnWall[k] =
                        (particles.position[i] - contact.armOfFirst * contact.normal - walls[wi].origin())
                            .cross(contact.force);
                }
            }
        }
    }
    // 4. Wall forces onto the particles and the walls' totals, in the serial loop's order (walls in
    // turn, candidates in turn): a short loop over the wall contacts only.
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
        const WallCandidateList& list = wallLists_[wi];
        const WallContactBuffer& buffer = wallBuffers_[wi];
        Vec3 wallForce = Vec3::Zero();
        Vec3 wallTorque = Vec3::Zero();
        for (std::size_t k = 0; k < list.particle.size(); ++k) {
            if (!buffer.touching[k]) {
                continue;
            }
            const std::uint32_t i = list.particle[k];
            particles.force[i] += buffer.force[k];
            if constexpr (Friction) {
                particles.torque[i] += buffer.torqueOnParticle[k];
            }
            wallForce -= buffer.force[k];
            wallTorque -= buffer.torqueOnWall[k];
        }
        walls[wi].resetForce();
        walls[wi].addForce(wallForce, wallTorque);
    }
}

template void InteractionHandler::computeForcesInParallel<true>(ParticleHandler&, WallHandler&,
                                                                const SpeciesHandler&, const Vec3&, double);
template void InteractionHandler::computeForcesInParallel<false>(ParticleHandler&, WallHandler&,
                                                                 const SpeciesHandler&, const Vec3&, double);

} // namespace janssen
