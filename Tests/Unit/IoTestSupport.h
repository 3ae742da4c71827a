#pragma once
/// \file IoTestSupport.h
/// What the configuration and output tests share: a temporary directory that cleans up after
/// itself, a tiny scene that runs in milliseconds, and a way to run a simulation as a program.

#include "DPMBase.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

namespace janssen::testing {

/// A fresh directory under the system's temporary directory, removed with everything in it.
class TemporaryDirectory {
public:
    TemporaryDirectory() {
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        const std::string name = std::string("janssen-") + (test ? test->test_suite_name() : "test") + "-" +
                                 (test ? test->name() : "x") + "-" + std::to_string(::getpid());
        path_ = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TemporaryDirectory() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TemporaryDirectory(const TemporaryDirectory&) = delete;
    TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::string operator/(const std::string& file) const { return (path_ / file).string(); }

    /// Writes a file into the directory and returns its path.
    std::string write(const std::string& file, const std::string& content) const {
        std::ofstream(path_ / file) << content;
        return (path_ / file).string();
    }

private:
    std::filesystem::path path_;
};

inline std::string readText(const std::filesystem::path& path) {
    std::ifstream file(path);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

inline std::vector<std::string> readLines(const std::filesystem::path& path) {
    std::ifstream file(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(file, line);) {
        lines.push_back(line);
    }
    return lines;
}

/// Two spheres above a floor, with keys of its own: [scene] drop_height and restitution. With
/// tc = 1 ms and the default step fraction, dt = 20 us: a 10 ms run is 500 steps.
class TinyScene : public DPMBase {
public:
    void declareConfig(ConfigSchema& schema) override {
        DPMBase::declareConfig(schema);
        schema.setDefault("output.name", std::string("tiny"));
        schema.setDefault("time.max", 0.01);
        schema.setDefault("output.progress", false);
        schema.addDouble("scene.drop_height", 0.01, "m", "height of the lower sphere's centre",
                         Range::positive());
        schema.addDouble("scene.restitution", 0.5, "", "normal restitution", Range::leftOpen(0.0, 1.0));
    }

    void setupInitialConditions() override {
        LinearViscoelasticFrictionLaw::Parameters law;
        law.contactTime = 1e-3;
        law.restitution = config().get<double>("scene.restitution");
        const SpeciesIndex grain = species().add({"grain", 2500.0, LinearViscoelasticFrictionLaw(law)});
        walls().emplace<InfiniteWall>("floor", grain, Vec3(0, 0, -1), Vec3(0, 0, 0));
        const double height = config().get<double>("scene.drop_height");
        particles().add(Vec3(0, 0, height), 1e-3, grain, 2500.0);
        particles().add(Vec3(0, 0, height + 2.5e-3), 1e-3, grain, 2500.0);
        setDomain({Vec3(-0.005, -0.005, 0.0), Vec3(0.005, 0.005, 0.02)});
    }
};

/// Runs `simulation.solve(argc, argv)` with these arguments (the program name is added) and
/// returns its exit code; what it printed on stderr goes to `errors`.
inline int runAsProgram(DPMBase& simulation, std::initializer_list<std::string> arguments,
                        std::string* errors = nullptr) {
    std::vector<std::string> words{"test-driver"};
    words.insert(words.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (auto& word : words) {
        argv.push_back(word.data());
    }
    argv.push_back(nullptr);
    ::testing::internal::CaptureStderr();
    const int status = simulation.solve(static_cast<int>(words.size()), argv.data());
    const std::string printed = ::testing::internal::GetCapturedStderr();
    if (errors) {
        *errors = printed;
    }
    return status;
}

} // namespace janssen::testing
