/// \file SolveFromCommandLine.cpp
/// DPMBase::solve(argc, argv): a driver run as a program. Every failure becomes an exit code and
/// one line per problem on stderr; no exception leaves main().

#include "DPMBase.h"
#include "IO/AtomicFile.h"
#include "IO/CommandLine.h"
#include "IO/ConfigFile.h"
#include "IO/InputError.h"
#include "IO/RestartFile.h"
#include "IO/RunOutput.h"
#include "IO/StandardConfig.h"
#include "Interactions/NumericalInstability.h"

#include <csignal>
#include <filesystem>
#include <iostream>

namespace janssen {

namespace {

constexpr int exitRuntimeError = 1;
constexpr int exitBadInput = 2;
constexpr int exitBlowUp = 3;

std::string programName(int argc, char** argv) {
    return argc > 0 && argv[0] != nullptr ? std::filesystem::path(argv[0]).filename().string() : "driver";
}

void createOutputDirectory(const std::string& directory) {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory)) {
        throw InputError("cannot create output directory '" + directory + "'" +
                         (error ? ": " + error.message() : ""));
    }
}

/// A restarted run keeps the restart file's time step (bit-for-bit continuation) unless the command
/// line changed the keys that choose it.
bool timeStepUnchanged(const Config& config, const RestartData& restart) {
    Config stored = config;
    try {
        stored = Config::resolve(config.schema(), readIniText(restart.config, "restart file"));
    } catch (const InputError&) {
        return false;
    }
    return stored.get<double>("time.step") == config.get<double>("time.step") &&
           stored.get<double>("time.step_fraction") == config.get<double>("time.step_fraction");
}

} // namespace

int DPMBase::solve(int argc, char** argv) {
    try {
        ConfigSchema schema;
        declareConfig(schema);
        RunRequest request = resolveRunRequest(schema, argc, argv);
        if (request.options.help) {
            std::cout << helpText(programName(argc, argv), schema);
            return 0;
        }
        setConfig(request.config);
        applyStandardKeys(config(), *this);
        if (request.options.outputDirectory) {
            setOutputDirectory(*request.options.outputDirectory);
        }
        createOutputDirectory(outputDirectory());
        const std::string resolvedConfig = config().toIni();
        writeFileAtomically(std::filesystem::path(outputDirectory()) / (name() + ".resolved.ini"),
                            "; The complete config of this run of " + programName(argc, argv) +
                                ", defaults filled in; --config this file repeats it.\n" + resolvedConfig);

        initialize(); // runs setupInitialConditions, which builds species and walls from the config
        if (request.restart) {
            const double configuredTimeStep = timeStepSize();
            applyRestart(*request.restart, *this); // continues with the restart file's time step
            if (!timeStepUnchanged(config(), *request.restart)) {
                resumeWithoutForceEvaluation(configuredTimeStep);
            }
        }

        RunOutput output(OutputSettings::fromConfig(config()), resolvedConfig, request.restart.has_value());
        const int status = runTimeLoop(&output);
        if (status == 0 && output.stopSignal() != 0) {
            std::cerr << "stopped by " << (output.stopSignal() == SIGINT ? "SIGINT" : "SIGTERM")
                      << " at t = " << time() << " s (step " << step() << "); continue with --restart "
                      << RunOutput::restartPath(*this).string() << "\n";
            return 128 + output.stopSignal();
        }
        return status;
    } catch (const InputError& error) {
        for (const auto& message : error.messages()) {
            std::cerr << "error: " << message << "\n";
        }
        return exitBadInput;
    } catch (const RestartError& error) {
        std::cerr << "error: " << error.what() << "\n";
        return exitBadInput;
    } catch (const std::invalid_argument& error) {
        // The kernel refused a parameter (e.g. a time step above tc/5): bad input, too.
        std::cerr << "error: " << error.what() << "\n";
        return exitBadInput;
    } catch (const NumericalInstability& error) {
        std::cerr << "error: numerical blow-up: " << error.what() << "\n";
        return exitBlowUp;
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << "\n";
        return exitRuntimeError;
    } catch (...) {
        std::cerr << "error: unknown exception\n";
        return exitRuntimeError;
    }
}

} // namespace janssen
