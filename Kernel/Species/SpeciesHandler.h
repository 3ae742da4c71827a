#pragma once
/// \file SpeciesHandler.h
/// Holds the species and the contact law of every pair of species (a symmetric table), so that a
/// particle-wall pair can have its own friction mu_w while particle-particle pairs use mu.

#include "Species/LinearViscoelasticFrictionSpecies.h"

#include <cstdint>
#include <vector>

namespace janssen {

/// The index of a species in its SpeciesHandler.
using SpeciesIndex = std::uint32_t;

/// The species and the contact law of every pair of them (see the file comment).
class SpeciesHandler {
public:
    /// Adds a species; its pairs with every existing species get the mixed law (see mixedLaw) until
    /// setPairLaw overrides them. Returns its index.
    SpeciesIndex add(const LinearViscoelasticFrictionSpecies& species);

    /// Sets the law between species a and b (in either order).
    void setPairLaw(SpeciesIndex a, SpeciesIndex b, const LinearViscoelasticFrictionLaw& law);

    /// The law between species a and b (symmetric; unchecked indices).
    const LinearViscoelasticFrictionLaw& pairLaw(SpeciesIndex a, SpeciesIndex b) const {
        return pairLaws_[a * count_ + b];
    }
    /// The species with index `i` (unchecked).
    const LinearViscoelasticFrictionSpecies& operator[](SpeciesIndex i) const { return species_[i]; }
    /// The number of species.
    std::size_t size() const { return count_; }
    /// True if there is no species.
    bool empty() const { return count_ == 0; }

    /// True when some pair has sliding friction: otherwise the frictionless force kernel runs.
    bool anyFriction() const;

    /// The default law between two species: arithmetic means of tc, e, mu and the tangential ratios;
    /// the stiffness mode of the first, with the mean reference mass.
    static LinearViscoelasticFrictionLaw mixedLaw(const LinearViscoelasticFrictionLaw& a,
                                                  const LinearViscoelasticFrictionLaw& b);

private:
    std::vector<LinearViscoelasticFrictionSpecies> species_;
    std::vector<LinearViscoelasticFrictionLaw> pairLaws_; ///< count_ x count_, row-major, symmetric
    std::size_t count_ = 0;
};

} // namespace janssen
