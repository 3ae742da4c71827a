#include "Species/LinearViscoelasticFrictionLaw.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace janssen {

namespace {
void require(bool condition, const char* name, double value, const char* range) {
    if (!condition) {
        std::ostringstream message;
        message << "contact law parameter '" << name << "' = " << value << " is outside its allowed range "
                << range;
        throw std::invalid_argument(message.str());
    }
}
} // namespace

double LinearViscoelasticFrictionLaw::stiffnessPerMassFor(double contactTime, double restitution) {
    const double logE = std::log(restitution);
    return (std::numbers::pi * std::numbers::pi + logE * logE) / (contactTime * contactTime);
}

double LinearViscoelasticFrictionLaw::paperEquation5StiffnessPerMass(double contactTime, double restitution) {
    const double logE = std::log(restitution);
    return (std::numbers::pi * std::numbers::pi - logE * logE) / (contactTime * contactTime);
}

double LinearViscoelasticFrictionLaw::dampingPerMassFor(double contactTime, double restitution) {
    return -2.0 * std::log(restitution) / contactTime;
}

LinearViscoelasticFrictionLaw::LinearViscoelasticFrictionLaw(const Parameters& p) : parameters_(p) {
    require(std::isfinite(p.contactTime) && p.contactTime > 0.0, "contact_time", p.contactTime, "(0, inf) s");
    require(std::isfinite(p.restitution) && p.restitution > 0.0 && p.restitution <= 1.0, "restitution",
            p.restitution, "(0, 1]");
    require(std::isfinite(p.slidingFriction) && p.slidingFriction >= 0.0, "sliding_friction",
            p.slidingFriction, "[0, inf)");
    require(std::isfinite(p.tangentialStiffnessRatio) && p.tangentialStiffnessRatio >= 0.0,
            "tangential_stiffness_ratio", p.tangentialStiffnessRatio, "[0, inf)");
    require(std::isfinite(p.tangentialDampingRatio) && p.tangentialDampingRatio >= 0.0,
            "tangential_damping_ratio", p.tangentialDampingRatio, "[0, inf)");
    usesReducedMass_ = p.stiffnessMode == StiffnessMode::ConstantContactTime;
    if (!usesReducedMass_) {
        require(std::isfinite(p.referenceMass) && p.referenceMass > 0.0, "reference_mass", p.referenceMass,
                "(0, inf) kg");
    }
    if (p.slidingFriction > 0.0) {
        require(p.tangentialStiffnessRatio > 0.0, "tangential_stiffness_ratio", p.tangentialStiffnessRatio,
                "(0, inf) when sliding_friction > 0");
    }
    stiffnessPerMass_ = stiffnessPerMassFor(p.contactTime, p.restitution);
    dampingPerMass_ = dampingPerMassFor(p.contactTime, p.restitution);
}

double LinearViscoelasticFrictionLaw::contactTime(double reducedMass) const {
    const double k = normalStiffness(reducedMass);
    const double gamma = normalDamping(reducedMass);
    const double omegaSquared = k / reducedMass - std::pow(gamma / (2.0 * reducedMass), 2);
    if (omegaSquared <= 0.0) {
        return std::numeric_limits<double>::infinity();
    }
    return std::numbers::pi / std::sqrt(omegaSquared);
}

double LinearViscoelasticFrictionLaw::restitution(double reducedMass) const {
    const double tc = contactTime(reducedMass);
    if (!std::isfinite(tc)) {
        return 0.0;
    }
    return std::exp(-normalDamping(reducedMass) * tc / (2.0 * reducedMass));
}

} // namespace janssen
