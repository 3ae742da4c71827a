#pragma once
/// \file BenchmarkOptions.h
/// The benchmarks' command lines (Boost.Program_options): parsing, and --help.

#include <boost/program_options.hpp>

#include <iostream>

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
