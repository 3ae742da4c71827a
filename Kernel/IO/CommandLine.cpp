#include "IO/CommandLine.h"

#include "IO/ConfigFile.h"
#include "IO/InputError.h"

#include <boost/program_options.hpp>

#include <sstream>

namespace janssen {

namespace po = boost::program_options;

namespace {

po::options_description optionsDescription() {
    po::options_description options("Options");
    auto add = options.add_options();
    add("help,h", "print this help: the options and every config key with its default and unit");
    add("config", po::value<std::string>()->value_name("FILE"), "read config keys from FILE (.ini or .json)");
    add("set", po::value<std::vector<std::string>>()->value_name("KEY=VALUE")->composing()->multitoken(),
        "set a config key (section.key=value); may be repeated, later ones win");
    add("output", po::value<std::string>()->value_name("DIR"),
        "write every output file into DIR, created if needed (default: the current directory)");
    add("restart", po::value<std::string>()->value_name("FILE"),
        "continue the run stored in the restart FILE; its config is the base that --config and --set change");
    return options;
}

std::string describeDefault(const ConfigKey& key) {
    const std::string value = formatConfigValue(key.defaultValue);
    if (key.type == ConfigType::String) {
        return "'" + value + "'";
    }
    return key.unit.empty() ? value : value + " " + key.unit;
}

} // namespace

CommandLineOptions parseCommandLine(int argc, const char* const* argv) {
    po::variables_map values;
    try {
        // No positional arguments: an empty description makes a stray word an error.
        const po::positional_options_description noPositionalArguments;
        po::store(po::command_line_parser(argc, argv)
                      .options(optionsDescription())
                      .positional(noPositionalArguments)
                      .run(),
                  values);
        po::notify(values);
    } catch (const po::error& error) {
        throw InputError(std::string("command line: ") + error.what() + " (--help lists the options)");
    }
    CommandLineOptions options;
    options.help = values.count("help") > 0;
    if (values.count("config")) {
        options.configFile = values["config"].as<std::string>();
    }
    if (values.count("set")) {
        options.assignments = values["set"].as<std::vector<std::string>>();
    }
    if (values.count("output")) {
        options.outputDirectory = values["output"].as<std::string>();
    }
    if (values.count("restart")) {
        options.restartFile = values["restart"].as<std::string>();
    }
    return options;
}

std::string helpText(const std::string& programName, const ConfigSchema& schema) {
    std::ostringstream text;
    text
        << "Usage: " << programName
        << " [--config FILE] [--set section.key=value ...] [--output DIR] [--restart FILE] [--help]\n\n"
        << optionsDescription() << "\n"
        << "Config keys, as [section] key = value in an INI file, {\"section\": {\"key\": value}} in a JSON\n"
        << "file, or --set section.key=value. Each: default [unit] (type, allowed values), then what it "
           "is.\n";
    std::string section;
    for (const auto& key : schema.keys()) {
        if (key.section() != section) {
            section = key.section();
            text << "\n[" << section << "]\n";
        }
        text << "  " << key.name << " = " << describeDefault(key) << "  (" << typeName(key.type) << ", "
             << key.allowedText() << ")\n      " << key.description << "\n";
    }
    text << "\nExit codes: 0 success, 1 runtime error, 2 bad command line, config or restart file, 3 "
            "numerical\n"
         << "blow-up (state dumped), 128 + signal number after SIGINT or SIGTERM (restart file written).\n";
    return text.str();
}

RunRequest resolveRunRequest(const ConfigSchema& schema, int argc, const char* const* argv) {
    RunRequest request{parseCommandLine(argc, argv), Config(schema), std::nullopt};
    if (request.options.help) {
        return request;
    }
    std::vector<std::string> errors;
    std::vector<ConfigSetting> settings;
    const auto collect = [&](auto&& readSome) {
        try {
            const std::vector<ConfigSetting> more = readSome();
            settings.insert(settings.end(), more.begin(), more.end());
        } catch (const InputError& error) {
            errors.insert(errors.end(), error.messages().begin(), error.messages().end());
        }
    };
    if (const auto& path = request.options.restartFile) {
        try {
            request.restart = readRestartFile(*path);
            collect([&] { return readIniText(request.restart->config, "restart file '" + *path + "'"); });
        } catch (const RestartError& error) {
            const std::string reason = error.what();
            errors.push_back(
                reason.find(*path) != std::string::npos ? reason : "restart file '" + *path + "': " + reason);
        }
    }
    if (const auto& path = request.options.configFile) {
        collect([&] { return readConfigFile(*path); });
    }
    for (const auto& assignment : request.options.assignments) {
        collect([&] { return std::vector<ConfigSetting>{parseAssignment(assignment)}; });
    }
    try {
        request.config = Config::resolve(schema, settings);
    } catch (const InputError& error) {
        errors.insert(errors.end(), error.messages().begin(), error.messages().end());
    }
    if (!errors.empty()) {
        throw InputError(std::move(errors));
    }
    return request;
}

} // namespace janssen
