#pragma once
/// \file CoarseGraining.h
/// Turns the particles and contacts of one moment into continuum fields on a grid (Weinhart,
/// Thornton, Luding & Bokhove, Granular Matter 14, 289 (2012)); see Documentation/CoarseGraining.md.
///
///     CoarseGraining cg(CGGrid(CGCoordinates::Z, box, {1, 1, 200}), GaussianFunction(2.5e-3));
///     CGFieldGrid profile = cg.evaluate(simulation);   // e.g. in a driver's writeOutput()
///     double sigmaZZ = profile[k].stress()(2, 2);
///
/// CG runs only when evaluate is called; nothing in the time loop knows about it. Each particle
/// visits only the grid points within the kernel's cutoff of its centre, and each contact only those
/// within the cutoff of its branch vector, so an evaluation costs O(particles + contacts) times the
/// number of points in a kernel's reach.

#include "CG/CGFieldGrid.h"
#include "CG/CGFunctions.h"
#include "CG/CGGrid.h"
#include "Interactions/InteractionHandler.h"
#include "Particles/ParticleHandler.h"
#include "Species/SpeciesHandler.h"
#include "Walls/WallHandler.h"

namespace janssen {

class DPMBase;

/// Evaluates the CG fields of a particle state on a grid with one kernel (see the file comment).
class CoarseGraining {
public:
    /// A coarse-graining on `grid` with the kernel `function`.
    CoarseGraining(CGGrid grid, CGFunction function)
        : grid_(std::move(grid)), function_(std::move(function)) {}

    /// The grid the fields are evaluated on.
    const CGGrid& grid() const { return grid_; }
    /// The kernel.
    const CGFunction& function() const { return function_; }

    /// All fields of the given state: the particle sums (density, volume fraction, momentum,
    /// momentum flux) and the contact sums (contact stress, wall interaction force density), with
    /// the contact forces the last force evaluation applied (InteractionHandler::forEachContact).
    CGFieldGrid evaluate(double time, const ParticleHandler& particles, const WallHandler& walls,
                         const SpeciesHandler& species, const InteractionHandler& interactions) const;
    /// The same for a simulation's current state.
    CGFieldGrid evaluate(const DPMBase& simulation) const;
    /// Only the particle sums; contact stress and interaction force density stay zero.
    CGFieldGrid evaluateParticles(double time, const ParticleHandler& particles) const;

private:
    CGGrid grid_;
    CGFunction function_;
};

} // namespace janssen
