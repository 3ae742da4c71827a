#pragma once
/// \file LinearViscoelasticFrictionLaw.h
/// The linear spring-dashpot contact law with Coulomb sliding friction (paper Eqs. 3-7), for one
/// pair of species. Stiffness and damping are set from a contact time tc and restitution e.
///
/// The normal overlap delta of a pair with effective mass m obeys m delta'' + gamma delta' + k delta = 0.
/// Its solution is a damped half-oscillation that ends (delta = 0 again) after tc = pi / omega with
/// omega^2 = k/m - (gamma / 2m)^2, and leaves with the speed ratio e = exp(-gamma tc / 2m). Solving
/// for k and gamma gives
///     k     = m [ (pi/tc)^2 + (ln e / tc)^2 ],      gamma = -2 m ln e / tc.
/// The paper's Eq. 5 prints a minus sign inside the bracket; that value of k gives a longer contact
/// than requested (tests in Tests/Unit/CollisionTest.cpp measure both), so the plus sign is used.

#include <string>

namespace janssen {

/// How a pair's stiffness and damping follow from (tc, e).
enum class StiffnessMode {
    /// k and gamma scale with each pair's reduced mass m_ij = m_i m_j / (m_i + m_j) (m_ij = m_i for a
    /// wall contact), so every pair has exactly the requested tc and e. This is what the paper writes.
    ConstantContactTime,
    /// k and gamma are computed once from a reference mass (as MercuryDPM does with
    /// setCollisionTimeAndRestitutionCoefficient); pairs with other masses then have other contact
    /// times and restitutions: omega(m)^2 = k/m - (gamma/2m)^2, so without damping tc(m) =
    /// tc sqrt(m / m_ref), and heavier pairs are less damped (larger e).
    ConstantStiffness,
};

/// The linear spring-dashpot law with Coulomb friction between two species, with its stiffness and
/// damping precomputed per unit mass (see the file comment).
struct LinearViscoelasticFrictionLaw {
    /// Inputs, in SI units.
    struct Parameters {
        double contactTime = 1e-4;                   ///< tc [s], > 0
        double restitution = 0.8;                    ///< e, in (0, 1]
        double slidingFriction = 0.5;                ///< Coulomb coefficient mu, >= 0
        double tangentialStiffnessRatio = 2.0 / 7.0; ///< kt / kn (paper: 2/7)
        double tangentialDampingRatio = 1.0;         ///< gamma_t / gamma_n (paper: 1)
        /// How k and gamma follow from tc and e (see StiffnessMode).
        StiffnessMode stiffnessMode = StiffnessMode::ConstantContactTime;
        double referenceMass = 0.0; ///< [kg], > 0, used only in ConstantStiffness mode
    };

    /// The law with the default parameters.
    LinearViscoelasticFrictionLaw() : LinearViscoelasticFrictionLaw(Parameters{}) {}
    /// Validates the parameters; throws std::invalid_argument naming the parameter and its range.
    explicit LinearViscoelasticFrictionLaw(const Parameters& parameters);

    /// The parameters it was made from.
    const Parameters& parameters() const { return parameters_; }
    /// True if mu > 0, i.e. the contact has a tangential force.
    bool hasFriction() const { return parameters_.slidingFriction > 0.0; }

    /// The mass that multiplies stiffnessPerMass and dampingPerMass for a pair of effective mass m.
    double massScale(double reducedMass) const {
        return usesReducedMass_ ? reducedMass : parameters_.referenceMass;
    }
    /// k_n for a pair of effective mass m (paper Eq. 5, plus sign).
    double normalStiffness(double reducedMass) const { return massScale(reducedMass) * stiffnessPerMass_; }
    /// gamma_n for a pair of effective mass m (paper Eq. 6).
    double normalDamping(double reducedMass) const { return massScale(reducedMass) * dampingPerMass_; }
    /// k_t = (kt/kn) k_n.
    double tangentialStiffness(double reducedMass) const {
        return parameters_.tangentialStiffnessRatio * normalStiffness(reducedMass);
    }
    /// gamma_t = (gamma_t/gamma_n) gamma_n.
    double tangentialDamping(double reducedMass) const {
        return parameters_.tangentialDampingRatio * normalDamping(reducedMass);
    }

    /// The normal contact duration of an isolated collision of a pair of effective mass m; infinite
    /// when the pair is overdamped (which only ConstantStiffness mode with small masses can reach).
    double contactTime(double reducedMass) const;
    /// The normal restitution of such a collision.
    double restitution(double reducedMass) const;

    /// Hot-loop constants: k = massScale * stiffnessPerMass, gamma = massScale * dampingPerMass.
    double stiffnessPerMass() const { return stiffnessPerMass_; }
    /// See stiffnessPerMass().
    double dampingPerMass() const { return dampingPerMass_; }
    /// True in ConstantContactTime mode: massScale is the reduced mass, not the reference mass.
    bool usesReducedMass() const { return usesReducedMass_; }
    /// The mass scale of ConstantStiffness mode [kg] (unused in ConstantContactTime mode).
    double referenceMass() const { return parameters_.referenceMass; }
    /// The Coulomb coefficient mu.
    double slidingFriction() const { return parameters_.slidingFriction; }
    /// kt / kn.
    double tangentialStiffnessRatio() const { return parameters_.tangentialStiffnessRatio; }
    /// gamma_t / gamma_n.
    double tangentialDampingRatio() const { return parameters_.tangentialDampingRatio; }

    /// k per unit mass as the paper's Eq. 5 prints it, with the minus sign; kept only so that the
    /// tests can show what that reading does to the contact time.
    static double paperEquation5StiffnessPerMass(double contactTime, double restitution);
    /// k per unit mass from the damped-oscillator solution (plus sign): the one this code uses.
    static double stiffnessPerMassFor(double contactTime, double restitution);
    /// gamma per unit mass, paper Eq. 6.
    static double dampingPerMassFor(double contactTime, double restitution);

private:
    Parameters parameters_;
    double stiffnessPerMass_ = 0.0;
    double dampingPerMass_ = 0.0;
    bool usesReducedMass_ = true;
};

} // namespace janssen
