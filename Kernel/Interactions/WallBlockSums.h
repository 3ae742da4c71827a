#pragma once
/// \file WallBlockSums.h
/// A wall's total force and torque, summed in the same order whatever the number of threads.
///
/// Floating-point addition is not associative, so the total depends on how the contacts are
/// grouped. Here the grouping is fixed by the particle numbering: the contacts of each block of
/// `wallSumBlock` consecutive particles are summed in candidate order (increasing particle), and
/// the wall's total is the sum of the blocks' sums in block order. The threads' particle ranges
/// start at multiples of the block (ThreadRangeBalancer), so each block is summed by one thread,
/// into its own slot, and no thread reads another's contacts. (The earlier scheme kept every
/// contact's share in a buffer and summed them all on one thread after a barrier: that pass read
/// half its data from the other core's cache and cost 4-7 % of a two-thread step.)

#include "Math/GappedArray.h"
#include "Math/Vec3.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace janssen {

/// Particles per block of the wall sums; thread ranges start at multiples of it.
inline constexpr std::uint32_t wallSumBlock = 64;

/// A wall's force and torque summed over some of its contacts, on a cache line of its own: one
/// thread writes it and another may read it (ParallelForces.cpp), and a line shared with a
/// neighbouring sum written by another thread would move between their cores at every store.
struct alignas(64) WallSum {
    Vec3 force = Vec3::Zero();  ///< minus the sum of the contact forces on the particles
    Vec3 torque = Vec3::Zero(); ///< minus the sum of (contact point - wall origin) x force
};

/// One wall's per-block sums of the force and torque on the wall (minus the particles' shares).
struct WallBlockSums {
    /// Per block of wallSumBlock particles; on two threads with a gap of 1 KiB at the ranges'
    /// boundary, as the particle arrays have (InteractionHandler::moveParticleGapTo): each thread
    /// writes its own blocks, and without it member 0, zeroing its blocks up to the boundary,
    /// fetched the worker's first (with the cores far, two threads 2-3 % slower; PerformanceLog.md,
    /// twentieth session).
    GappedArray<WallSum, 16> block;

    /// Room for the blocks of `particleCount` particles.
    void resize(std::size_t particleCount) {
        block.resize((particleCount + wallSumBlock - 1) / wallSumBlock);
    }

    /// `start` plus the sums of blocks [firstBlock, endBlock), added in block order: the one way
    /// every loop adds blocks up, so that the serial total and the threads' running totals
    /// (ParallelForces.cpp) are the same sums in the same order.
    WallSum addBlocks(WallSum start, std::size_t firstBlock, std::size_t endBlock) const {
        for (std::size_t b = firstBlock; b < endBlock; ++b) {
            start.force += block[b].force;
            start.torque += block[b].torque;
        }
        return start;
    }
    /// The wall's total force and torque (about its origin): all blocks from zero.
    WallSum total() const { return addBlocks(WallSum{}, 0, block.size()); }
};

/// One thread's sums of one wall's contacts for its particles [begin, end) (begin a multiple of
/// wallSumBlock): contacts come in candidate order; a block's running sum is stored when a contact
/// of a later block arrives, and by finish(). Blocks without contacts are stored as zero.
class WallBlockAccumulator {
public:
    /// Starts the sums of the particles [begin, end): their blocks are set to zero.
    WallBlockAccumulator(WallBlockSums& sums, std::uint32_t begin, std::uint32_t end)
        : sums_(sums), block_(begin / wallSumBlock),
          endBlock_((static_cast<std::size_t>(end) + wallSumBlock - 1) / wallSumBlock) {
        for (std::size_t b = block_; b < endBlock_; ++b) {
            sums_.block[b] = WallSum{};
        }
    }

    /// Adds a contact's share: `force` on the particle, `wallTorque` = (contact point - wall
    /// origin) x force; the wall feels minus both.
    void subtract(std::uint32_t particle, const Vec3& force, const Vec3& wallTorque) {
        const std::uint32_t block = particle / wallSumBlock;
        if (block != block_) {
            store();
            block_ = block;
        }
        force_ -= force;
        torque_ -= wallTorque;
    }

    /// Stores the last block's sum.
    void finish() { store(); }

private:
    void store() {
        if (block_ < endBlock_) {
            sums_.block[block_].force = force_;
            sums_.block[block_].torque = torque_;
        }
        force_.setZero();
        torque_.setZero();
    }

    WallBlockSums& sums_;
    std::size_t block_;
    std::size_t endBlock_;
    Vec3 force_ = Vec3::Zero();
    Vec3 torque_ = Vec3::Zero();
};

} // namespace janssen
