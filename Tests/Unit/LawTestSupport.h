#pragma once
/// \file LawTestSupport.h
/// A contact law from the three numbers the tests set: contact time, restitution, friction.

#include "Species/LinearViscoelasticFrictionLaw.h"

namespace janssen {

/// The linear spring-dashpot law with contact time `contactTime` [s], restitution `restitution`
/// and Coulomb friction `friction` (the other parameters at their defaults).
inline LinearViscoelasticFrictionLaw makeLaw(double contactTime, double restitution, double friction) {
    LinearViscoelasticFrictionLaw::Parameters parameters;
    parameters.contactTime = contactTime;
    parameters.restitution = restitution;
    parameters.slidingFriction = friction;
    return LinearViscoelasticFrictionLaw(parameters);
}

} // namespace janssen
