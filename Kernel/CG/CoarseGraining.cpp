#include "CG/CoarseGraining.h"

#include "DPMBase.h"

#include <numbers>

namespace janssen {

namespace {

/// Adds particles and contacts to the fields of a grid with one kernel type, so the kernel is
/// inlined into the loops over grid points.
template <class Function>
class FieldAccumulator {
public:
    FieldAccumulator(const CGGrid& grid, const Function& function, std::vector<CGFields>& fields)
        : grid_(grid), function_(function), fields_(fields), dimensions_(grid.dimensions()),
          reach_(function.cutoff()) {}

    /// rho, nu, rho V and the momentum flux of one particle.
    void addParticle(const Vec3& position, double mass, double volume, const Vec3& velocity) {
        if (!grid_.inAveragedExtent(position)) {
            return;
        }
        const Matrix3 flux = mass * velocity * velocity.transpose();
        const Vec3 momentum = mass * velocity;
        forEachPointNear(position, position, [&](CGFields& fields, const Vec3& point) {
            const double phi = kernelAt(point - position);
            if (phi == 0.0) {
                return;
            }
            fields.density += mass * phi;
            fields.volumeFraction += volume * phi;
            fields.momentum += phi * momentum;
            fields.momentumFlux += phi * flux;
        });
    }

    /// The contact stress along the branch vector from the particle's centre to its partner's
    /// centre (pairs) or to the wall's surface (walls), and for wall contacts the interaction force
    /// density there.
    ///
    /// A wall contact is placed on the wall's surface, at the foot of the perpendicular from the
    /// centre, rather than in the middle of the overlap (which lies half an overlap inside the
    /// wall, on the same line): the wall's force acts where the wall is, so a domain whose faces
    /// are the walls holds every wall force. Any point on that line makes the momentum balance exact.
    void addContact(const ContactView& contact, const ParticleHandler& particles, const WallHandler& walls) {
        const Vec3& centre = particles.position[contact.first];
        const Vec3 branchEnd = contact.isWallContact
                                   ? Vec3(centre - walls[contact.second].distance(centre) * contact.normal)
                                   : particles.position[contact.second];
        double sBegin = 0.0;
        double sEnd = 1.0;
        if (grid_.clipToAveragedExtent(centre, branchEnd, sBegin, sEnd)) {
            const Matrix3 forceBranch = contact.force * (centre - branchEnd).transpose();
            forEachPointNear(centre.cwiseMin(branchEnd), centre.cwiseMax(branchEnd),
                             [&](CGFields& fields, const Vec3& point) {
                                 const double line =
                                     lineIntegralAt(point - centre, point - branchEnd, sBegin, sEnd);
                                 if (line != 0.0) {
                                     fields.contactStress += line * forceBranch;
                                 }
                             });
        }
        if (contact.isWallContact && grid_.inAveragedExtent(branchEnd)) {
            const Vec3& where = branchEnd;
            forEachPointNear(where, where, [&](CGFields& fields, const Vec3& point) {
                const double phi = kernelAt(point - where);
                if (phi != 0.0) {
                    fields.interactionForceDensity += phi * contact.force;
                }
            });
        }
    }

private:
    /// The kernel as the grid sees it: resolved components of the offset, times 1/L per averaged direction.
    double kernelAt(const Vec3& offset) const {
        return grid_.averagedWeight() *
               function_.value(offset.cwiseProduct(grid_.resolvedMask()), dimensions_);
    }
    double lineIntegralAt(const Vec3& start, const Vec3& end, double sBegin, double sEnd) const {
        const Vec3& mask = grid_.resolvedMask();
        return grid_.averagedWeight() * function_.lineIntegral(start.cwiseProduct(mask),
                                                               end.cwiseProduct(mask), dimensions_, sBegin,
                                                               sEnd);
    }

    /// Calls visit(fields, point) for every grid point within the kernel's reach of the box [low, high].
    template <class Visit>
    void forEachPointNear(const Vec3& low, const Vec3& high, Visit&& visit) {
        std::array<CGGrid::IndexRange, 3> range;
        for (int k = 0; k < 3; ++k) {
            range[static_cast<std::size_t>(k)] = grid_.pointsBetween(k, low[k] - reach_, high[k] + reach_);
            if (range[static_cast<std::size_t>(k)].empty()) {
                return;
            }
        }
        Vec3 point;
        for (std::size_t iz = range[2].first; iz <= range[2].last; ++iz) {
            point.z() = grid_.coordinate(2, iz);
            for (std::size_t iy = range[1].first; iy <= range[1].last; ++iy) {
                point.y() = grid_.coordinate(1, iy);
                for (std::size_t ix = range[0].first; ix <= range[0].last; ++ix) {
                    point.x() = grid_.coordinate(0, ix);
                    visit(fields_[grid_.index(ix, iy, iz)], point);
                }
            }
        }
    }

    const CGGrid& grid_;
    const Function& function_;
    std::vector<CGFields>& fields_;
    int dimensions_;
    double reach_;
};

template <class Function>
void addParticles(FieldAccumulator<Function>& accumulator, const ParticleHandler& particles) {
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double r = particles.radius[i];
        const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
        accumulator.addParticle(particles.position[i], particles.mass[i], volume, particles.velocity[i]);
    }
}

/// The fields of one snapshot: every particle's mass, volume and momentum, then whatever
/// addContacts(accumulator) adds (nothing for the particle fields alone).
template <class AddContacts>
CGFieldGrid accumulateSnapshot(const CGGrid& grid, const CGFunction& function, double time,
                               const ParticleHandler& particles, AddContacts addContacts) {
    CGFieldGrid result(grid, describe(function));
    result.time = result.firstTime = result.lastTime = time;
    std::visit(
        [&](const auto& kernel) {
            FieldAccumulator accumulator(grid, kernel, result.fields);
            addParticles(accumulator, particles);
            addContacts(accumulator);
        },
        function);
    return result;
}

} // namespace

CGFieldGrid CoarseGraining::evaluate(double time, const ParticleHandler& particles, const WallHandler& walls,
                                     const SpeciesHandler& species,
                                     const InteractionHandler& interactions) const {
    return accumulateSnapshot(grid_, function_, time, particles, [&](auto& accumulator) {
        interactions.forEachContact(particles, walls, species, [&](const ContactView& contact) {
            accumulator.addContact(contact, particles, walls);
        });
    });
}

CGFieldGrid CoarseGraining::evaluate(const DPMBase& simulation) const {
    return evaluate(simulation.time(), simulation.particles(), simulation.walls(), simulation.species(),
                    simulation.interactions());
}

CGFieldGrid CoarseGraining::evaluateParticles(double time, const ParticleHandler& particles) const {
    return accumulateSnapshot(grid_, function_, time, particles, [](auto&) {});
}

} // namespace janssen
