// Regression: the small moving-wall case of data/moving-wall-small.ini, run now, against the CSV
// the project's own code stored in data/moving-wall-small.csv (Tools/regenerate-reference-data.sh).
//
// Tolerances. The run is deterministic: with the same compiler and floating-point flags it
// reproduces the stored numbers to the last bit, so every column is compared to 1e-9 relative
// (plus 1e-12 absolute for values that pass through zero); any difference means the physics or the
// numerics changed. A build whose floating-point evaluation differs (JANSSEN_NATIVE: -march=native
// lets the compiler fuse multiply-adds) follows another, equally valid trajectory of this chaotic
// system, so there only what does not depend on the trajectory is compared exactly (the row times,
// steps and phases) and the base load by its stroke average, within 0.05 M g: four standard
// deviations of that average between fill seeds (0.012 over seeds 1-6, measured on 2026-12-13).

#include "JanssenTestSupport.h"
#include "MovingWallJanssen.h"

#include <cmath>
#include <numeric>

using namespace janssen;
using namespace janssen::testing;

namespace {
const std::filesystem::path dataDirectory = JANSSEN_REGRESSION_DATA;

double strokeMean(const std::map<std::string, std::vector<double>>& csv, const std::string& column) {
    const auto& phase = csv.at("phase");
    const auto& values = csv.at(column);
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < values.size(); ++k) {
        if (phase[k] == 1.0) {
            sum += values[k];
            ++count;
        }
    }
    return count > 0 ? sum / static_cast<double>(count) : std::nan("");
}
} // namespace

TEST(JanssenRegression, SmallMovingWallRunReproducesTheStoredReference) {
    MovingWallJanssen run;
    const auto directory = freshDirectory("regression");
    std::vector<std::string> arguments{"MovingWall", "--config",
                                       (dataDirectory / "moving-wall-small.ini").string(), "--output",
                                       directory.string()};
    std::vector<char*> argv;
    for (auto& argument : arguments) {
        argv.push_back(argument.data());
    }
    ASSERT_EQ(run.solve(static_cast<int>(argv.size()), argv.data()), 0);

    const auto reference = readCsv(dataDirectory / "moving-wall-small.csv");
    const auto current = readCsv(directory / "moving-wall-small.csv");
    ASSERT_EQ(current.size(), reference.size()) << "the CSV columns changed";
    ASSERT_EQ(current.at("time").size(), reference.at("time").size()) << "the number of rows changed";

#ifdef JANSSEN_NATIVE_BUILD
    const std::vector<std::string> exactColumns{"time", "step", "phase"};
#else
    std::vector<std::string> exactColumns;
    for (const auto& [name, values] : reference) {
        exactColumns.push_back(name);
    }
#endif
    for (const auto& name : exactColumns) {
        const auto& expected = reference.at(name);
        const auto& actual = current.at(name);
        for (std::size_t k = 0; k < expected.size(); ++k) {
            EXPECT_NEAR(actual[k], expected[k], 1e-9 * std::abs(expected[k]) + 1e-12)
                << "column " << name << ", row " << k;
        }
    }
    EXPECT_NEAR(strokeMean(current, "F_base_over_weight"), strokeMean(reference, "F_base_over_weight"), 0.05);
}
