#include "CG/StressProfiles.h"

#include "CG/CoarseGraining.h"
#include "DPMBase.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace janssen {

namespace {

constexpr double notANumber = std::numeric_limits<double>::quiet_NaN();

/// A side wall's horizontal axis (0 = x, 1 = y), or -1 if the wall is not a vertical plane
/// perpendicular to x or y.
int sideWallAxis(const InfiniteWall& wall) {
    const Vec3& n = wall.normal();
    for (int axis = 0; axis < 2; ++axis) {
        if (std::abs(std::abs(n[axis]) - 1.0) < 1e-12) {
            return axis;
        }
    }
    return -1;
}

double ratioOrNaN(double numerator, double denominator) {
    return denominator > 0.0 ? numerator / denominator : notANumber;
}

} // namespace

StressProfiles::StressProfiles(StressProfileSettings settings, TimeWindow window)
    : settings_(std::move(settings)), average_(window) {
    bulk_ = settings_.container;
    for (int k = 0; k < 2; ++k) {
        bulk_.min[k] += settings_.bulkMargin;
        bulk_.max[k] -= settings_.bulkMargin;
    }
    if (settings_.container.isEmpty() || !(bulk_.max.x() > bulk_.min.x() && bulk_.max.y() > bulk_.min.y())) {
        throw std::invalid_argument("stress profiles: the container, shrunk by the bulk margin, is empty");
    }
    if (settings_.points == 0) {
        throw std::invalid_argument("stress profiles: at least one point along z is needed");
    }
}

StressProfiles::Sums StressProfiles::measure(double time, const ParticleHandler& particles,
                                             const WallHandler& walls, const SpeciesHandler& species,
                                             const InteractionHandler& interactions) const {
    const std::array<std::size_t, 3> points{1, 1, settings_.points};
    const CoarseGraining section(CGGrid(CGCoordinates::Z, settings_.container, points), settings_.function);
    const CoarseGraining bulk(CGGrid(CGCoordinates::Z, bulk_, points), settings_.function);
    Sums sums{section.evaluate(time, particles, walls, species, interactions),
              bulk.evaluate(time, particles, walls, species, interactions),
              {},
              {},
              {}};

    // Side-wall tractions: sum over the wall's contacts of f phi(z - z_c) / (wall width).
    const CGGrid& grid = section.grid();
    const double reach = cutoffOf(settings_.function);
    std::vector<int> column(walls.size(), -1);
    std::vector<double> inverseWidth(walls.size(), 0.0);
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const int axis = sideWallAxis(walls[w]);
        if (axis < 0) {
            continue;
        }
        column[w] = static_cast<int>(sums.wallNames.size());
        const int across = 1 - axis; // the wall's horizontal extent runs along the other axis
        inverseWidth[w] = 1.0 / (settings_.container.max[across] - settings_.container.min[across]);
        sums.wallNames.push_back(walls[w].name());
        sums.wallNormal.emplace_back(settings_.points, 0.0);
        sums.wallShear.emplace_back(settings_.points, 0.0);
    }
    interactions.forEachContact(particles, walls, species, [&](const ContactView& contact) {
        if (!contact.isWallContact || column[contact.second] < 0) {
            return;
        }
        const auto wallColumn = static_cast<std::size_t>(column[contact.second]);
        const double normalForce =
            contact.force.dot(contact.normal); // normal points from the wall to the grain
        const double zc = contact.contactPoint.z();
        const auto range = grid.pointsBetween(2, zc - reach, zc + reach);
        for (std::size_t j = range.first; !range.empty() && j <= range.last; ++j) {
            const double phi = inverseWidth[contact.second] *
                               valueOf(settings_.function, Vec3(0.0, 0.0, grid.coordinate(2, j) - zc), 1);
            sums.wallNormal[wallColumn][j] += phi * normalForce;
            sums.wallShear[wallColumn][j] += phi * contact.force.z();
        }
    });
    return sums;
}

void StressProfiles::Sums::addScaled(const Sums& other, double weight) {
    if (other.wallNames != wallNames) {
        throw std::invalid_argument("stress profiles: the set of side walls changed between samples");
    }
    section.addScaled(other.section, weight);
    bulk.addScaled(other.bulk, weight);
    for (std::size_t w = 0; w < wallNames.size(); ++w) {
        for (std::size_t j = 0; j < wallNormal[w].size(); ++j) {
            wallNormal[w][j] += weight * other.wallNormal[w][j];
            wallShear[w][j] += weight * other.wallShear[w][j];
        }
    }
}

void StressProfiles::Sums::scale(double factor) {
    section.scale(factor);
    bulk.scale(factor);
    for (std::size_t w = 0; w < wallNames.size(); ++w) {
        for (std::size_t j = 0; j < wallNormal[w].size(); ++j) {
            wallNormal[w][j] *= factor;
            wallShear[w][j] *= factor;
        }
    }
}

bool StressProfiles::sample(double time, const ParticleHandler& particles, const WallHandler& walls,
                            const SpeciesHandler& species, const InteractionHandler& interactions) {
    if (!average_.accepts(time)) {
        return false;
    }
    return average_.add(measure(time, particles, walls, species, interactions), time);
}

bool StressProfiles::sample(const DPMBase& simulation) {
    return sample(simulation.time(), simulation.particles(), simulation.walls(), simulation.species(),
                  simulation.interactions());
}

StressProfile StressProfiles::result() const {
    const Sums mean = average_.average();
    StressProfile profile;
    profile.time = average_.meanTime();
    profile.samples = average_.sampleCount();
    const std::size_t n = mean.section.size();
    for (std::size_t j = 0; j < n; ++j) {
        const CGFields& whole = mean.section[j];
        const CGFields& bulk = mean.bulk[j];
        const Matrix3 sigma = whole.stress();
        const Matrix3 bulkSigma = bulk.stress();
        profile.z.push_back(mean.section.grid.coordinate(2, j));
        profile.density.push_back(whole.density);
        profile.volumeFraction.push_back(whole.volumeFraction);
        profile.sigmaXX.push_back(sigma(0, 0));
        profile.sigmaYY.push_back(sigma(1, 1));
        profile.sigmaZZ.push_back(sigma(2, 2));
        profile.bulkSigmaXX.push_back(bulkSigma(0, 0));
        profile.bulkSigmaYY.push_back(bulkSigma(1, 1));
        profile.bulkSigmaZZ.push_back(bulkSigma(2, 2));
        profile.bulkK.push_back(ratioOrNaN(bulkSigma(0, 0), bulkSigma(2, 2)));
    }
    for (std::size_t w = 0; w < mean.wallNames.size(); ++w) {
        WallTractionProfile wall;
        wall.wall = mean.wallNames[w];
        wall.normalStress = mean.wallNormal[w];
        wall.shearStress = mean.wallShear[w];
        for (std::size_t j = 0; j < n; ++j) {
            wall.stressRatio.push_back(ratioOrNaN(wall.shearStress[j], wall.normalStress[j]));
        }
        profile.walls.push_back(std::move(wall));
    }
    return profile;
}

StressProfile measureStressProfile(const DPMBase& simulation, const StressProfileSettings& settings) {
    StressProfiles profiles(settings);
    profiles.sample(simulation);
    return profiles.result();
}

void writeCsv(const StressProfile& profile, const std::string& path) {
    std::ofstream file(path);
    if (!file) {
        throw std::runtime_error("stress profiles: cannot open " + path + " for writing");
    }
    file.precision(std::numeric_limits<double>::max_digits10);
    file << "# JanssenDPM vertical stress profiles (CG coordinates Z), compression positive, SI units\n"
         << "# time " << profile.time << " s, " << profile.samples << " snapshot(s)\n"
         << "# bulk_*: cross-section without the layers next to the side walls; bulk_K = bulk_sigma_xx / "
            "bulk_sigma_zz\n"
         << "# <wall>_*: traction of each side wall on the grains; stressRatio = shear / normal\n";
    file << "z,density,volumeFraction,sigma_xx,sigma_yy,sigma_zz,bulk_sigma_xx,bulk_sigma_yy,bulk_sigma_zz,"
            "bulk_K";
    for (const WallTractionProfile& wall : profile.walls) {
        file << "," << wall.wall << "_normalStress," << wall.wall << "_shearStress," << wall.wall
             << "_stressRatio";
    }
    file << "\n";
    for (std::size_t j = 0; j < profile.size(); ++j) {
        file << profile.z[j] << "," << profile.density[j] << "," << profile.volumeFraction[j] << ","
             << profile.sigmaXX[j] << "," << profile.sigmaYY[j] << "," << profile.sigmaZZ[j] << ","
             << profile.bulkSigmaXX[j] << "," << profile.bulkSigmaYY[j] << "," << profile.bulkSigmaZZ[j]
             << "," << profile.bulkK[j];
        for (const WallTractionProfile& wall : profile.walls) {
            file << "," << wall.normalStress[j] << "," << wall.shearStress[j] << "," << wall.stressRatio[j];
        }
        file << "\n";
    }
    if (!file) {
        throw std::runtime_error("stress profiles: writing " + path + " failed");
    }
}

} // namespace janssen
