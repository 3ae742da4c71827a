#include "Particles/ParticleHandler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace janssen {

ParticleIndex ParticleHandler::add(const Vec3& p, double r, SpeciesIndex s, double density, const Vec3& v,
                                   const Vec3& w) {
    if (!(r > 0.0) || !std::isfinite(r)) {
        std::ostringstream message;
        message << "particle radius " << r << " is outside its allowed range (0, inf) m";
        throw std::invalid_argument(message.str());
    }
    if (!(density > 0.0) || !std::isfinite(density)) {
        std::ostringstream message;
        message << "particle density " << density << " is outside its allowed range (0, inf) kg/m^3";
        throw std::invalid_argument(message.str());
    }
    if (!p.allFinite() || !v.allFinite() || !w.allFinite()) {
        throw std::invalid_argument("particle position and velocities must be finite");
    }
    const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double inertia = 0.4 * m * r * r;
    position.push_back(p);
    velocity.push_back(v);
    angularVelocity.push_back(w);
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    inverseMass.push_back(1.0 / m);
    inverseInertia.push_back(1.0 / inertia);
    species.push_back(s);
    id.push_back(nextId_++);
    return static_cast<ParticleIndex>(radius.size() - 1);
}

void ParticleHandler::clear() {
    for (auto* array : {&position, &velocity, &angularVelocity, &force, &torque}) {
        array->clear();
    }
    for (auto* array : {&radius, &mass, &inverseMass, &inverseInertia}) {
        array->clear();
    }
    species.clear();
    id.clear();
    nextId_ = 0;
}

void ParticleHandler::reserve(std::size_t n) {
    for (auto* array : {&position, &velocity, &angularVelocity, &force, &torque}) {
        array->reserve(n);
    }
    for (auto* array : {&radius, &mass, &inverseMass, &inverseInertia}) {
        array->reserve(n);
    }
    species.reserve(n);
    id.reserve(n);
}

void ParticleHandler::moveGapTo(std::size_t split) {
    for (auto* array : {&position, &velocity, &angularVelocity, &force, &torque}) {
        array->moveGapTo(split);
    }
    for (auto* array : {&radius, &mass, &inverseMass, &inverseInertia}) {
        array->moveGapTo(split);
    }
}

namespace {
template <class Array>
void reorder(Array& values, const std::vector<std::uint32_t>& newToOld) {
    Array reordered(values.size());
    for (std::size_t k = 0; k < newToOld.size(); ++k) {
        reordered[k] = values[newToOld[k]];
    }
    values.swap(reordered);
}
} // namespace

void ParticleHandler::permute(const std::vector<std::uint32_t>& newToOld) {
    if (newToOld.size() != size()) {
        throw std::invalid_argument("permute: the permutation has " + std::to_string(newToOld.size()) +
                                    " entries for " + std::to_string(size()) + " particles");
    }
    for (auto* array : {&position, &velocity, &angularVelocity, &force, &torque}) {
        reorder(*array, newToOld);
    }
    for (auto* array : {&radius, &mass, &inverseMass, &inverseInertia}) {
        reorder(*array, newToOld);
    }
    reorder(species, newToOld);
    reorder(id, newToOld);
}

void ParticleHandler::restoreIds(std::vector<ParticleId> ids) {
    if (ids.size() != size()) {
        throw std::invalid_argument("restoreIds: " + std::to_string(ids.size()) + " ids for " +
                                    std::to_string(size()) + " particles");
    }
    std::vector<ParticleId> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        throw std::invalid_argument("restoreIds: particle id " +
                                    std::to_string(*std::adjacent_find(sorted.begin(), sorted.end())) +
                                    " occurs twice");
    }
    id = std::move(ids);
    nextId_ = sorted.empty() ? 0 : sorted.back() + 1;
}

double ParticleHandler::totalMass() const {
    double sum = 0.0;
    for (double m : mass) {
        sum += m;
    }
    return sum;
}

double ParticleHandler::maxRadius() const {
    return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

double ParticleHandler::minRadius() const {
    return radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end());
}

double ParticleHandler::translationalKineticEnergy() const {
    double sum = 0.0;
    for (std::size_t i = 0; i < size(); ++i) {
        sum += 0.5 * mass[i] * velocity[i].squaredNorm();
    }
    return sum;
}

double ParticleHandler::rotationalKineticEnergy() const {
    double sum = 0.0;
    for (std::size_t i = 0; i < size(); ++i) {
        sum += 0.5 * angularVelocity[i].squaredNorm() / inverseInertia[i];
    }
    return sum;
}

Vec3 ParticleHandler::totalMomentum() const {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < size(); ++i) {
        sum += mass[i] * velocity[i];
    }
    return sum;
}

Vec3 ParticleHandler::centreOfMass() const {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < size(); ++i) {
        sum += mass[i] * position[i];
    }
    const double m = totalMass();
    return m > 0.0 ? Vec3(sum / m) : Vec3(Vec3::Zero());
}

} // namespace janssen
