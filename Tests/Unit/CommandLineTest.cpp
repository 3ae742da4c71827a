// The command line of every driver: its options, how they resolve into a config, the help text,
// and the exit codes of solve(argc, argv), run on a tiny scene; and the progress line of a run.

#include "IO/CommandLine.h"
#include "IO/ConfigFile.h"
#include "IO/InputError.h"
#include "IO/ProgressReporter.h"
#include "IO/RestartFile.h"
#include "IoTestSupport.h"

#include <gtest/gtest.h>

#include <csignal>
#include <sstream>

using namespace janssen;
using janssen::testing::readLines;
using janssen::testing::readText;
using janssen::testing::runAsProgram;
using janssen::testing::TemporaryDirectory;
using janssen::testing::TinyScene;

namespace {

RunRequest resolve(std::vector<std::string> words) {
    words.insert(words.begin(), "driver");
    std::vector<const char*> argv;
    for (const auto& word : words) {
        argv.push_back(word.c_str());
    }
    TinyScene scene;
    ConfigSchema schema;
    scene.declareConfig(schema);
    return resolveRunRequest(schema, static_cast<int>(argv.size()), argv.data());
}

std::vector<std::string> errorsOf(const std::vector<std::string>& words) {
    try {
        resolve(words);
    } catch (const InputError& error) {
        return error.messages();
    }
    return {};
}

std::size_t lineCount(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

} // namespace

TEST(CommandLine, ParsesEveryOption) {
    const char* argv[] = {
        "driver",   "--config", "a.ini",     "--set",    "time.max=2", "--set", "scene.restitution=0.3",
        "--output", "out",      "--restart", "r.restart"};
    const CommandLineOptions options = parseCommandLine(11, argv);
    EXPECT_EQ(options.configFile, "a.ini");
    EXPECT_EQ(options.assignments, (std::vector<std::string>{"time.max=2", "scene.restitution=0.3"}));
    EXPECT_EQ(options.outputDirectory, "out");
    EXPECT_EQ(options.restartFile, "r.restart");
    EXPECT_FALSE(options.help);
    const char* help[] = {"driver", "--help"};
    EXPECT_TRUE(parseCommandLine(2, help).help);
}

TEST(CommandLine, BadOptionsAreOneLineErrors) {
    for (const auto& words : std::vector<std::vector<std::string>>{
             {"--frobnicate"}, {"--config"}, {"--config", "a.ini", "--config", "b.ini"}, {"stray"}}) {
        const auto errors = errorsOf(words);
        ASSERT_EQ(errors.size(), 1u) << words.front();
        EXPECT_EQ(errors[0].rfind("command line: ", 0), 0u) << errors[0];
        EXPECT_EQ(errors[0].find('\n'), std::string::npos);
    }
    EXPECT_NE(errorsOf({"--frobnicate"})[0].find("frobnicate"), std::string::npos);
}

TEST(CommandLine, SetOverridesTheConfigFileAndLaterSetsWin) {
    const TemporaryDirectory directory;
    const std::string ini = directory.write("a.ini", "[scene]\nrestitution = 0.9\ndrop_height = 0.02\n");
    const RunRequest request = resolve(
        {"--config", ini, "--set", "scene.restitution=0.3", "--set", "time.max=0.5", "time.max=0.25"});
    EXPECT_EQ(request.config.get<double>("scene.restitution"), 0.3);
    EXPECT_EQ(request.config.get<double>("scene.drop_height"), 0.02);
    EXPECT_EQ(request.config.get<double>("time.max"), 0.25);
}

TEST(CommandLine, BadSetSyntaxIsAnError) {
    EXPECT_EQ(errorsOf({"--set", "time.max"}),
              std::vector<std::string>{"--set 'time.max' is not of the form section.key=value"});
    EXPECT_EQ(errorsOf({"--set", "max=3"}),
              std::vector<std::string>{"--set 'max=3' is not of the form section.key=value"});
    EXPECT_EQ(errorsOf({"--set", "=3"}),
              std::vector<std::string>{"--set '=3' is not of the form section.key=value"});
}

TEST(CommandLine, EveryProblemOfTheFilesAndSetsIsReportedAtOnce) {
    const TemporaryDirectory directory;
    const std::string missing = directory / "absent.ini";
    const auto errors = errorsOf({"--config", missing, "--set", "scene.restitution=1.5", "--set", "oops"});
    ASSERT_EQ(errors.size(), 3u);
    EXPECT_EQ(errors[0], "cannot read config file '" + missing + "': no such file");
    EXPECT_EQ(errors[1], "--set 'oops' is not of the form section.key=value");
    EXPECT_EQ(errors[2], "config key 'scene.restitution' = 1.5 is outside its allowed range (0, 1]");
}

TEST(CommandLine, AnUnreadableRestartFileIsAnErrorNamingIt) {
    const TemporaryDirectory directory;
    const std::string missing = directory / "absent.restart";
    auto errors = errorsOf({"--restart", missing});
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].find(missing), std::string::npos) << errors[0];
    const std::string garbage = directory.write("garbage.restart", "not a restart file");
    errors = errorsOf({"--restart", garbage});
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].find(garbage), std::string::npos) << errors[0];
}

TEST(CommandLine, HelpListsEveryOptionAndEveryKeyWithDefaultAndUnit) {
    TinyScene scene;
    ConfigSchema schema;
    scene.declareConfig(schema);
    const std::string help = helpText("tiny-driver", schema);
    for (const char* option : {"--config", "--set", "--output", "--restart", "--help"}) {
        EXPECT_NE(help.find(option), std::string::npos) << option;
    }
    for (const auto& key : schema.keys()) {
        EXPECT_NE(help.find("  " + key.name + " = "), std::string::npos) << key.name;
    }
    EXPECT_NE(help.find("time.max = 0.01 s  (double, [0, inf))"), std::string::npos) << help;
    EXPECT_NE(help.find("scene.drop_height = 0.01 m  (double, (0, inf))"), std::string::npos);
    EXPECT_NE(help.find("output.restart_interval = 0 steps"), std::string::npos);
}

TEST(SolveFromCommandLine, HelpExitsWithZeroAndRunsNothing) {
    const TemporaryDirectory directory;
    TinyScene scene;
    ::testing::internal::CaptureStdout();
    EXPECT_EQ(runAsProgram(scene, {"--help", "--output", directory / "out"}), 0);
    EXPECT_NE(::testing::internal::GetCapturedStdout().find("scene.restitution"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(directory / "out"));
    EXPECT_EQ(scene.step(), 0u);
}

TEST(SolveFromCommandLine, BadInputExitsWithTwoAndOneLinePerProblem) {
    const TemporaryDirectory directory;
    TinyScene scene;
    std::string errors;
    EXPECT_EQ(runAsProgram(scene,
                           {"--output", directory / "out", "--set", "scene.restitution=1.5", "--set",
                            "scene.drop_height=low"},
                           &errors),
              2);
    EXPECT_EQ(errors, "error: config key 'scene.restitution' = 1.5 is outside its allowed range (0, 1]\n"
                      "error: config key 'scene.drop_height' = 'low' is not a number\n");
    EXPECT_FALSE(scene.isInitialized()); // nothing ran
    EXPECT_FALSE(std::filesystem::exists(directory / "out"));

    TinyScene another;
    EXPECT_EQ(runAsProgram(another, {"--config", directory / "absent.json"}, &errors), 2);
    EXPECT_EQ(errors, "error: cannot read config file '" + (directory / "absent.json") + "': no such file\n");
    EXPECT_EQ(runAsProgram(another, {"--bogus"}, &errors), 2);
    EXPECT_EQ(lineCount(errors), 1u);
}

TEST(SolveFromCommandLine, AParameterTheKernelRefusesIsBadInputToo) {
    const TemporaryDirectory directory;
    TinyScene scene; // tc = 1 ms: a time step of 0.5 ms is above tc/5
    std::string errors;
    EXPECT_EQ(runAsProgram(scene, {"--output", directory / "out", "--set", "time.step=5e-4"}, &errors), 2);
    EXPECT_EQ(lineCount(errors), 1u);
    EXPECT_EQ(errors.rfind("error: time step dt = 0.0005 s", 0), 0u) << errors;
}

TEST(SolveFromCommandLine, ARunWritesItsResolvedConfigAndExitsWithZero) {
    const TemporaryDirectory directory;
    TinyScene scene;
    std::string errors;
    ASSERT_EQ(runAsProgram(scene, {"--output", directory / "out", "--set", "scene.restitution=0.3"}, &errors),
              0)
        << errors;
    EXPECT_EQ(errors, "");
    EXPECT_NEAR(scene.time(), 0.01, 1e-12);
    EXPECT_EQ(scene.config().get<double>("scene.restitution"), 0.3);
    // The resolved config holds every key and reads back to the config the run used.
    const std::string resolvedPath = directory / "out/tiny.resolved.ini";
    const Config readBack =
        Config::resolve(scene.config().schema(), readIniText(readText(resolvedPath), "the resolved config"));
    EXPECT_EQ(readBack, scene.config());
    EXPECT_TRUE(std::filesystem::exists(directory / "out/tiny.csv"));
    EXPECT_FALSE(std::filesystem::exists(directory / "out/tiny.csv.part"));
    EXPECT_TRUE(std::filesystem::exists(directory / "out/tiny.restart"));
    EXPECT_FALSE(std::filesystem::exists(directory / "out/tiny.pvd")); // VTK is off by default
}

namespace {
/// Sends itself SIGINT after 100 steps, as Ctrl-C would.
class InterruptedScene : public TinyScene {
    void actionsAfterTimeStep() override {
        if (step() == 100) {
            std::raise(SIGINT);
        }
    }
};
} // namespace

TEST(SolveFromCommandLine, SigintStopsTheRunCleanlyWithARestartFileThatContinuesIt) {
    const TemporaryDirectory directory;
    InterruptedScene interrupted;
    std::string errors;
    // CSV rows of 100 steps, so that the interruption falls on a row boundary.
    EXPECT_EQ(runAsProgram(interrupted, {"--output", directory / "a", "--set", "output.csv_interval=0.002"},
                           &errors),
              128 + SIGINT);
    EXPECT_EQ(interrupted.step(), 100u);
    EXPECT_NE(errors.find("stopped by SIGINT"), std::string::npos) << errors;
    const std::string restart = directory / "a/tiny.restart";
    ASSERT_TRUE(std::filesystem::exists(restart));
    EXPECT_TRUE(std::filesystem::exists(directory / "a/tiny.csv"));

    // Continuing from the restart file ends where an uninterrupted run ends.
    TinyScene continued;
    ASSERT_EQ(runAsProgram(continued, {"--output", directory / "a", "--restart", restart}, &errors), 0)
        << errors;
    TinyScene uninterrupted;
    ASSERT_EQ(runAsProgram(uninterrupted, {"--output", directory / "b", "--set", "output.csv_interval=0.002"},
                           &errors),
              0)
        << errors;
    EXPECT_EQ(continued.step(), uninterrupted.step());
    for (std::size_t i = 0; i < uninterrupted.particles().size(); ++i) {
        EXPECT_EQ(continued.particles().position[i], uninterrupted.particles().position[i]);
        EXPECT_EQ(continued.particles().velocity[i], uninterrupted.particles().velocity[i]);
    }
    // The CSV of the continued run keeps the rows before the restart and goes on from there.
    const auto continuedRows = readLines(directory / "a/tiny.csv");
    EXPECT_EQ(continuedRows.size(), 1u + 5u);
    EXPECT_EQ(continuedRows, readLines(directory / "b/tiny.csv"));
}

TEST(SolveFromCommandLine, ARestartTakesItsConfigFromTheFileAndSetOverridesIt) {
    const TemporaryDirectory directory;
    TinyScene first;
    std::string errors;
    ASSERT_EQ(runAsProgram(first, {"--output", directory.path().string(), "--set", "scene.restitution=0.3"},
                           &errors),
              0)
        << errors;
    TinyScene second;
    ASSERT_EQ(runAsProgram(second,
                           {"--output", directory.path().string(), "--restart", directory / "tiny.restart",
                            "--set", "time.max=0.02"},
                           &errors),
              0)
        << errors;
    EXPECT_EQ(second.config().get<double>("scene.restitution"), 0.3); // from the restart file
    EXPECT_EQ(second.config().get<double>("time.max"), 0.02);         // from --set
    EXPECT_NEAR(second.time(), 0.02, 1e-12);
    EXPECT_EQ(second.step(), 2 * first.step());
}

TEST(Progress, ALogGetsAPlainLineEveryTenPercent) {
    std::ostringstream log;
    ProgressReporter progress(log, false, 0.0, 1.0, 0);
    for (int step = 1; step <= 1000; ++step) {
        progress.update(1e-3 * step, static_cast<std::uint64_t>(step), 10);
    }
    progress.finish(1.0, 1000, 10);
    const std::string text = log.str();
    EXPECT_EQ(lineCount(text), 10u) << text;
    EXPECT_EQ(text.rfind("progress: t = 0.1 s of 1 s (10%), ", 0), 0u) << text;
    EXPECT_NE(text.find("progress: t = 1 s of 1 s (100%), "), std::string::npos) << text;
    EXPECT_NE(text.find(" particle-steps/s, "), std::string::npos);
    EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST(Progress, ATerminalGetsOneLineRedrawnInPlace) {
    std::ostringstream terminal;
    ProgressReporter progress(terminal, true, 0.0, 1.0, 0);
    progress.update(0.5, 1, 10); // too soon after the start to draw
    progress.finish(0.5, 1, 10);
    EXPECT_EQ(terminal.str(), "");
}
