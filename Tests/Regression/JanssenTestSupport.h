#pragma once
/// \file JanssenTestSupport.h
/// Runs a Janssen driver in-process through its command line (the path a user takes), in a
/// temporary output folder, and reads back its CSV.

#include "IO/InputError.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace janssen::testing {

/// A fast scene with the paper's box and grains: soft contacts (tc = 1e-3 s, dt = tc/50), no
/// VTK, a CSV row every 5 ms, no progress line.
inline std::vector<std::string> fastSettings(int particles) {
    return {"particles.count=" + std::to_string(particles),
            "species.contact_time=1e-3",
            "output.csv_interval=0.005",
            "output.vtk_interval=0",
            "output.progress=false",
            "random.seed=7"};
}

/// Runs `driver` with --output `directory` and one --set per entry; returns its exit code.
template <class Driver>
int runDriver(Driver& driver, const std::filesystem::path& directory,
              const std::vector<std::string>& settings) {
    std::vector<std::string> arguments{"test-driver", "--output", directory.string()};
    for (const auto& setting : settings) {
        arguments.push_back("--set");
        arguments.push_back(setting);
    }
    std::vector<char*> argv;
    for (auto& argument : arguments) {
        argv.push_back(argument.data());
    }
    return driver.solve(static_cast<int>(argv.size()), argv.data());
}

/// A CSV file as columns of numbers, by header name.
inline std::map<std::string, std::vector<double>> readCsv(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::map<std::string, std::vector<double>> columns;
    std::vector<std::string> names;
    std::string line;
    if (!std::getline(in, line)) {
        ADD_FAILURE() << "cannot read " << path;
        return columns;
    }
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');) {
        names.push_back(name);
    }
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::size_t k = 0;
        for (std::string cell; std::getline(row, cell, ',') && k < names.size(); ++k) {
            columns[names[k]].push_back(std::stod(cell));
        }
    }
    return columns;
}

/// A fresh temporary folder for one test, private to this process (CTest runs the test cases of
/// one executable as parallel processes, which must not share folders).
inline std::filesystem::path freshDirectory(const std::string& name) {
    const auto path =
        std::filesystem::temp_directory_path() / ("janssen-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path;
}

} // namespace janssen::testing
