#pragma once
/// \file CGFields.h
/// The coarse-grained fields at one point. Only sums that are linear in the particle data are
/// stored, so that fields add and average over time like plain numbers; velocity and kinetic stress
/// are derived from them on request.
///
/// Sign convention (everywhere in JanssenDPM's CG): COMPRESSION IS POSITIVE. A bed resting on its
/// base has sigma_zz > 0, and the momentum balance reads
///     d(rho V)/dt + div(rho V V) = -div(sigma) + rho g + t,
/// with sigma = kinetic stress + contact stress and t the force density the walls exert on the
/// grains. The divergence acts on the second index: the contact stress is sigma_ab = f_a r_b.

#include "Math/Vec3.h"

#include <Eigen/Core>

namespace janssen {

/// A 3x3 tensor: stresses and momentum flux.
using Matrix3 = Eigen::Matrix3d;

/// The CG fields at one point: sums linear in the particle and contact data (compression positive).
struct CGFields {
    /// rho = sum_i m_i phi(r - r_i) [kg/m^3]
    double density = 0.0;
    /// nu = sum_i V_i phi(r - r_i), V_i the particle's volume: the packing (solid volume) fraction.
    double volumeFraction = 0.0;
    /// rho V = sum_i m_i v_i phi(r - r_i) [kg/(m^2 s)]
    Vec3 momentum = Vec3::Zero();
    /// sum_i m_i v_i (x) v_i phi(r - r_i) [Pa]; the kinetic stress is this minus rho V (x) V.
    Matrix3 momentumFlux = Matrix3::Zero();
    /// sigma^c = sum_contacts f (x) b int_0^1 phi(r - r_i + s b) ds [Pa], f the force on particle i
    /// and b the branch vector: r_i - r_j for a pair; for a wall contact r_i - c, with c the contact
    /// point on the wall's surface (the foot of the perpendicular from r_i).
    Matrix3 contactStress = Matrix3::Zero();
    /// t = sum_wall contacts f phi(r - c) [N/m^3]: the force per volume the walls exert on the grains,
    /// concentrated on the walls' surfaces.
    Vec3 interactionForceDensity = Vec3::Zero();

    /// V = momentum / density; zero where there is no mass.
    Vec3 velocity() const { return density > 0.0 ? Vec3(momentum / density) : Vec3::Zero(); }
    /// sigma^k = sum_i m_i v'_i (x) v'_i phi with v'_i = v_i - V(r), computed exactly as
    /// momentumFlux - rho V (x) V (the cross terms sum to zero by the definition of V).
    Matrix3 kineticStress() const {
        return density > 0.0 ? Matrix3(momentumFlux - momentum * momentum.transpose() / density)
                             : Matrix3::Zero();
    }
    /// The total stress sigma = sigma^k + sigma^c (compression positive).
    Matrix3 stress() const { return kineticStress() + contactStress; }

    /// this += weight * other: for time averages and integrals.
    void addScaled(const CGFields& other, double weight) {
        density += weight * other.density;
        volumeFraction += weight * other.volumeFraction;
        momentum += weight * other.momentum;
        momentumFlux += weight * other.momentumFlux;
        contactStress += weight * other.contactStress;
        interactionForceDensity += weight * other.interactionForceDensity;
    }
    /// Multiplies every field by `factor`.
    void scale(double factor) {
        CGFields scaled;
        scaled.addScaled(*this, factor);
        *this = scaled;
    }
};

} // namespace janssen
