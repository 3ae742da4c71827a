#pragma once
/// \file StressProfiles.h
/// The vertical profiles a silo or column experiment asks for, from one call per sample:
///
///     StressProfileSettings settings;
///     settings.container = {Vec3(0, 0, 0), Vec3(0.025, 0.025, 0.1)}; // the walls' faces
///     settings.function = GaussianFunction(2.5e-3);                 // w = d/2
///     settings.bulkMargin = 5e-3;                                   // K away from the side walls
///     StressProfiles profiles(settings, TimeWindow{1.0, 2.0});
///     // in writeOutput():   profiles.sample(*this);
///     // at the end:         writeCsv(profiles.result(), "profiles.csv");
///
/// All profiles are functions of z, averaged over x and y (CG coordinates Z), compression positive:
/// - density rho(z), volume fraction nu(z) (the packing fraction), and sigma_xx, sigma_yy, sigma_zz
///   over the whole cross-section of the container (so A sigma_zz balances the wall forces);
/// - the same stresses over the "bulk", the cross-section shrunk by bulkMargin on each side wall,
///   and the local stress ratio K(z) = sigma_xx / sigma_zz there;
/// - for every side wall (an InfiniteWall with normal +-x or +-y) the traction the wall exerts on
///   the grains: normal stress, vertical shear stress, and their ratio, the mobilised wall friction
///   (at most mu_w, by Coulomb's law at each contact).
/// What these mean for the Janssen model is left to the drivers.

#include "CG/CGFieldGrid.h"
#include "CG/CGFunctions.h"
#include "CG/TimeAveraging.h"
#include "Math/AxisAlignedBox.h"

#include <optional>
#include <string>
#include <vector>

namespace janssen {

class DPMBase;
class ParticleHandler;
class WallHandler;
class SpeciesHandler;
class InteractionHandler;

/// What StressProfiles measures: the container, the points along z, the kernel and the bulk margin.
struct StressProfileSettings {
    /// The column's interior, bounded by the walls. The profiles cover [min.z, max.z] and average
    /// over the container's x and y extent.
    AxisAlignedBox container;
    /// Points along z (cell-centred, see CGGrid.h).
    std::size_t points = 100;
    /// The kernel; w = d/2 is the usual choice (Documentation/CoarseGraining.md).
    CGFunction function = GaussianFunction(2.5e-3);
    /// The bulk profiles leave out this much next to each side wall [m].
    double bulkMargin = 0.0;
};

/// What one side wall exerts on the grains, per unit wall area, as a function of z.
struct WallTractionProfile {
    std::string wall;                 ///< the wall's name
    std::vector<double> normalStress; ///< [Pa], pressing on the grains: positive
    std::vector<double> shearStress;  ///< [Pa], vertical: positive when the wall holds the grains up
    std::vector<double> stressRatio;  ///< shearStress / normalStress (NaN where no normal stress)
};

/// Vertical profiles of density, packing fraction, stresses and wall tractions (see the file comment);
/// every vector has one entry per z point.
struct StressProfile {
    /// The height of each point [m].
    std::vector<double> z;
    std::vector<double> density;        ///< [kg/m^3], whole cross-section
    std::vector<double> volumeFraction; ///< whole cross-section
    std::vector<double> sigmaXX;        ///< [Pa], whole cross-section
    std::vector<double> sigmaYY;        ///< [Pa], whole cross-section
    std::vector<double> sigmaZZ;        ///< [Pa], whole cross-section
    std::vector<double> bulkSigmaXX;    ///< [Pa], bulk cross-section
    std::vector<double> bulkSigmaYY;    ///< [Pa], bulk cross-section
    std::vector<double> bulkSigmaZZ;    ///< [Pa], bulk cross-section
    std::vector<double> bulkK;          ///< bulkSigmaXX / bulkSigmaZZ (NaN where bulkSigmaZZ <= 0)
    /// One traction profile per side wall.
    std::vector<WallTractionProfile> walls;
    double time = 0.0; ///< mean time of the samples
    /// The number of snapshots averaged.
    std::size_t samples = 0;

    /// The number of z points.
    std::size_t size() const { return z.size(); }
};

/// Columns z, density, volumeFraction, sigma_xx, sigma_yy, sigma_zz, bulk_sigma_xx, bulk_sigma_yy,
/// bulk_sigma_zz, bulk_K, then `<wall>_normalStress`, `<wall>_shearStress`, `<wall>_stressRatio`
/// per side wall, after '#' comment lines. Throws std::runtime_error if the file cannot be written.
void writeCsv(const StressProfile& profile, const std::string& path);

/// Time-averaged vertical stress profiles of a column, sampled during a run (see the file comment).
class StressProfiles {
public:
    /// Throws std::invalid_argument if the container (or its bulk part) is empty.
    explicit StressProfiles(StressProfileSettings settings, TimeWindow window = {});

    /// Adds the current state if its time lies in the window (otherwise does nothing, at no cost).
    /// Returns true if it was added.
    bool sample(const DPMBase& simulation);
    /// The same for an explicit state.
    bool sample(double time, const ParticleHandler& particles, const WallHandler& walls,
                const SpeciesHandler& species, const InteractionHandler& interactions);

    /// The number of snapshots taken so far.
    std::size_t sampleCount() const { return average_.sampleCount(); }
    /// The time-averaged profiles; ratios (K, wall friction) are ratios of the averaged stresses.
    /// Throws std::logic_error before the first sample.
    StressProfile result() const;

    /// The settings it was made with.
    const StressProfileSettings& settings() const { return settings_; }

private:
    /// The linear sums of one snapshot, which average over time.
    struct Sums {
        CGFieldGrid section;
        CGFieldGrid bulk;
        std::vector<std::string> wallNames;
        std::vector<std::vector<double>> wallNormal; ///< per side wall, per point: normal traction
        std::vector<std::vector<double>> wallShear;

        void addScaled(const Sums& other, double weight);
        void scale(double factor);
    };

    Sums measure(double time, const ParticleHandler& particles, const WallHandler& walls,
                 const SpeciesHandler& species, const InteractionHandler& interactions) const;

    StressProfileSettings settings_;
    AxisAlignedBox bulk_;
    TimeAverage<Sums> average_;
};

/// The profiles of the simulation's current state alone (one snapshot).
StressProfile measureStressProfile(const DPMBase& simulation, const StressProfileSettings& settings);

} // namespace janssen
