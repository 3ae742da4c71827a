#include "Integration/VelocityVerlet.h"

namespace janssen {

void kickParticles(ParticleHandler& particles, double halfTimeStep, bool rotation) {
    const std::size_t n = particles.size();
    for (std::size_t i = 0; i < n; ++i) {
        particles.velocity[i] += (halfTimeStep * particles.inverseMass[i]) * particles.force[i];
    }
    if (rotation) {
        for (std::size_t i = 0; i < n; ++i) {
            particles.angularVelocity[i] +=
                (halfTimeStep * particles.inverseInertia[i]) * particles.torque[i];
        }
    }
}

void driftParticles(ParticleHandler& particles, double timeStep) {
    const std::size_t n = particles.size();
    for (std::size_t i = 0; i < n; ++i) {
        particles.position[i] += timeStep * particles.velocity[i];
    }
}

} // namespace janssen
