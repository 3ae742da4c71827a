#pragma once
/// \file CommandLine.h
/// The command line every driver understands (parsed with Boost.Program_options):
///
///     DRIVER [--config FILE] [--set section.key=value ...] [--output DIR] [--restart FILE] [--help]
///
/// and how it turns into a resolved config: the defaults, then the config stored in the restart
/// file (if any), then the config file, then every --set in order, later ones winning.

#include "IO/Config.h"
#include "IO/RestartFile.h"

#include <optional>
#include <string>
#include <vector>

namespace janssen {

/// The parsed command line (see the file comment).
struct CommandLineOptions {
    /// --config FILE: an INI or JSON config file.
    std::optional<std::string> configFile;
    std::vector<std::string> assignments; ///< the --set arguments, in order
    /// --output DIR: where the run's files go.
    std::optional<std::string> outputDirectory;
    /// --restart FILE: continue from this restart file.
    std::optional<std::string> restartFile;
    /// --help: print the usage and every config key, then exit.
    bool help = false;
};

/// Throws InputError with a one-line message for an unknown option, a missing argument, a repeated
/// single-valued option or a stray positional argument. argv[0] is the program name.
CommandLineOptions parseCommandLine(int argc, const char* const* argv);

/// The usage line, every option, and every config key with its type, default, unit, allowed values
/// and description, grouped by section.
std::string helpText(const std::string& programName, const ConfigSchema& schema);

/// What a run was asked to do.
struct RunRequest {
    /// The parsed command line.
    CommandLineOptions options;
    /// The resolved config: defaults, restart file's config, config file, then --set values.
    Config config;
    std::optional<RestartData> restart; ///< read from --restart FILE
};

/// Parses the command line, reads the restart and config files and resolves the config. Every
/// problem (in the command line, the files, the --set values) is collected into one InputError.
/// With --help, only the options are parsed and the config stays at its defaults.
RunRequest resolveRunRequest(const ConfigSchema& schema, int argc, const char* const* argv);

} // namespace janssen
