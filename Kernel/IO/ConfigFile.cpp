#include "IO/ConfigFile.h"

#include "IO/InputError.h"

// Boost 1.74's JSON parser still includes the old <boost/bind.hpp>, which prints a deprecation
// message at every build unless told that the global placeholders (used nowhere here) may stay.
#define BOOST_BIND_GLOBAL_PLACEHOLDERS
#include <boost/property_tree/ini_parser.hpp>
#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace janssen {

namespace {

using boost::property_tree::ptree;

/// Turns a tree of sections into "section.key" settings; nesting deeper than that, or a JSON array,
/// still gives a setting, whose unknown name the resolver reports.
void flatten(const ptree& tree, const std::string& prefix, std::vector<ConfigSetting>& settings) {
    for (const auto& [name, child] : tree) {
        const std::string path = prefix.empty() ? name : prefix + "." + name;
        if (child.empty()) {
            settings.push_back({path, child.data()});
        } else {
            flatten(child, path, settings);
        }
    }
}

std::string describe(const boost::property_tree::file_parser_error& error) {
    std::string text = error.message();
    if (error.line() > 0) {
        text = "line " + std::to_string(error.line()) + ": " + text;
    }
    return text;
}

} // namespace

std::vector<ConfigSetting> readConfigFile(const std::string& path) {
    const std::string extension = std::filesystem::path(path).extension().string();
    if (extension != ".ini" && extension != ".json") {
        throw InputError("config file '" + path +
                         "' has an unknown format: its name must end in .ini or .json");
    }
    std::ifstream file(path);
    if (!file || std::filesystem::is_directory(path)) {
        throw InputError("cannot read config file '" + path + "'" +
                         (std::filesystem::exists(path) ? "" : ": no such file"));
    }
    ptree tree;
    try {
        if (extension == ".ini") {
            boost::property_tree::read_ini(file, tree);
        } else {
            boost::property_tree::read_json(file, tree);
        }
    } catch (const boost::property_tree::file_parser_error& error) {
        throw InputError("config file '" + path + "' is malformed: " + describe(error));
    }
    std::vector<ConfigSetting> settings;
    flatten(tree, "", settings);
    return settings;
}

std::vector<ConfigSetting> readIniText(const std::string& text, const std::string& source) {
    std::istringstream stream(text);
    ptree tree;
    try {
        boost::property_tree::read_ini(stream, tree);
    } catch (const boost::property_tree::file_parser_error& error) {
        throw InputError("the config in " + source + " is malformed: " + describe(error));
    }
    std::vector<ConfigSetting> settings;
    flatten(tree, "", settings);
    return settings;
}

ConfigSetting parseAssignment(const std::string& assignment) {
    const auto equals = assignment.find('=');
    std::string key = assignment.substr(0, equals);
    key.erase(key.find_last_not_of(" \t") + 1); // "key =value" is meant as "key=value"
    const auto dot = key.find('.');
    if (equals == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == key.size()) {
        throw InputError("--set '" + assignment + "' is not of the form section.key=value");
    }
    return {key, assignment.substr(equals + 1)};
}

} // namespace janssen
