#pragma once
/// \file ToolMain.h
/// What every command-line tool does around its work: errors become one line on stderr, prefixed
/// with the tool's name, and an exit code: 2 for bad input (wrong arguments, a restart file that
/// cannot be used), 1 for anything else (e.g. an output file that cannot be written).

#include "IO/RestartFile.h"

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

namespace janssen::tools {

/// The command line is wrong; what() is the usage line.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

constexpr int badInputExitCode = 2;
constexpr int failureExitCode = 1;

/// Runs `body` (returning the exit code) and turns what it throws into a message and exit code.
template <class Body>
int runTool(const char* toolName, Body&& body) {
    try {
        return body();
    } catch (const UsageError& error) {
        std::cerr << "usage: " << error.what() << "\n";
        return badInputExitCode;
    } catch (const RestartError& error) {
        std::cerr << toolName << ": " << error.what() << "\n";
        return badInputExitCode;
    } catch (const std::exception& error) {
        std::cerr << toolName << ": " << error.what() << "\n";
        return failureExitCode;
    }
}

} // namespace janssen::tools
