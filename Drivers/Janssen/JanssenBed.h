#pragma once
/// \file JanssenBed.h
/// What the three Janssen experiments share (paper Sec. II B): an open box of width W (x), depth D
/// (y) with a base at z = 0 and four frictional side walls, filled by pouring N spheres that are
/// then left to come to rest; the measurements of Sec. III (the force on the base, the forces on
/// every side wall, the width and height of the bed); and the settled-bed file that lets every
/// moving-wall or free-wall run start from the same bed.
///
/// A run goes through phases: Filling (particles are poured and settle), then, for the dynamic
/// drivers, Stroke (the x = W wall moves), then Done. Subclasses say what the x = W wall is
/// (makeMovingWall), what happens when the bed has settled (startStroke), during the stroke
/// (strokeStep) and when the stroke is over (strokeFinished).

#include "DPMBase.h"

#include <optional>
#include <string>

namespace janssen {

class JanssenBed : public DPMBase {
public:
    enum class Phase { Filling, Stroke, Done };

    void declareConfig(ConfigSchema& schema) override;
    void setupInitialConditions() override;
    void actionsAfterTimeStep() override;
    bool continueSolve() const override { return phase_ != Phase::Done; }
    /// The steps until the next settling check or CG profile, in filling, or until the stroke's
    /// end can come (strokeStepsWithoutEvent).
    std::uint64_t stepsWithoutActions() override;
    void actionsAfterSolve() override;

    Phase phase() const { return phase_; }
    /// The current width W: the position of the x = W wall [m].
    double width() const;
    double depth() const { return depth_; }
    /// F_base: the vertical force the particles exert on the base [N].
    double baseForce() const;
    /// The vertical force the side walls exert on the particles (their friction carries this part
    /// of the weight) [N].
    double sideWallVerticalForce() const;
    double weight() const;
    /// The model height H = H0 W0 / W of the paper (Eq. 10) [m].
    double modelHeight() const;
    /// The measured bed height: twice the mass-weighted mean height of the particle centres (a bed of
    /// uniform density from 0 to H has its centre of mass at H/2) [m].
    double measuredHeight() const;
    /// Kinetic energy relative to M g d, the criterion for "at rest".
    double relativeKineticEnergy() const;
    /// When the bed came to rest (end of filling), or nullopt while filling.
    std::optional<double> settledTime() const { return settledTime_; }

protected:
    /// The x = W wall. The default is a fixed InfiniteWall; subclasses may return one that moves.
    virtual InfiniteWall& makeMovingWall(SpeciesIndex wallSpecies, double width);
    /// Called once when the bed has settled; return true to go on to the stroke phase.
    virtual bool startStroke() { return false; }
    /// Called every step of the stroke; return false when the stroke is over.
    virtual bool strokeStep() { return false; }
    /// How many of the coming stroke steps strokeStep is sure to return true in, doing nothing
    /// else (0, the default: it is called every step).
    virtual std::uint64_t strokeStepsWithoutEvent() { return 0; }
    /// Called once after the stroke.
    virtual void strokeFinished() {}
    /// Writes the coarse-grained vertical profiles of the current state (Kernel/CG/StressProfiles.h)
    /// over the bed's cross-section, from the base to its top.
    void writeStressProfile(const std::string& path) const;
    /// Prints the force balance F_base + side-wall friction = M g of the current state.
    void printForceBalance(const std::string& when) const;

    /// Steps between two of the run's periodic checks (1 ms of simulated time): whether the bed
    /// has settled, in filling, and a free wall's end width, in its stroke.
    std::uint64_t settlingCheckInterval() const;

    InfiniteWall& base() { return *base_; }
    InfiniteWall& movingWall() { return *movingWall_; }
    const InfiniteWall& movingWall() const { return *movingWall_; }
    double initialWidth() const { return initialWidth_; }

private:
    void buildSpecies();
    void buildWalls();
    void insertBatch(std::size_t count, double bottom);
    void loadSettledBed(const std::string& path);
    void registerColumns();
    double bedTop() const;
    void fillingStep();
    /// During filling: inserts the next batch when due, and says whether the bed has now settled.
    bool bedHasSettled();
    /// Steps between two CG profiles (cg.interval), 0 without them.
    std::uint64_t profileInterval();

    SpeciesIndex particleSpecies_ = 0;
    SpeciesIndex wallSpecies_ = 0;
    InfiniteWall* base_ = nullptr;
    InfiniteWall* movingWall_ = nullptr;
    double initialWidth_ = 0.0;
    double depth_ = 0.0;
    double initialHeight_ = 0.0; ///< H0 of the model
    double diameter_ = 0.0;
    Phase phase_ = Phase::Filling;
    std::size_t particlesToInsert_ = 0;
    std::size_t batchSize_ = 0;
    double batchStartTime_ = 0.0;
    std::optional<double> restSince_;
    std::optional<double> settledTime_;
    bool mustSettle_ = true; ///< false for a loaded bed, unless fill.resettle asks to settle it again
    std::optional<std::uint64_t> profileEvery_; ///< steps between CG profiles, 0 = none
    // The weight, kept for the CSV, which reads it every step, until particles are inserted.
    mutable double weight_ = 0.0;
    mutable std::size_t weightParticleCount_ = 0;
};

} // namespace janssen
