#pragma once
/// \file TangentialSpring.h
/// The tangential part of the contact law (paper Eq. 4 with the Coulomb limit), shared by
/// particle-particle and particle-wall contacts.

#include "Math/Vec3.h"

#include <bit>
#include <cmath>
#include <cstdint>

namespace janssen {

/// True unless every bit of the spring is zero (a spring that is +0 in all three components).
inline bool springIsSet(const Vec3& spring) {
    return (std::bit_cast<std::uint64_t>(spring.x()) | std::bit_cast<std::uint64_t>(spring.y()) |
            std::bit_cast<std::uint64_t>(spring.z())) != 0;
}

/// Zeroes the spring of a contact that is open. Most open contacts were open in the last step too,
/// and their springs are zero already; those are only read, so their cache lines stay clean.
inline void forgetSpring(Vec3& spring) {
    if (springIsSet(spring)) {
        spring.setZero();
    }
}

/// Returns the tangential force f_t = -kt xi - gamma_t v_t, limited to |f_t| <= coulombLimit, and
/// advances the spring xi by one step.
///
/// - Before use, xi is turned into the current tangent plane (normal n): its normal component is
///   removed and its length restored, so a contact that rotates as a whole keeps its stored
///   elastic energy instead of losing the part that left the plane.
/// - The spring then stretches by this step's v_t dt, and the trial force is computed from the
///   stretched spring (as LAMMPS's gran/hooke/history does).
/// - If the trial force exceeds the Coulomb limit, the force is scaled back onto the limit and the
///   spring is reset to the length that gives exactly that force (the contact slides); otherwise
///   the trial force acts (the contact sticks).
/// Stretching before the force, not after it, matters for sliding: a spring reset at one step and
/// not stretched would give, at the next step, a trial force short of the limit by gamma_t times
/// the change of v_t whenever the slip slows down, so the contact would stick on every other step
/// below mu |f_n| (by 7 |ln e| dt/tc for a sphere sliding on a plane: 5 % at e = 0.7, dt = tc/50;
/// Tests/Unit/TangentialSpringTest.cpp measures it).
inline Vec3 tangentialForce(Vec3& spring, const Vec3& n, const Vec3& tangentialVelocity, double stiffness,
                            double damping, double coulombLimit, double timeStep) {
    const double lengthSquared = spring.squaredNorm();
    if (lengthSquared > 0.0) {
        spring -= spring.dot(n) * n;
        const double projectedSquared = spring.squaredNorm();
        if (projectedSquared > 0.0) {
            spring *= std::sqrt(lengthSquared / projectedSquared);
        }
    }
    spring += tangentialVelocity * timeStep;
    Vec3 force = -stiffness * spring - damping * tangentialVelocity;
    const double forceSquared = force.squaredNorm();
    if (forceSquared > coulombLimit * coulombLimit) {
        force *= coulombLimit / std::sqrt(forceSquared);
        spring = -(force + damping * tangentialVelocity) / stiffness;
    }
    return force;
}

} // namespace janssen
