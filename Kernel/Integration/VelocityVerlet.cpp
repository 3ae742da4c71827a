#include "Integration/VelocityVerlet.h"

#include <cstdint>

namespace janssen {

void kickParticles(ParticleHandler& particles, double halfTimeStep, bool rotation, unsigned threads) {
    const auto n = static_cast<std::int64_t>(particles.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
    for (std::int64_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        particles.velocity[i] += (halfTimeStep * particles.inverseMass[i]) * particles.force[i];
        if (rotation) {
            particles.angularVelocity[i] +=
                (halfTimeStep * particles.inverseInertia[i]) * particles.torque[i];
        }
    }
}

void driftParticles(ParticleHandler& particles, double timeStep, unsigned threads) {
    const auto n = static_cast<std::int64_t>(particles.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
    for (std::int64_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        particles.position[i] += timeStep * particles.velocity[i];
    }
}

} // namespace janssen
