#include "Integration/VelocityVerlet.h"

#include <algorithm>
#include <cstdint>

namespace janssen {

void kickParticles(ParticleHandler& particles, double halfTimeStep, bool rotation, unsigned threads) {
    const auto n = static_cast<std::int64_t>(particles.size());
    // Restrict-qualified local pointers: the arrays never overlap, and saying so lets the compiler
    // keep them in registers and vectorise.
    Vec3* __restrict const velocity = particles.velocity.data();
    Vec3* __restrict const angularVelocity = particles.angularVelocity.data();
    const Vec3* __restrict const force = particles.force.data();
    const Vec3* __restrict const torque = particles.torque.data();
    const double* __restrict const inverseMass = particles.inverseMass.data();
    const double* __restrict const inverseInertia = particles.inverseInertia.data();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
    for (std::int64_t i = 0; i < n; ++i) {
        velocity[i] += (halfTimeStep * inverseMass[i]) * force[i];
        if (rotation) {
            angularVelocity[i] += (halfTimeStep * inverseInertia[i]) * torque[i];
        }
    }
}

void kickParticleRange(ParticleHandler& particles, double halfTimeStep, bool rotation, std::size_t begin,
                       std::size_t end) {
    Vec3* __restrict const velocity = particles.velocity.data();
    Vec3* __restrict const angularVelocity = particles.angularVelocity.data();
    const Vec3* __restrict const force = particles.force.data();
    const Vec3* __restrict const torque = particles.torque.data();
    const double* __restrict const inverseMass = particles.inverseMass.data();
    const double* __restrict const inverseInertia = particles.inverseInertia.data();
    for (std::size_t i = begin; i < end; ++i) {
        velocity[i] += (halfTimeStep * inverseMass[i]) * force[i];
        if (rotation) {
            angularVelocity[i] += (halfTimeStep * inverseInertia[i]) * torque[i];
        }
    }
}

void driftParticles(ParticleHandler& particles, double timeStep, unsigned threads) {
    const auto n = static_cast<std::int64_t>(particles.size());
    Vec3* __restrict const position = particles.position.data();
    const Vec3* __restrict const velocity = particles.velocity.data();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
    for (std::int64_t i = 0; i < n; ++i) {
        position[i] += timeStep * velocity[i];
    }
}

DisplacementCheck kickAndDriftParticles(ParticleHandler& particles, double halfTimeStep, double timeStep,
                                        bool rotation, unsigned threads, const Vec3* reference) {
    const auto n = static_cast<std::int64_t>(particles.size());
    Vec3* __restrict const position = particles.position.data();
    Vec3* __restrict const velocity = particles.velocity.data();
    Vec3* __restrict const angularVelocity = particles.angularVelocity.data();
    const Vec3* __restrict const force = particles.force.data();
    const Vec3* __restrict const torque = particles.torque.data();
    const double* __restrict const inverseMass = particles.inverseMass.data();
    const double* __restrict const inverseInertia = particles.inverseInertia.data();
    double maxSquared = 0.0;
    bool nonFinite = false;
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(max                \
                                                                                          : maxSquared)      \
    reduction(||                                                                                             \
              : nonFinite)
    for (std::int64_t i = 0; i < n; ++i) {
        velocity[i] += (halfTimeStep * inverseMass[i]) * force[i];
        if (rotation) {
            angularVelocity[i] += (halfTimeStep * inverseInertia[i]) * torque[i];
        }
        position[i] += timeStep * velocity[i];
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
