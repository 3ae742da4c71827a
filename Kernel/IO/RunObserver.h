#pragma once
/// \file RunObserver.h
/// What the time loop tells the output layer. DPMBase::solve(argc, argv) passes one (RunOutput,
/// which writes the CSV, VTK and restart files and the progress line); the plain solve() none.

#include <cstdint>

namespace janssen {

class DPMBase;

/// The hooks through which the time loop drives the output layer (see the file comment).
class RunObserver {
public:
    virtual ~RunObserver() = default;

    /// After initialisation (or a restart) and the first writeOutput, before the first step.
    virtual void started(const DPMBase& simulation) = 0;
    /// After every step, but those of a quiet stretch.
    virtual void stepped(const DPMBase& simulation) = 0;
    /// How many of the steps after the current one need only steppedBetweenSteps: the time loop
    /// may take them as one quiet stretch, in which the particles are half a step ahead between
    /// the steps. The default, 0: every step needs stepped().
    virtual std::uint64_t stepsNeedingOnlyWalls(const DPMBase& /*simulation*/) const { return 0; }
    /// After each step of a quiet stretch, between it and the next: reads the walls, the clock
    /// and the driver's scalars only (the stretch ends before a step that needs more).
    virtual void steppedBetweenSteps(const DPMBase& /*simulation*/) {}
    /// Asked after every step and every quiet stretch: true ends the run there, as if it had
    /// reached its end.
    virtual bool stopRequested() const = 0;
    /// After the last step of a run that ended or was stopped (not after a numerical blow-up).
    virtual void finished(const DPMBase& simulation) = 0;
};

} // namespace janssen
