#pragma once
/// \file BenchmarkOptions.h
/// The benchmarks' command lines (Boost.Program_options): parsing, and --help.

#include <boost/program_options.hpp>

#include <initializer_list>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>

/// Parses the command line into the variables the options are bound to, and prints the options
/// if --help is among them. Returns whether it printed them (the benchmark then exits). Throws
/// boost::program_options::error for an unknown option or a bad value.
inline bool parseOptionsOrPrintHelp(int argc, char** argv,
                                    const boost::program_options::options_description& options) {
    namespace po = boost::program_options;
    po::variables_map arguments;
    po::store(po::parse_command_line(argc, argv, options), arguments);
    po::notify(arguments);
    if (arguments.count("help")) {
        std::cout << options << "\n";
        return true;
    }
    return false;
}

/// The value named `name` among `choices` (name, value); std::invalid_argument naming `option`
/// and every allowed name otherwise.
template <typename Value>
Value namedChoice(const std::string& option, const std::string& name,
                  std::initializer_list<std::pair<const char*, Value>> choices) {
    std::string allowed;
    for (const auto& [choiceName, value] : choices) {
        if (name == choiceName) {
            return value;
        }
        allowed += (allowed.empty() ? "" : ", ") + std::string(choiceName);
    }
    throw std::invalid_argument(option + " must be one of " + allowed + ", not '" + name + "'");
}
