#pragma once
/// \file InputError.h
/// Bad input from the user (command line, config file, restart file): the run must not start, and
/// the program exits with code 2 after printing every message, one line each.

#include <stdexcept>
#include <string>
#include <vector>

namespace janssen {

/// Bad user input, with every problem found (see the file comment); the program exits with code 2.
class InputError : public std::runtime_error {
public:
    /// A single problem.
    explicit InputError(const std::string& message) : InputError(std::vector<std::string>{message}) {}
    /// All the problems found in one pass, so that the user can fix them at once.
    explicit InputError(std::vector<std::string> messages)
        : std::runtime_error(joined(messages)), messages_(std::move(messages)) {}

    /// One line each, without the "error: " prefix.
    const std::vector<std::string>& messages() const { return messages_; }

private:
    static std::string joined(const std::vector<std::string>& messages) {
        std::string text;
        for (const auto& message : messages) {
            text += (text.empty() ? "" : "\n") + message;
        }
        return text;
    }

    std::vector<std::string> messages_;
};

} // namespace janssen
