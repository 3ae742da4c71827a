#include "Integration/VelocityVerlet.h"

#include "Math/FloatingPoint.h"
#include "Math/VectorClones.h"

#include <algorithm>
#include <cstdint>

namespace janssen {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the kicks read arrays of Vec3 as flat arrays of doubles");

/// The particle arrays of a kick and drift of the particles [begin, end) as flat arrays of doubles
/// (x, y, z of particle i at 3i, 3i + 1, 3i + 2, for i in the range: each array's segment, which
/// the range's side of the arrays' gap decides): plain pointers in locals are what lets the
/// compiler vectorise the loops below (through the Vec3 arrays of the handler it reloaded every
/// pointer in every iteration).
struct FlatArrays {
    FlatArrays(ParticleHandler& particles, std::size_t begin, std::size_t end,
               const GappedArray<Vec3>* referencePositions = nullptr)
        : velocity(particles.velocity.segment(begin, end)->data()),
          angularVelocity(particles.angularVelocity.segment(begin, end)->data()),
          position(particles.position.segment(begin, end)->data()),
          force(particles.force.segment(begin, end)->data()),
          torque(particles.torque.segment(begin, end)->data()),
          inverseMass(particles.inverseMass.segment(begin, end)),
          inverseInertia(particles.inverseInertia.segment(begin, end)),
          reference(referencePositions == nullptr ? nullptr
                                                  : referencePositions->segment(begin, end)->data()) {}
    double* velocity;
    double* angularVelocity;
    double* position;
    double* force;
    const double* torque;
    const double* inverseMass;
    const double* inverseInertia;
    const double* reference;
};

/// v += (h / m) F, or omega += (h / I) T, for the particles [begin, end): the operations of
/// `v += (h * inverseMass) * F` on a Vec3, component by component.
[[gnu::always_inline]] inline void kickVectors(double* __restrict vector, const double* __restrict rate,
                                               const double* __restrict inverseInertia, double halfTimeStep,
                                               std::size_t begin, std::size_t end) {
#pragma omp simd
    for (std::size_t i = begin; i < end; ++i) {
        const double scale = halfTimeStep * inverseInertia[i];
        vector[3 * i] += scale * rate[3 * i];
        vector[3 * i + 1] += scale * rate[3 * i + 1];
        vector[3 * i + 2] += scale * rate[3 * i + 2];
    }
}

/// The half kick of the velocities, the drift, and either (if MeasureDisplacement) the largest
/// squared displacement from the reference or else the largest squared speed of the drift (what
/// bounds the displacement then), with the sum of the squares (a NaN or infinity anywhere makes
/// the sum non-finite; the maximum alone would drop a NaN). Each caller gets only what it uses:
/// a measured step restarts the bound from the displacements, a bounded one grows it by the speed.
/// If StartForces, the kick's force, once used, is set to the step's m g (the force loop then
/// skips its own pass over the forces to set it).
template <bool MeasureDisplacement, bool StartForces>
[[gnu::always_inline]] inline void
kickAndDriftVelocities(const FlatArrays& a, const double* __restrict mass, const Vec3& gravity,
                       double halfTimeStep, double timeStep, std::size_t begin, std::size_t end,
                       double& maxSquared, double& maxSpeedSquared, double& sumSquared) {
    double* __restrict const velocity = a.velocity;
    double* __restrict const position = a.position;
    double* __restrict const force = a.force;
    const double* __restrict const inverseMass = a.inverseMass;
    const double* __restrict const reference = a.reference;
    const double gx = gravity.x();
    const double gy = gravity.y();
    const double gz = gravity.z();
    double largest = 0.0;
    double fastest = 0.0;
    double sum = 0.0;
#pragma omp simd reduction(max : largest, fastest) reduction(+ : sum)
    for (std::size_t i = begin; i < end; ++i) {
        const double scale = halfTimeStep * inverseMass[i];
        const double vx = velocity[3 * i] + scale * force[3 * i];
        const double vy = velocity[3 * i + 1] + scale * force[3 * i + 1];
        const double vz = velocity[3 * i + 2] + scale * force[3 * i + 2];
        velocity[3 * i] = vx;
        velocity[3 * i + 1] = vy;
        velocity[3 * i + 2] = vz;
        if constexpr (!MeasureDisplacement) {
            const double speedSquared = vx * vx + vy * vy + vz * vz;
            fastest = std::max(fastest, speedSquared);
            sum += speedSquared;
        }
        const double x = position[3 * i] + timeStep * vx;
        const double y = position[3 * i + 1] + timeStep * vy;
        const double z = position[3 * i + 2] + timeStep * vz;
        position[3 * i] = x;
        position[3 * i + 1] = y;
        position[3 * i + 2] = z;
        if constexpr (MeasureDisplacement) {
            const double dx = x - reference[3 * i];
            const double dy = y - reference[3 * i + 1];
            const double dz = z - reference[3 * i + 2];
            const double squared = dx * dx + dy * dy + dz * dz;
            largest = std::max(largest, squared);
            sum += squared;
        }
        if constexpr (StartForces) {
            force[3 * i] = mass[i] * gx;
            force[3 * i + 1] = mass[i] * gy;
            force[3 * i + 2] = mass[i] * gz;
        }
    }
    maxSquared = std::max(maxSquared, largest);
    maxSpeedSquared = std::max(maxSpeedSquared, fastest);
    sumSquared += sum;
}

/// kickVectors twice: this step's second half kick, then the next step's first (the same
/// operations, so the same bits as two passes).
[[gnu::always_inline]] inline void kickVectorsTwice(double* __restrict vector, const double* __restrict rate,
                                                    const double* __restrict inverseInertia,
                                                    double halfTimeStep, std::size_t begin, std::size_t end) {
#pragma omp simd
    for (std::size_t i = begin; i < end; ++i) {
        const double scale = halfTimeStep * inverseInertia[i];
        for (std::size_t d = 0; d < 3; ++d) {
            const double once = vector[3 * i + d] + scale * rate[3 * i + d];
            vector[3 * i + d] = once + scale * rate[3 * i + d];
        }
    }
}

/// The velocities' two half kicks and the drift (as kickVectorsTwice and kickAndDriftVelocities
/// without a reference), then the next step's forces set to m g; returns the drift's largest
/// squared speed and the sum of the squared speeds.
[[gnu::always_inline]] inline void
kickTwiceAndDriftVelocities(const FlatArrays& a, const double* __restrict mass, const Vec3& gravity,
                            double halfTimeStep, double timeStep, std::size_t begin, std::size_t end,
                            double& maxSpeedSquared, double& sumSquared) {
    double* __restrict const velocity = a.velocity;
    double* __restrict const position = a.position;
    double* __restrict const force = a.force;
    const double* __restrict const inverseMass = a.inverseMass;
    const double gx = gravity.x();
    const double gy = gravity.y();
    const double gz = gravity.z();
    double fastest = 0.0;
    double sum = 0.0;
#pragma omp simd reduction(max : fastest) reduction(+ : sum)
    for (std::size_t i = begin; i < end; ++i) {
        const double scale = halfTimeStep * inverseMass[i];
        const double vx = (velocity[3 * i] + scale * force[3 * i]) + scale * force[3 * i];
        const double vy = (velocity[3 * i + 1] + scale * force[3 * i + 1]) + scale * force[3 * i + 1];
        const double vz = (velocity[3 * i + 2] + scale * force[3 * i + 2]) + scale * force[3 * i + 2];
        velocity[3 * i] = vx;
        velocity[3 * i + 1] = vy;
        velocity[3 * i + 2] = vz;
        const double speedSquared = vx * vx + vy * vy + vz * vz;
        fastest = std::max(fastest, speedSquared);
        sum += speedSquared;
        position[3 * i] += timeStep * vx;
        position[3 * i + 1] += timeStep * vy;
        position[3 * i + 2] += timeStep * vz;
        force[3 * i] = mass[i] * gx;
        force[3 * i + 1] = mass[i] * gy;
        force[3 * i + 2] = mass[i] * gz;
    }
    maxSpeedSquared = std::max(maxSpeedSquared, fastest);
    sumSquared += sum;
}

JANSSEN_VECTOR_CLONES void kickTwiceAndDriftRange(const FlatArrays& a, const double* mass,
                                                  const Vec3& gravity, double halfTimeStep, double timeStep,
                                                  bool rotation, std::size_t begin, std::size_t end,
                                                  double& maxSpeedSquared, double& sumSquared) {
    kickTwiceAndDriftVelocities(a, mass, gravity, halfTimeStep, timeStep, begin, end, maxSpeedSquared,
                                sumSquared);
    if (rotation) {
        kickVectorsTwice(a.angularVelocity, a.torque, a.inverseInertia, halfTimeStep, begin, end);
    }
}

JANSSEN_VECTOR_CLONES void kickRange(const FlatArrays& a, double halfTimeStep, bool rotation,
                                     std::size_t begin, std::size_t end) {
    kickVectors(a.velocity, a.force, a.inverseMass, halfTimeStep, begin, end);
    if (rotation) {
        kickVectors(a.angularVelocity, a.torque, a.inverseInertia, halfTimeStep, begin, end);
    }
}

/// kickAndDriftVelocities for the particles [begin, end) (a measured displacement if `a` has a
/// reference; the forces started if `mass` is given), then the rotational half kick.
JANSSEN_VECTOR_CLONES void kickAndDriftRange(const FlatArrays& a, const double* mass, const Vec3& gravity,
                                             double halfTimeStep, double timeStep, bool rotation,
                                             std::size_t begin, std::size_t end, double& maxSquared,
                                             double& maxSpeedSquared, double& sumSquared) {
    const bool measure = a.reference != nullptr;
    if (measure && mass != nullptr) {
        kickAndDriftVelocities<true, true>(a, mass, gravity, halfTimeStep, timeStep, begin, end, maxSquared,
                                           maxSpeedSquared, sumSquared);
    } else if (measure) {
        kickAndDriftVelocities<true, false>(a, mass, gravity, halfTimeStep, timeStep, begin, end, maxSquared,
                                            maxSpeedSquared, sumSquared);
    } else if (mass != nullptr) {
        kickAndDriftVelocities<false, true>(a, mass, gravity, halfTimeStep, timeStep, begin, end, maxSquared,
                                            maxSpeedSquared, sumSquared);
    } else {
        kickAndDriftVelocities<false, false>(a, mass, gravity, halfTimeStep, timeStep, begin, end, maxSquared,
                                             maxSpeedSquared, sumSquared);
    }
    if (rotation) {
        kickVectors(a.angularVelocity, a.torque, a.inverseInertia, halfTimeStep, begin, end);
    }
}

/// The torques of the particles [begin, end) set to zero.
void zeroTorques(ParticleHandler& particles, std::size_t begin, std::size_t end) {
    Vec3* const torque = particles.torque.segment(begin, end);
    std::fill(torque + begin, torque + end, Vec3::Zero());
}

} // namespace

DisplacementCheck kickAndStartNextStepParticleRange(ParticleHandler& particles, double halfTimeStep,
                                                    double timeStep, bool rotation, const Vec3& gravity,
                                                    std::size_t begin, std::size_t end) {
    DisplacementCheck moved;
    double sumSquared = 0.0;
    if (begin < end) {
        kickTwiceAndDriftRange(FlatArrays(particles, begin, end), particles.mass.segment(begin, end), gravity,
                               halfTimeStep, timeStep, rotation, begin, end, moved.maxSpeedSquared,
                               sumSquared);
        zeroTorques(particles, begin, end);
    }
    moved.nonFinite = !(sumSquared < 1e300);
    return moved;
}

void kickParticleRange(ParticleHandler& particles, double halfTimeStep, bool rotation, std::size_t begin,
                       std::size_t end) {
    if (begin >= end) {
        return;
    }
    kickRange(FlatArrays(particles, begin, end), halfTimeStep, rotation, begin, end);
}

DisplacementCheck kickAndDriftParticleRange(ParticleHandler& particles, double halfTimeStep, double timeStep,
                                            bool rotation, std::size_t begin, std::size_t end,
                                            const GappedArray<Vec3>* reference) {
    DisplacementCheck moved;
    double sumSquared = 0.0;
    if (begin < end) {
        kickAndDriftRange(FlatArrays(particles, begin, end, reference), nullptr, Vec3::Zero(), halfTimeStep,
                          timeStep, rotation, begin, end, moved.maxSquared, moved.maxSpeedSquared,
                          sumSquared);
    }
    moved.nonFinite = !(sumSquared < 1e300);
    return moved;
}

DisplacementCheck kickDriftAndStartForcesParticleRange(ParticleHandler& particles, double halfTimeStep,
                                                       double timeStep, bool rotation, const Vec3& gravity,
                                                       std::size_t begin, std::size_t end,
                                                       const GappedArray<Vec3>* reference) {
    DisplacementCheck moved;
    double sumSquared = 0.0;
    if (begin < end) {
        kickAndDriftRange(FlatArrays(particles, begin, end, reference), particles.mass.segment(begin, end),
                          gravity, halfTimeStep, timeStep, rotation, begin, end, moved.maxSquared,
                          moved.maxSpeedSquared, sumSquared);
        zeroTorques(particles, begin, end);
    }
    moved.nonFinite = !(sumSquared < 1e300);
    moved.forcesStarted = true;
    return moved;
}

} // namespace janssen
