#include "Species/SpeciesHandler.h"

#include <stdexcept>
#include <string>

namespace janssen {

LinearViscoelasticFrictionLaw SpeciesHandler::mixedLaw(const LinearViscoelasticFrictionLaw& a,
                                                       const LinearViscoelasticFrictionLaw& b) {
    const auto& pa = a.parameters();
    const auto& pb = b.parameters();
    LinearViscoelasticFrictionLaw::Parameters mixed = pa;
    mixed.contactTime = 0.5 * (pa.contactTime + pb.contactTime);
    mixed.restitution = 0.5 * (pa.restitution + pb.restitution);
    mixed.slidingFriction = 0.5 * (pa.slidingFriction + pb.slidingFriction);
    mixed.tangentialStiffnessRatio = 0.5 * (pa.tangentialStiffnessRatio + pb.tangentialStiffnessRatio);
    mixed.tangentialDampingRatio = 0.5 * (pa.tangentialDampingRatio + pb.tangentialDampingRatio);
    if (pa.stiffnessMode == StiffnessMode::ConstantStiffness) {
        const double mb =
            pb.stiffnessMode == StiffnessMode::ConstantStiffness ? pb.referenceMass : pa.referenceMass;
        mixed.referenceMass = 0.5 * (pa.referenceMass + mb);
    }
    return LinearViscoelasticFrictionLaw(mixed);
}

SpeciesIndex SpeciesHandler::add(const LinearViscoelasticFrictionSpecies& species) {
    if (!(species.density >= 0.0)) {
        throw std::invalid_argument("species '" + species.name + "': density must be in [0, inf) kg/m^3");
    }
    const std::size_t n = count_ + 1;
    std::vector<LinearViscoelasticFrictionLaw> laws(n * n);
    for (std::size_t a = 0; a < count_; ++a) {
        for (std::size_t b = 0; b < count_; ++b) {
            laws[a * n + b] = pairLaws_[a * count_ + b];
        }
    }
    species_.push_back(species);
    for (std::size_t a = 0; a < count_; ++a) {
        const auto law = mixedLaw(species_[a].selfContact, species.selfContact);
        laws[a * n + count_] = law;
        laws[count_ * n + a] = law;
    }
    laws[count_ * n + count_] = species.selfContact;
    pairLaws_ = std::move(laws);
    count_ = n;
    return static_cast<SpeciesIndex>(n - 1);
}

void SpeciesHandler::setPairLaw(SpeciesIndex a, SpeciesIndex b, const LinearViscoelasticFrictionLaw& law) {
    if (a >= count_ || b >= count_) {
        throw std::out_of_range("setPairLaw: species index " + std::to_string(a >= count_ ? a : b) +
                                " does not exist (have " + std::to_string(count_) + ")");
    }
    pairLaws_[a * count_ + b] = law;
    pairLaws_[b * count_ + a] = law;
}

bool SpeciesHandler::anyFriction() const {
    for (const auto& law : pairLaws_) {
        if (law.hasFriction()) {
            return true;
        }
    }
    return false;
}

} // namespace janssen
