// The CSV time series: one header line, one row per sample interval, and every value an average
// over its interval (a constant gives the constant, a linear ramp its mid-interval value).

#include "IO/CsvTimeSeries.h"
#include "IoTestSupport.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace janssen;
using janssen::testing::readLines;
using janssen::testing::runAsProgram;
using janssen::testing::TemporaryDirectory;
using janssen::testing::TinyScene;

namespace {

std::vector<double> fields(const std::string& row) {
    std::vector<double> values;
    std::istringstream stream(row);
    for (std::string field; std::getline(stream, field, ',');) {
        values.push_back(std::stod(field));
    }
    return values;
}

/// Drives a series with a fake clock: step k is at time k dt.
struct Clock {
    double time = 0.0;
    std::uint64_t step = 0;
    double dt = 1e-3;
    void advance(CsvTimeSeries& series, std::uint64_t steps) {
        for (std::uint64_t k = 0; k < steps; ++k) {
            ++step;
            time = static_cast<double>(step) * dt;
            series.record(time, step);
        }
    }
};

} // namespace

TEST(Csv, ColumnNamesMustBePlainAndUnique) {
    CsvColumns columns;
    columns.addColumn("W", "m", [] { return 1.0; });
    EXPECT_THROW(columns.addColumn("W", "m", [] { return 1.0; }), std::logic_error);
    EXPECT_THROW(columns.addColumn("a,b", "", [] { return 1.0; }), std::logic_error);
    EXPECT_THROW(columns.addColumn("", "", [] { return 1.0; }), std::logic_error);
    EXPECT_THROW(columns.addColumn("empty", "", {}), std::logic_error);
}

TEST(Csv, RowsAreIntervalAveragesOfConstantsAndRamps) {
    const TemporaryDirectory directory;
    Clock clock;
    int spreadReads = 0;
    CsvColumns columns;
    columns.addColumn("constant", "N", [] { return 42.0; });
    columns.addColumn("ramp", "m", [&] { return 3.0 + 2.0 * clock.time; });
    const auto countedRamp = [&] {
        ++spreadReads;
        return 3.0 + 2.0 * clock.time;
    };
    columns.addColumn("spread_ramp", "m", countedRamp, Sampling::Spread);
    const std::uint64_t stepsPerRow = 100;
    {
        CsvTimeSeries series(directory.path() / "run.csv", columns.columns(), stepsPerRow);
        clock.advance(series, 10 * stepsPerRow);
        EXPECT_EQ(spreadReads, 10 * static_cast<int>(csvSpreadSamplesPerRow));
        series.finish();
    }
    const auto lines = readLines(directory.path() / "run.csv");
    ASSERT_EQ(lines.size(), 1u + 10u);
    EXPECT_EQ(lines[0], "time,step,constant,ramp,spread_ramp");
    const double interval = static_cast<double>(stepsPerRow) * clock.dt;
    for (std::size_t row = 1; row < lines.size(); ++row) {
        const auto values = fields(lines[row]);
        ASSERT_EQ(values.size(), 5u);
        const double middle = (static_cast<double>(row) - 0.5) * interval;
        EXPECT_EQ(values[1], static_cast<double>(row * stepsPerRow)); // the interval's last step
        EXPECT_NEAR(values[0], middle, 0.5 * clock.dt + 1e-12);       // its middle, within half a step
        EXPECT_EQ(values[2], 42.0);
        EXPECT_NEAR(values[3], 3.0 + 2.0 * values[0], 1e-12); // the average of a ramp is its middle value
        EXPECT_NEAR(values[3], 3.0 + 2.0 * middle, clock.dt + 1e-12);
        EXPECT_NEAR(values[4], 3.0 + 2.0 * middle, clock.dt + 1e-12); // spread samples are centred too
    }
    EXPECT_FALSE(std::filesystem::exists(directory.path() / "run.csv.part"));
}

TEST(Csv, AnUnfinishedLastIntervalGivesAShortLastRow) {
    const TemporaryDirectory directory;
    Clock clock;
    CsvColumns columns;
    columns.addColumn("ramp", "", [&] { return clock.time; });
    CsvTimeSeries series(directory.path() / "run.csv", columns.columns(), 100);
    clock.advance(series, 250);
    series.finish();
    const auto lines = readLines(directory.path() / "run.csv");
    ASSERT_EQ(lines.size(), 1u + 3u);
    const auto last = fields(lines[3]);
    EXPECT_EQ(last[1], 250.0);
    EXPECT_NEAR(last[2], 0.2255, 1e-12); // mean of 0.201 .. 0.250
}

TEST(Csv, TheFinalNameOnlyEverHoldsCompleteRows) {
    const TemporaryDirectory directory;
    Clock clock;
    CsvColumns columns;
    columns.addColumn("one", "", [] { return 1.0; });
    CsvTimeSeries series(directory.path() / "run.csv", columns.columns(), 10);
    clock.advance(series, 35);
    // While the run goes on, rows go to run.csv.part; the first row, and then every 2 s of
    // wall-clock time, the complete rows are copied to run.csv, as publish() does.
    EXPECT_GE(readLines(directory.path() / "run.csv").size(), 1u + 1u);
    series.publish();
    EXPECT_EQ(readLines(directory.path() / "run.csv").size(), 1u + 3u);
    EXPECT_TRUE(std::filesystem::exists(directory.path() / "run.csv.part"));
    series.finish();
    EXPECT_EQ(readLines(directory.path() / "run.csv").size(), 1u + 4u);
    EXPECT_FALSE(std::filesystem::exists(directory.path() / "run.csv.part"));
}

namespace {
class SceneWithColumns : public TinyScene {
    void setupInitialConditions() override {
        TinyScene::setupInitialConditions();
        csv().addColumn("constant", "", [] { return 7.5; });
        csv().addColumn("ramp", "s", [this] { return time(); });
    }
};
} // namespace

TEST(Csv, QuietStretchesEndJustBeforeEachSpreadSampleAndRowEnd) {
    // stepsReadingOnlyWalls(s) = k promises that steps s+1 .. s+k read no Spread column and end no
    // row, so the time loop may take them as a quiet stretch; step s+k+1 must then be one that does
    // (the stretch is no shorter than it may be). Checked against the reads and rows of every step
    // of three rows, from any step of the first.
    const TemporaryDirectory directory;
    Clock clock;
    bool spreadRead = false;
    CsvColumns columns;
    columns.addColumn(
        "wall_force", "N", [] { return 1.0; }, Sampling::EveryStepWalls);
    columns.addColumn(
        "energy", "J",
        [&] {
            spreadRead = true;
            return 2.0;
        },
        Sampling::Spread);
    const std::uint64_t stepsPerRow = 37; // not a multiple of the samples per row
    CsvTimeSeries series(directory.path() / "run.csv", columns.columns(), stepsPerRow);
    std::vector<bool> needsMore{true}; // by step; step 0 is the start
    std::vector<std::uint64_t> promised;
    for (std::uint64_t k = 0; k < 3 * stepsPerRow; ++k) {
        promised.push_back(series.stepsReadingOnlyWalls(clock.step));
        const std::size_t rows = series.rowCount();
        spreadRead = false;
        clock.advance(series, 1);
        needsMore.push_back(spreadRead || series.rowCount() > rows);
    }
    for (std::uint64_t step = 0; step < stepsPerRow; ++step) {
        const std::uint64_t quiet = promised[step];
        for (std::uint64_t later = step + 1; later <= step + quiet; ++later) {
            EXPECT_FALSE(needsMore[later]) << "step " << later << " in the stretch after " << step;
        }
        EXPECT_TRUE(needsMore[step + quiet + 1]) << "the stretch after step " << step << " ends early";
    }
    // A column read every step that may read the particles allows no stretch at all.
    CsvColumns anyColumns = columns;
    anyColumns.addColumn("particle_height", "m", [] { return 3.0; });
    const CsvTimeSeries strict(directory.path() / "strict.csv", anyColumns.columns(), stepsPerRow);
    EXPECT_EQ(strict.stepsReadingOnlyWalls(0), 0u);
    EXPECT_EQ(strict.stepsReadingOnlyWalls(stepsPerRow), 0u);
}

TEST(Csv, ARunWritesTheStandardAndTheDriversColumns) {
    const TemporaryDirectory directory;
    SceneWithColumns scene; // dt = 20 us, 10 ms: 500 steps; rows of 2 ms = 100 steps
    std::string errors;
    ASSERT_EQ(runAsProgram(scene,
                           {"--output", directory.path().string(), "--set", "output.csv_interval=0.002"},
                           &errors),
              0)
        << errors;
    const auto lines = readLines(directory.path() / "tiny.csv");
    ASSERT_EQ(lines.size(), 1u + 5u);
    EXPECT_EQ(lines[0], "time,step,kinetic_energy,elastic_energy,particle_contacts,wall_contacts,"
                        "max_relative_overlap,floor_fx,floor_fy,floor_fz,constant,ramp");
    for (std::size_t row = 1; row < lines.size(); ++row) {
        const auto values = fields(lines[row]);
        ASSERT_EQ(values.size(), 12u);
        const double middle = (static_cast<double>(row) - 0.5) * 0.002;
        EXPECT_EQ(values[1], 100.0 * static_cast<double>(row));
        EXPECT_GT(values[2], 0.0); // falling spheres have kinetic energy
        EXPECT_EQ(values[10], 7.5);
        EXPECT_NEAR(values[11], values[0], 1e-15);
        EXPECT_NEAR(values[11], middle, 0.5 * scene.timeStepSize() + 1e-12);
    }
}
