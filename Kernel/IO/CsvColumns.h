#pragma once
/// \file CsvColumns.h
/// The quantities a driver adds to the CSV time series (`<output>/<name>.csv`), each a function
/// read during the run:
///
///     csv().addColumn("W", "m", [this] { return width(); }, Sampling::EveryStepWalls);
///     csv().addColumn("packing_fraction", "", [this] { return packing(); }, Sampling::Spread);
///
/// Every row of the CSV is an average over its sample interval. A column read every step costs one
/// call per step (use it for cheap values: wall forces, driver scalars); a Spread column is read at
/// a fixed number of evenly spaced steps per interval (use it for O(N) quantities). A column read
/// every step that needs no particle should say so (EveryStepWalls): the time loop may then take
/// the steps between two Spread samples as one quiet stretch (DPMBase::quietTimeSteps), reading it
/// between steps, where the particles are half a step ahead.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace janssen {

/// How often a CSV column is read within each row's interval.
enum class Sampling {
    EveryStep, ///< averaged over every step of the interval; may read anything
    Spread,    ///< averaged over csvSpreadSamplesPerRow evenly spaced steps of the interval
    /// Averaged over every step, like EveryStep, and reads no particle: only the walls, the clock
    /// and the driver's own scalars, so it may be read between the steps of a quiet stretch.
    EveryStepWalls,
};

/// How many evenly spaced steps of each CSV interval a Spread column is read at.
constexpr std::size_t csvSpreadSamplesPerRow = 10;

/// One column of the CSV time series: its header, unit, the function that reads it, and how often.
struct CsvColumn {
    std::string name; ///< the header; letters, digits and _ . - only, so pandas reads it as is
    std::string unit; ///< SI unit ("" for a pure number), documented in Output.md, not in the file
    /// Reads the column's current value.
    std::function<double()> value;
    /// How often it is read (see Sampling).
    Sampling sampling = Sampling::EveryStep;
};

/// The columns a driver adds to the CSV time series (DPMBase::csv()).
class CsvColumns {
public:
    /// Throws std::logic_error for a name already used or not made of [A-Za-z0-9_.-].
    void addColumn(std::string name, std::string unit, std::function<double()> value,
                   Sampling sampling = Sampling::EveryStep);
    /// Adds a column given as a whole; the same checks as addColumn.
    void add(CsvColumn column);

    /// The columns, in the order they were added (their order in the file).
    const std::vector<CsvColumn>& columns() const { return columns_; }
    /// The number of columns.
    std::size_t size() const { return columns_.size(); }
    /// True if no column was added.
    bool empty() const { return columns_.empty(); }

private:
    std::vector<CsvColumn> columns_;
};

} // namespace janssen
