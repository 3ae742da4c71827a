#pragma once
/// \file ConfigFile.h
/// Where config values come from before they are checked: INI and JSON files (read with
/// Boost.PropertyTree), the INI text stored in a restart file, and --set section.key=value.
///
/// An INI file has sections of key = value lines (comments on lines of their own, starting with ';'
/// or '#'); a JSON file is an object of objects: {"time": {"max": 1.5}}. Both give settings named
/// "section.key". All functions throw InputError with a one-line message naming the file.

#include "IO/Config.h"

#include <string>
#include <vector>

namespace janssen {

/// Reads a .ini or .json file (chosen by its extension).
std::vector<ConfigSetting> readConfigFile(const std::string& path);

/// Reads INI text; `source` names it in messages ("restart file 'run.restart'").
std::vector<ConfigSetting> readIniText(const std::string& text, const std::string& source);

/// Parses the argument of --set: "section.key=value" (the value may be empty; only the first '='
/// separates).
ConfigSetting parseAssignment(const std::string& assignment);

} // namespace janssen
