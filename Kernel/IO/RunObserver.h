#pragma once
/// \file RunObserver.h
/// What the time loop tells the output layer. DPMBase::solve(argc, argv) passes one (RunOutput,
/// which writes the CSV, VTK and restart files and the progress line); the plain solve() none.

namespace janssen {

class DPMBase;

/// The hooks through which the time loop drives the output layer (see the file comment).
class RunObserver {
public:
    virtual ~RunObserver() = default;

    /// After initialisation (or a restart) and the first writeOutput, before the first step.
    virtual void started(const DPMBase& simulation) = 0;
    /// After every step.
    virtual void stepped(const DPMBase& simulation) = 0;
    /// Asked after every step: true ends the run after this step, as if it had reached its end.
    virtual bool stopRequested() const = 0;
    /// After the last step of a run that ended or was stopped (not after a numerical blow-up).
    virtual void finished(const DPMBase& simulation) = 0;
};

} // namespace janssen
