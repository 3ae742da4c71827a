#pragma once
/// \file RunOutput.h
/// The files and terminal output of a run started with solve(argc, argv), driven by the time loop
/// (RunObserver): the CSV time series, the VTK frames and their .pvd, restart files (every
/// output.restart_interval steps, at the end, and when SIGINT/SIGTERM stops the run) and the
/// progress line. Documentation/Output.md describes every file.

#include "IO/CsvTimeSeries.h"
#include "IO/ProgressReporter.h"
#include "IO/RunObserver.h"
#include "IO/StandardConfig.h"
#include "IO/StopSignal.h"
#include "IO/VtkWriter.h"
#include "Interactions/InteractionHandler.h"

#include <filesystem>
#include <optional>
#include <string>

namespace janssen {

/// The output of a run started with solve(argc, argv): CSV, VTK, restart files and the progress line.
class RunOutput : public RunObserver {
public:
    /// `resolvedConfig` is stored in every restart file; `resumed` is true for a restarted run,
    /// whose CSV and .pvd continue those of the run it restarts.
    RunOutput(OutputSettings settings, std::string resolvedConfig, bool resumed);

    void started(const DPMBase& simulation) override;
    void stepped(const DPMBase& simulation) override;
    std::uint64_t stepsNeedingOnlyWalls(const DPMBase& simulation) const override;
    void steppedBetweenSteps(const DPMBase& simulation) override;
    bool stopRequested() const override { return StopSignalHandler::received() != 0; }
    void finished(const DPMBase& simulation) override;

    /// The signal that stopped the run, or 0.
    int stopSignal() const { return StopSignalHandler::received(); }
    /// `<output>/<name>.restart`
    static std::filesystem::path restartPath(const DPMBase& simulation);

private:
    void addStandardColumns(const DPMBase& simulation, CsvColumns& columns);
    const ContactStatistics& statistics(const DPMBase& simulation);
    void writeVtkFrame(const DPMBase& simulation);
    void writeRestart(const DPMBase& simulation);

    OutputSettings settings_;
    std::string resolvedConfig_;
    bool resumed_;
    std::optional<StopSignalHandler> signalHandler_;
    std::optional<CsvTimeSeries> csv_;
    std::optional<VtkTimeSeries> vtk_;
    std::optional<ProgressReporter> progress_;
    std::uint64_t vtkEvery_ = 0;
    std::uint64_t lastVtkStep_ = 0;
    std::uint64_t lastRestartStep_ = 0;
    bool restartWritten_ = false;

    // The contact statistics of one step, shared by the CSV columns that read them.
    ContactStatistics statistics_;
    std::optional<std::uint64_t> statisticsStep_;
};

} // namespace janssen
