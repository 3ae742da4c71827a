#pragma once
/// \file PairLoopChooser.h
/// Which of the two pair loops of the force computation runs, chosen by timing both now and then.
///
/// The loops give the same forces bit for bit (ForceLoopTest); only their speed differs, and which
/// is faster depends on the scene and the processor. The row loop branches on each touch test: fast
/// while the branch predictor guesses the tests right, as it does in a small bed at rest (it learns
/// the repeated sequence of some 2e4 outcomes) and wherever most list pairs are open (a sliding
/// column); a wide bed at rest defeats it, since half its tests come out either way. The
/// branch-free loop stages every list pair instead, which costs a few per cent more work and no
/// mispredictions (PerformanceLog.md, "Branches the predictor cannot learn").
///
/// In automatic mode each cycle of `cycle` force computations starts with a trial: blocks of
/// `trialSteps` computations with each loop in turn, rows, branch-free, rows, branch-free, of
/// which the second half of each block is timed; the loop with the smaller fastest time runs for
/// the rest of the cycle. Two blocks per loop, because one slow stretch of the machine (a core
/// taken away for a tenth of a second) that covers a whole block once made the wrong loop win and
/// run twice as slowly for the cycle (a 3e5-grain bed on two threads, PerformanceLog.md, eleventh
/// session); it cannot cover both blocks of a loop without covering the other loop's between them.
/// The first half of each block is the predictor's
/// warm-up: on the paper's bed the row loop needs about six steps to learn the sequence again
/// once the other loop has run for a while (311, 252, 239, 240, 181, 157, then 138-143 us per
/// step, measured), and a trial that timed those chose the slower loop for good. A timed
/// computation that rebuilt the lists is not counted.

#include <algorithm>
#include <cstdint>
#include <limits>

namespace janssen {

/// The pair loops (see the file comment).
enum class PairLoop {
    automatic,  ///< timed now and then, the faster runs
    rows,       ///< a branch per touch test
    branchFree, ///< every list pair staged, kept by its touch test's outcome
};

/// Times the two pair loops now and then and tells which to run (see the file comment).
class PairLoopChooser {
public:
    static constexpr std::uint64_t cycle = 4000;    ///< force computations per trial and choice
    static constexpr std::uint64_t trialSteps = 16; ///< computations in each block of a trial
    static constexpr std::uint64_t trialBlocks = 4; ///< blocks of a trial, the loops alternating
    /// The computations of a trial, at the start of each cycle.
    static constexpr std::uint64_t trialLength = trialBlocks * trialSteps;

    /// True for the computations of a trial that are not timed (each block's first half).
    static constexpr bool isWarmUp(std::uint64_t position) { return position % trialSteps < trialSteps / 2; }

    /// Fixes the loop, or (automatic) times both from the next computation on.
    void set(PairLoop loop) {
        mode_ = loop;
        calls_ = 0;
        choice_ = PairLoop::rows;
    }
    /// The mode set.
    PairLoop mode() const { return mode_; }

    /// The loop of the next force computation.
    PairLoop next() const {
        if (mode_ != PairLoop::automatic) {
            return mode_;
        }
        const std::uint64_t position = calls_ % cycle;
        if (position < trialLength) {
            return trialLoop(position);
        }
        return choice_;
    }

    /// True if none of the next `count` force computations belongs to a trial, so all of them run
    /// next()'s loop (two steps that share a pass share their loop too).
    bool sameLoopFor(std::uint64_t count) const {
        if (mode_ != PairLoop::automatic) {
            return true;
        }
        for (std::uint64_t k = 0; k < count; ++k) {
            if ((calls_ + k) % cycle < trialLength) {
                return false;
            }
        }
        return true;
    }
    /// Records that a force computation ran with next()'s loop, taking `seconds` (`rebuilt`: it
    /// rebuilt the lists, so its time says nothing about the loop).
    void record(double seconds, bool rebuilt) {
        if (mode_ != PairLoop::automatic) {
            return;
        }
        const std::uint64_t position = calls_ % cycle;
        if (position == 0) {
            fastestRows_ = fastestBranchFree_ = std::numeric_limits<double>::infinity();
        }
        if (position < trialLength && !isWarmUp(position) && !rebuilt) {
            double& fastest = trialLoop(position) == PairLoop::rows ? fastestRows_ : fastestBranchFree_;
            fastest = std::min(fastest, seconds);
        }
        if (position + 1 == trialLength) {
            choice_ = fastestBranchFree_ < fastestRows_ ? PairLoop::branchFree : PairLoop::rows;
        }
        ++calls_;
    }

    /// The loop of a trial's computation at `position` in the cycle (below trialLength).
    static constexpr PairLoop trialLoop(std::uint64_t position) {
        return (position / trialSteps) % 2 == 0 ? PairLoop::rows : PairLoop::branchFree;
    }

private:
    PairLoop mode_ = PairLoop::automatic;
    PairLoop choice_ = PairLoop::rows;
    std::uint64_t calls_ = 0;
    double fastestRows_ = std::numeric_limits<double>::infinity();
    double fastestBranchFree_ = std::numeric_limits<double>::infinity();
};

} // namespace janssen
