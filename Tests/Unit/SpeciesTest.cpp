// Fact 1: the contact law's stiffness and damping follow the damped-oscillator formulas (paper
// Eqs. 5-7 with the sign of Eq. 5 corrected), and bad parameters are refused with their range.

#include "Species/SpeciesHandler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace janssen;

namespace {
LinearViscoelasticFrictionLaw makeLaw(double tc, double e, double mu = 0.5) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = tc;
    p.restitution = e;
    p.slidingFriction = mu;
    return LinearViscoelasticFrictionLaw(p);
}
} // namespace

TEST(Species, StiffnessAndDampingFromContactTimeAndRestitution) {
    const double tc = 1e-4, e = 0.8, m = 1.64e-4;
    const auto law = makeLaw(tc, e);
    const double logE = std::log(e);
    const double expectedK = m * (std::pow(std::numbers::pi / tc, 2) + std::pow(logE / tc, 2));
    const double expectedGamma = -2.0 * m * logE / tc;
    EXPECT_NEAR(law.normalStiffness(m), expectedK, 1e-12 * expectedK);
    EXPECT_NEAR(law.normalDamping(m), expectedGamma, 1e-12 * expectedGamma);
    EXPECT_NEAR(law.tangentialStiffness(m), 2.0 / 7.0 * expectedK, 1e-12 * expectedK);
    EXPECT_NEAR(law.tangentialDamping(m), expectedGamma, 1e-12 * expectedGamma);
    // The closed-form inverse gives back the requested contact time and restitution.
    EXPECT_NEAR(law.contactTime(m), tc, 1e-12 * tc);
    EXPECT_NEAR(law.restitution(m), e, 1e-12);
}

TEST(Species, ReducedMassOfAPair) {
    // Eq. 7: a pair of masses 1 and 3 behaves as one mass of 3/4.
    const auto law = makeLaw(1e-3, 0.5);
    const double mi = 1.0, mj = 3.0;
    const double reduced = mi * mj / (mi + mj);
    EXPECT_DOUBLE_EQ(reduced, 0.75);
    EXPECT_NEAR(law.normalStiffness(reduced) / law.normalStiffness(1.0), 0.75, 1e-15);
}

TEST(Species, PaperEquation5SignGivesTheWrongContactTime) {
    // With the minus sign printed in Eq. 5 the spring is softer and the contact lasts longer than
    // requested: tc' = pi tc / sqrt(pi^2 - 2 ln^2 e). At e = 0.8 that is 1.0051 tc.
    const double tc = 1e-4, e = 0.8;
    const double kPerMass = LinearViscoelasticFrictionLaw::paperEquation5StiffnessPerMass(tc, e);
    const double beta = -std::log(e) / tc;
    const double printedContactTime = std::numbers::pi / std::sqrt(kPerMass - beta * beta);
    EXPECT_NEAR(printedContactTime / tc,
                std::numbers::pi / std::sqrt(std::pow(std::numbers::pi, 2) - 2 * std::pow(std::log(e), 2)),
                1e-12);
    EXPECT_GT(printedContactTime / tc, 1.005);
    const double correctedKPerMass = LinearViscoelasticFrictionLaw::stiffnessPerMassFor(tc, e);
    EXPECT_NEAR(std::numbers::pi / std::sqrt(correctedKPerMass - beta * beta), tc, 1e-12 * tc);
}

TEST(Species, ConstantStiffnessModeUsesTheReferenceMass) {
    LinearViscoelasticFrictionLaw::Parameters p;
    p.contactTime = 1e-4;
    p.restitution = 0.8;
    p.stiffnessMode = StiffnessMode::ConstantStiffness;
    p.referenceMass = 2.0;
    const LinearViscoelasticFrictionLaw law(p);
    EXPECT_DOUBLE_EQ(law.normalStiffness(0.1), law.normalStiffness(5.0));
    // The reference pair gets exactly tc and e; others follow the damped oscillator with their mass.
    EXPECT_NEAR(law.contactTime(2.0), 1e-4, 1e-15);
    EXPECT_NEAR(law.restitution(2.0), 0.8, 1e-12);
    const double m = 8.0, k = law.normalStiffness(m), gamma = law.normalDamping(m);
    const double omega = std::sqrt(k / m - std::pow(gamma / (2 * m), 2));
    EXPECT_NEAR(law.contactTime(m), std::numbers::pi / omega, 1e-15);
    EXPECT_NEAR(law.restitution(m), std::exp(-gamma / (2 * m) * std::numbers::pi / omega), 1e-12);
    EXPECT_GT(law.restitution(m), 0.8); // heavier pairs are less damped
    // Without damping the contact time scales exactly as sqrt(m / m_ref).
    p.restitution = 1.0;
    const LinearViscoelasticFrictionLaw elastic(p);
    EXPECT_NEAR(elastic.contactTime(8.0), 2e-4, 1e-15);
    EXPECT_DOUBLE_EQ(elastic.restitution(8.0), 1.0);
}

TEST(Species, BadParametersAreRefusedWithTheirRange) {
    auto message = [](double tc, double e, double mu) {
        try {
            makeLaw(tc, e, mu);
        } catch (const std::invalid_argument& error) {
            return std::string(error.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(message(-1e-4, 0.8, 0.5).find("contact_time"), std::string::npos);
    EXPECT_NE(message(-1e-4, 0.8, 0.5).find("(0, inf)"), std::string::npos);
    EXPECT_NE(message(1e-4, 0.0, 0.5).find("restitution"), std::string::npos);
    EXPECT_NE(message(1e-4, 1.2, 0.5).find("(0, 1]"), std::string::npos);
    EXPECT_NE(message(1e-4, 0.8, -0.1).find("sliding_friction"), std::string::npos);
    EXPECT_NE(message(std::nan(""), 0.8, 0.5).find("contact_time"), std::string::npos);
    EXPECT_EQ(message(1e-4, 1.0, 0.0), "accepted");
}

TEST(Species, PairLawsAreSymmetricAndOverridable) {
    SpeciesHandler handler;
    const auto a = handler.add({"a", 2500.0, makeLaw(1e-4, 0.8, 0.5)});
    const auto b = handler.add({"b", 0.0, makeLaw(1e-4, 0.8, 0.3)});
    EXPECT_DOUBLE_EQ(handler.pairLaw(a, b).slidingFriction(), 0.4); // mixed: the mean
    handler.setPairLaw(b, a, makeLaw(1e-4, 0.8, 1.0));
    EXPECT_DOUBLE_EQ(handler.pairLaw(a, b).slidingFriction(), 1.0);
    EXPECT_DOUBLE_EQ(handler.pairLaw(b, a).slidingFriction(), 1.0);
    EXPECT_DOUBLE_EQ(handler.pairLaw(a, a).slidingFriction(), 0.5);
    EXPECT_TRUE(handler.anyFriction());
}
