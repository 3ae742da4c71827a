#include "Integration/VelocityVerlet.h"

#include <algorithm>
#include <cstdint>

namespace janssen {

namespace {

/// The arrays a half kick reads and writes, as restrict-qualified pointers: they never overlap,
/// and saying so lets the compiler keep them in registers and vectorise.
struct KickArrays {
    explicit KickArrays(ParticleHandler& particles)
        : velocity(particles.velocity.data()), angularVelocity(particles.angularVelocity.data()),
          force(particles.force.data()), torque(particles.torque.data()),
          inverseMass(particles.inverseMass.data()), inverseInertia(particles.inverseInertia.data()) {}
    /// v += h F / m and, with rotation, omega += h T / I for particle i.
    void kick(std::size_t i, double halfTimeStep, bool rotation) const {
        velocity[i] += (halfTimeStep * inverseMass[i]) * force[i];
        if (rotation) {
            angularVelocity[i] += (halfTimeStep * inverseInertia[i]) * torque[i];
        }
    }
    Vec3* __restrict velocity;
    Vec3* __restrict angularVelocity;
    const Vec3* __restrict force;
    const Vec3* __restrict torque;
    const double* __restrict inverseMass;
    const double* __restrict inverseInertia;
};

} // namespace

void kickParticleRange(ParticleHandler& particles, double halfTimeStep, bool rotation, std::size_t begin,
                       std::size_t end) {
    const KickArrays arrays(particles);
    for (std::size_t i = begin; i < end; ++i) {
        arrays.kick(i, halfTimeStep, rotation);
    }
}

DisplacementCheck kickAndDriftParticles(ParticleHandler& particles, double halfTimeStep, double timeStep,
                                        bool rotation, unsigned threads, const Vec3* reference) {
    const auto n = static_cast<std::int64_t>(particles.size());
    const KickArrays arrays(particles);
    Vec3* __restrict const position = particles.position.data();
    double maxSquared = 0.0;
    bool nonFinite = false;
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(max                \
                                                                                          : maxSquared)      \
    reduction(||                                                                                             \
              : nonFinite)
    for (std::int64_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        arrays.kick(i, halfTimeStep, rotation);
        position[i] += timeStep * arrays.velocity[i];
        if (reference != nullptr) {
            const double displacementSquared = (position[i] - reference[i]).squaredNorm();
            // NaN fails every comparison: test for "not below", and test each value (a maximum
            // would drop a NaN).
            nonFinite = nonFinite || !(displacementSquared < 1e300);
            maxSquared = std::max(maxSquared, displacementSquared);
        }
    }
    return {maxSquared, nonFinite};
}

} // namespace janssen
