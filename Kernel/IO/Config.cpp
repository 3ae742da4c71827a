#include "IO/Config.h"

#include "IO/InputError.h"

#include <boost/property_tree/ini_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <sstream>

namespace janssen {

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) {
        previous[j] = j;
    }
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
        }
        std::swap(previous, current);
    }
    return previous[b.size()];
}

/// A declared key that the user probably meant: a small typo, or the right key in another section.
std::string suggestionFor(const std::string& unknown, const ConfigSchema& schema) {
    const std::string unknownKey = unknown.substr(unknown.find('.') + 1);
    const ConfigKey* best = nullptr;
    std::size_t bestDistance = 3; // more than two edits is not a typo
    for (const auto& key : schema.keys()) {
        std::size_t distance = editDistance(unknown, key.name);
        if (key.keyInSection() == unknownKey) {
            distance = std::min<std::size_t>(distance, 1);
        }
        if (distance < bestDistance) {
            best = &key;
            bestDistance = distance;
        }
    }
    return best ? "; did you mean '" + best->name + "'?" : "";
}

} // namespace

Config::Config(ConfigSchema schema) : schema_(std::move(schema)) {
    for (const auto& key : schema_.keys()) {
        values_[key.name] = key.defaultValue;
    }
}

Config Config::resolve(const ConfigSchema& schema, const std::vector<ConfigSetting>& settings) {
    Config config(schema);
    std::vector<std::string> errors;
    for (const auto& setting : settings) {
        const ConfigKey* key = schema.find(setting.key);
        if (key == nullptr) {
            errors.push_back("unknown config key '" + setting.key + "' = " + setting.value +
                             suggestionFor(setting.key, schema) + " (--help lists every key)");
            continue;
        }
        auto parsed = ConfigSchema::parse(*key, setting.value);
        if (auto* message = std::get_if<std::string>(&parsed)) {
            errors.push_back(std::move(*message));
        } else {
            config.values_[key->name] = std::get<ConfigValue>(std::move(parsed));
        }
    }
    if (!errors.empty()) {
        throw InputError(std::move(errors));
    }
    return config;
}

const ConfigValue& Config::value(const std::string& name) const {
    const auto found = values_.find(name);
    if (found == values_.end()) {
        throw std::logic_error("config key '" + name + "' is not declared (declare it in declareConfig)");
    }
    return found->second;
}

void Config::set(const std::string& name, const ConfigValue& newValue) {
    const ConfigKey& key = declared(name, static_cast<ConfigType>(newValue.index()));
    const auto checked = ConfigSchema::parse(key, formatConfigValue(newValue));
    if (const auto* message = std::get_if<std::string>(&checked)) {
        throw std::logic_error(*message);
    }
    values_[name] = newValue;
}

const ConfigKey& Config::declared(const std::string& name, ConfigType requestedType) const {
    const ConfigKey* key = schema_.find(name);
    if (key == nullptr) {
        throw std::logic_error("config key '" + name + "' is not declared (declare it in declareConfig)");
    }
    if (key->type != requestedType) {
        throw std::logic_error("config key '" + name + "' is a " + typeName(key->type) + ", not a " +
                               typeName(requestedType));
    }
    return *key;
}

std::string Config::toIni() const {
    boost::property_tree::ptree tree;
    for (const auto& key : schema_.keys()) {
        // Keys are "section.key" with exactly one dot, so the path puts each key into its section.
        tree.put(key.name, formatConfigValue(values_.at(key.name)));
    }
    std::ostringstream text;
    boost::property_tree::write_ini(text, tree);
    return text.str();
}

} // namespace janssen
