#include "IO/CsvTimeSeries.h"

#include "IO/AtomicFile.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <stdexcept>
#include <string>

namespace janssen {

namespace {

/// The shortest text that reads back to the same double ("nan" and "inf" as pandas reads them).
std::string shortest(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

/// The rows of an earlier run's CSV up to `lastStep`, if it has the same header.
std::vector<std::string> rowsToKeep(const std::filesystem::path& path, const std::string& header,
                                    std::uint64_t lastStep) {
    std::vector<std::string> rows;
    std::ifstream file(path);
    std::string line;
    if (!std::getline(file, line) || line != header) {
        return rows;
    }
    while (std::getline(file, line)) {
        const auto first = line.find(',');
        const auto second = line.find(',', first + 1);
        if (first == std::string::npos) {
            break;
        }
        const std::string stepText = line.substr(first + 1, second - first - 1);
        std::uint64_t step = 0;
        const auto parsed = std::from_chars(stepText.data(), stepText.data() + stepText.size(), step);
        if (parsed.ec != std::errc() || step > lastStep) {
            break;
        }
        rows.push_back(line);
    }
    return rows;
}

constexpr auto publishEvery = std::chrono::seconds(2);

} // namespace

CsvTimeSeries::CsvTimeSeries(std::filesystem::path path, std::vector<CsvColumn> columns,
                             std::uint64_t stepsPerRow, std::optional<std::uint64_t> resumeAfterStep)
    : path_(std::move(path)), columns_(std::move(columns)), stepsPerRow_(stepsPerRow),
      lastPublished_(std::chrono::steady_clock::now()), sums_(columns_.size(), 0.0),
      counts_(columns_.size(), 0) {
    if (stepsPerRow_ == 0) {
        throw std::invalid_argument("CSV time series: a row needs at least one step");
    }
    // Spread columns are read in the middle of each of csvSpreadSamplesPerRow equal parts of a row:
    // step round((j + 1/2) n / m) of the n steps for part j of m, so that the samples are centred.
    const std::uint64_t samples = std::min<std::uint64_t>(csvSpreadSamplesPerRow, stepsPerRow_);
    for (std::uint64_t j = 0; j < samples; ++j) {
        spreadSampleSteps_.push_back(((2 * j + 1) * stepsPerRow_ + samples) / (2 * samples));
    }
    for (const auto& column : columns_) {
        anyColumnMayReadParticlesEveryStep_ =
            anyColumnMayReadParticlesEveryStep_ || column.sampling == Sampling::EveryStep;
    }
    partPath_ = path_;
    partPath_ += ".part";
    const std::vector<std::string> keptRows =
        resumeAfterStep ? rowsToKeep(path_, header(), *resumeAfterStep) : std::vector<std::string>{};
    part_.open(partPath_, std::ios::trunc);
    part_ << header() << '\n';
    for (const auto& row : keptRows) {
        part_ << row << '\n';
    }
    rowCount_ = keptRows.size();
    if (!part_) {
        throw std::runtime_error("cannot write CSV file '" + partPath_.string() + "'");
    }
}

CsvTimeSeries::~CsvTimeSeries() {
    if (!finished_) {
        try {
            publish();
        } catch (...) {
            // A destructor must not throw; the .part file still holds every row.
        }
    }
}

std::string CsvTimeSeries::header() const {
    std::string text = "time,step";
    for (const auto& column : columns_) {
        text += "," + column.name;
    }
    return text;
}

bool CsvTimeSeries::isSpreadSample(std::uint64_t stepInRow) const {
    for (const std::uint64_t sampleStep : spreadSampleSteps_) {
        if (sampleStep == stepInRow) {
            return true;
        }
    }
    return false;
}

std::uint64_t CsvTimeSeries::stepsReadingOnlyWalls(std::uint64_t step) const {
    if (anyColumnMayReadParticlesEveryStep_) {
        return 0;
    }
    // Up to the next Spread sample or row end, whichever comes first (a row ends with its last step).
    const std::uint64_t position = stepInRow(step) % stepsPerRow_; // 0 at a row's end
    std::uint64_t next = stepsPerRow_;
    for (const std::uint64_t sampleStep : spreadSampleSteps_) {
        if (sampleStep > position) {
            next = std::min(next, sampleStep);
        }
    }
    return next - position - 1;
}

void CsvTimeSeries::record(double time, std::uint64_t step) {
    const bool spreadSample = isSpreadSample(stepInRow(step));
    for (std::size_t c = 0; c < columns_.size(); ++c) {
        if (columns_[c].sampling != Sampling::Spread || spreadSample) {
            sums_[c] += columns_[c].value();
            ++counts_[c];
        }
    }
    timeSum_ += time;
    lastStep_ = step;
    ++stepsInRow_;
    if (step % stepsPerRow_ == 0) {
        writeRow();
        if (!publishedOnce_ || std::chrono::steady_clock::now() - lastPublished_ > publishEvery) {
            publish();
        }
    }
}

void CsvTimeSeries::writeRow() {
    part_ << shortest(timeSum_ / static_cast<double>(stepsInRow_)) << ',' << lastStep_;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
        // A short last row may hold no spread sample: then the value at its end stands for it.
        const double mean = counts_[c] > 0 ? sums_[c] / static_cast<double>(counts_[c]) : columns_[c].value();
        part_ << ',' << shortest(mean);
        sums_[c] = 0.0;
        counts_[c] = 0;
    }
    part_ << '\n';
    timeSum_ = 0.0;
    stepsInRow_ = 0;
    ++rowCount_;
}

void CsvTimeSeries::publish() {
    part_.flush();
    if (!part_) {
        throw std::runtime_error("writing CSV file '" + partPath_.string() + "' failed");
    }
    const std::filesystem::path temporary = temporaryPathFor(path_);
    std::filesystem::copy_file(partPath_, temporary, std::filesystem::copy_options::overwrite_existing);
    replaceFile(temporary, path_);
    lastPublished_ = std::chrono::steady_clock::now();
    publishedOnce_ = true;
}

void CsvTimeSeries::finish() {
    if (finished_) {
        return;
    }
    if (stepsInRow_ > 0) {
        writeRow();
    }
    part_.close();
    if (!part_) {
        throw std::runtime_error("writing CSV file '" + partPath_.string() + "' failed");
    }
    finished_ = true;
    replaceFile(partPath_, path_);
}

} // namespace janssen
