#pragma once
/// \file CsvTimeSeries.h
/// Writes a CSV time series of interval averages: one header line (time,step,`<columns>`), then one
/// row per sample interval of `stepsPerRow` steps. Intervals end at the steps that are multiples
/// of stepsPerRow, so a restarted run continues the same grid.
///
/// In each row, time is the mean time of the interval's steps (its middle, to within half a step),
/// step is its last step, and every column is the mean of its values over the interval: at every
/// step, or at csvSpreadSamplesPerRow evenly spaced steps for Sampling::Spread columns.
///
/// Rows are appended to `<path>.part` as they are made. After the first row, then at most every 2 s
/// of wall-clock time, the complete rows are copied to `<path>` through a temporary file and a
/// rename, so `<path>` always holds complete rows; finish() then renames `<path>.part` itself to `<path>`.

#include "IO/CsvColumns.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

namespace janssen {

/// Writes the CSV time series of interval averages (see the file comment).
class CsvTimeSeries {
public:
    /// Writes the header to `<path>.part`. For a restarted run, `resumeAfterStep` keeps the rows of
    /// an existing `<path>` up to that step, if its header is the same. Throws std::runtime_error if
    /// the file cannot be written, std::invalid_argument for stepsPerRow = 0.
    CsvTimeSeries(std::filesystem::path path, std::vector<CsvColumn> columns, std::uint64_t stepsPerRow,
                  std::optional<std::uint64_t> resumeAfterStep = std::nullopt);
    /// If finish() was not called (the run blew up), publishes the complete rows.
    ~CsvTimeSeries();
    CsvTimeSeries(const CsvTimeSeries&) = delete;
    CsvTimeSeries& operator=(const CsvTimeSeries&) = delete;

    /// Call after every step, with the time and step number after it.
    void record(double time, std::uint64_t step);
    /// How many of the steps after `step` read only EveryStepWalls columns and end no row: record()
    /// may be called for them between the steps of a quiet stretch. Zero if any column is read
    /// every step without saying that it reads no particle (Sampling::EveryStep).
    std::uint64_t stepsReadingOnlyWalls(std::uint64_t step) const;
    /// Writes the unfinished last row (if any step is in it), then moves `<path>.part` to `<path>`.
    void finish();
    /// Copies the complete rows written so far to `<path>` (through a temporary file and a rename).
    void publish();

    /// The number of rows written so far.
    std::size_t rowCount() const { return rowCount_; }
    /// The final file's path (the rows go to `<path>.part` first).
    const std::filesystem::path& path() const { return path_; }
    /// The header line: time,step and the column names.
    std::string header() const;

private:
    /// The step's position in its row, 1..stepsPerRow.
    std::uint64_t stepInRow(std::uint64_t step) const { return (step + stepsPerRow_ - 1) % stepsPerRow_ + 1; }
    bool isSpreadSample(std::uint64_t stepInRow) const;
    void writeRow();

    std::filesystem::path path_;
    std::filesystem::path partPath_;
    std::vector<CsvColumn> columns_;
    std::uint64_t stepsPerRow_;
    std::vector<std::uint64_t> spreadSampleSteps_;    ///< positions 1..stepsPerRow within a row
    bool anyColumnMayReadParticlesEveryStep_ = false; ///< some column is Sampling::EveryStep
    std::ofstream part_;
    bool finished_ = false;
    bool publishedOnce_ = false;
    std::size_t rowCount_ = 0;
    std::chrono::steady_clock::time_point lastPublished_;

    // The row being accumulated.
    std::uint64_t stepsInRow_ = 0;
    double timeSum_ = 0.0;
    std::uint64_t lastStep_ = 0;
    std::vector<double> sums_;
    std::vector<std::uint64_t> counts_;
};

} // namespace janssen
