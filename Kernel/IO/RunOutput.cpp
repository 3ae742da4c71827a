#include "IO/RunOutput.h"

#include "DPMBase.h"
#include "IO/RestartFile.h"

#include <cmath>
#include <iostream>

namespace janssen {

namespace {

/// Steps per interval: at least one.
std::uint64_t stepsPer(double interval, double timeStep) {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / timeStep)));
}

/// A wall name as a CSV column prefix: characters that a column name cannot have become '_'.
std::string columnPrefix(std::string name) {
    for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-') {
            c = '_';
        }
    }
    return name.empty() ? "wall" : name;
}

} // namespace

RunOutput::RunOutput(OutputSettings settings, std::string resolvedConfig, bool resumed)
    : settings_(settings), resolvedConfig_(std::move(resolvedConfig)), resumed_(resumed) {}

std::filesystem::path RunOutput::restartPath(const DPMBase& simulation) {
    return std::filesystem::path(simulation.outputDirectory()) / (simulation.name() + ".restart");
}

const ContactStatistics& RunOutput::statistics(const DPMBase& simulation) {
    if (statisticsStep_ != simulation.step()) {
        statistics_ = simulation.contactStatistics();
        statisticsStep_ = simulation.step();
    }
    return statistics_;
}

void RunOutput::addStandardColumns(const DPMBase& simulation, CsvColumns& columns) {
    const DPMBase* sim = &simulation;
    columns.addColumn(
        "kinetic_energy", "J", [sim] { return sim->particles().kineticEnergy(); }, Sampling::Spread);
    columns.addColumn(
        "elastic_energy", "J", [this, sim] { return statistics(*sim).elasticEnergy; }, Sampling::Spread);
    columns.addColumn(
        "particle_contacts", "",
        [this, sim] { return static_cast<double>(statistics(*sim).particleContacts); }, Sampling::Spread);
    columns.addColumn(
        "wall_contacts", "", [this, sim] { return static_cast<double>(statistics(*sim).wallContacts); },
        Sampling::Spread);
    columns.addColumn(
        "max_relative_overlap", "", [this, sim] { return statistics(*sim).maxRelativeOverlap; },
        Sampling::Spread);
    for (std::size_t w = 0; w < simulation.walls().size(); ++w) {
        const std::string prefix = columnPrefix(simulation.walls()[w].name());
        for (int axis = 0; axis < 3; ++axis) {
            const std::string name = prefix + "_f" + "xyz"[axis];
            columns.addColumn(
                name, "N", [sim, w, axis] { return sim->walls()[w].force()[axis]; },
                Sampling::EveryStepWalls);
        }
    }
}

void RunOutput::started(const DPMBase& simulation) {
    signalHandler_.emplace();
    const std::filesystem::path directory = simulation.outputDirectory();
    lastVtkStep_ = lastRestartStep_ = simulation.step();
    if (settings_.csvInterval > 0.0) {
        CsvColumns columns;
        addStandardColumns(simulation, columns);
        for (const auto& column : simulation.csv().columns()) {
            columns.add(column);
        }
        csv_.emplace(directory / (simulation.name() + ".csv"), columns.columns(),
                     stepsPer(settings_.csvInterval, simulation.timeStepSize()),
                     resumed_ ? std::optional(simulation.step()) : std::nullopt);
    }
    if (settings_.vtkInterval > 0.0) {
        vtkEvery_ = stepsPer(settings_.vtkInterval, simulation.timeStepSize());
        vtk_.emplace(directory, simulation.name(), settings_.vtkCompress,
                     resumed_ ? std::optional(simulation.time()) : std::nullopt);
        if (!resumed_) { // a restarted run's first frame is the last one of the run it continues
            writeVtkFrame(simulation);
        }
    }
    if (settings_.progress) {
        progress_.emplace(std::cerr, ProgressReporter::stderrIsTerminal(), simulation.time(),
                          simulation.timeMax(), simulation.step());
    }
}

void RunOutput::stepped(const DPMBase& simulation) {
    const std::uint64_t step = simulation.step();
    if (csv_) {
        csv_->record(simulation.time(), step);
    }
    if (vtk_ && step % vtkEvery_ == 0) {
        writeVtkFrame(simulation);
    }
    if (settings_.restartInterval > 0 && step % settings_.restartInterval == 0) {
        writeRestart(simulation);
    }
    if (progress_) {
        progress_->update(simulation.time(), step, simulation.particles().size());
    }
}

std::uint64_t RunOutput::stepsNeedingOnlyWalls(const DPMBase& simulation) const {
    std::uint64_t steps = std::min(simulation.stepsBeforeMultipleOf(vtk_ ? vtkEvery_ : 0),
                                   simulation.stepsBeforeMultipleOf(settings_.restartInterval));
    if (csv_) {
        steps = std::min(steps, csv_->stepsReadingOnlyWalls(simulation.step()));
    }
    return steps;
}

void RunOutput::steppedBetweenSteps(const DPMBase& simulation) {
    if (csv_) {
        csv_->record(simulation.time(), simulation.step());
    }
}

void RunOutput::finished(const DPMBase& simulation) {
    if (progress_) {
        progress_->finish(simulation.time(), simulation.step(), simulation.particles().size());
    }
    if (csv_) {
        csv_->finish();
    }
    if (vtk_ && lastVtkStep_ != simulation.step()) {
        writeVtkFrame(simulation);
    }
    if (!restartWritten_ || lastRestartStep_ != simulation.step()) {
        writeRestart(simulation);
    }
}

void RunOutput::writeVtkFrame(const DPMBase& simulation) {
    const AxisAlignedBox clipBox = simulation.domain().value_or(paddedBoundingBox(simulation.particles()));
    vtk_->writeFrame(simulation.time(), simulation.particles(), simulation.walls(), clipBox);
    lastVtkStep_ = simulation.step();
}

void RunOutput::writeRestart(const DPMBase& simulation) {
    writeRestartFile(restartPath(simulation).string(), simulation, resolvedConfig_);
    lastRestartStep_ = simulation.step();
    restartWritten_ = true;
}

} // namespace janssen
