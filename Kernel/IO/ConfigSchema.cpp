#include "IO/ConfigSchema.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace janssen {

namespace {

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) {
        return {};
    }
    const auto last = text.find_last_not_of(" \t\r\n");
    return text.substr(first, last - first + 1);
}

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

/// from_chars does not take a leading '+', which people write.
std::string withoutPlus(const std::string& text) {
    return !text.empty() && text.front() == '+' ? text.substr(1) : text;
}

std::optional<double> parseDouble(const std::string& text) {
    const std::string digits = withoutPlus(text);
    double value = 0.0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error != std::errc() || end != digits.data() + digits.size() || digits.empty() ||
        !std::isfinite(value)) {
        return std::nullopt;
    }
    return value;
}

std::optional<std::int64_t> parseInteger(const std::string& text) {
    const std::string digits = withoutPlus(text);
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
        return std::nullopt;
    }
    return value;
}

std::optional<bool> parseBool(const std::string& text) {
    const std::string word = lowercase(text);
    if (word == "true" || word == "yes" || word == "on" || word == "1") {
        return true;
    }
    if (word == "false" || word == "no" || word == "off" || word == "0") {
        return false;
    }
    return std::nullopt;
}

std::string joined(const std::vector<std::string>& words) {
    std::string text;
    for (const auto& word : words) {
        text += (text.empty() ? "" : ", ") + word;
    }
    return text;
}

std::string formatBound(double value) {
    return std::isinf(value) ? (value > 0 ? "inf" : "-inf") : formatConfigValue(value);
}

ConfigType typeOf(const ConfigValue& value) {
    return static_cast<ConfigType>(value.index()); // the variant's order is the enum's order
}

} // namespace

const char* typeName(ConfigType type) {
    switch (type) {
    case ConfigType::Double:
        return "double";
    case ConfigType::Integer:
        return "integer";
    case ConfigType::Bool:
        return "bool";
    case ConfigType::String:
        return "string";
    }
    return "?";
}

bool Range::contains(double value) const {
    if (!std::isfinite(value)) {
        return false;
    }
    if (lower_ && (lower_->inclusive ? value < lower_->value : value <= lower_->value)) {
        return false;
    }
    if (upper_ && (upper_->inclusive ? value > upper_->value : value >= upper_->value)) {
        return false;
    }
    return true;
}

std::string Range::toString() const {
    const std::string low = lower_ ? formatBound(lower_->value) : "-inf";
    const std::string high = upper_ ? formatBound(upper_->value) : "inf";
    const char open = lower_ && lower_->inclusive ? '[' : '(';
    const char close = upper_ && upper_->inclusive ? ']' : ')';
    return open + low + ", " + high + close;
}

std::string ConfigKey::allowedText() const {
    switch (type) {
    case ConfigType::Double:
    case ConfigType::Integer:
        return range.toString();
    case ConfigType::Bool:
        return "true or false";
    case ConfigType::String:
        return allowedStrings.empty() ? "any text" : "one of: " + joined(allowedStrings);
    }
    return {};
}

std::string ConfigKey::section() const {
    return name.substr(0, name.find('.'));
}

std::string ConfigKey::keyInSection() const {
    return name.substr(name.find('.') + 1);
}

void ConfigSchema::addDouble(const std::string& name, double defaultValue, const std::string& unit,
                             const std::string& description, Range range) {
    add({name, ConfigType::Double, defaultValue, unit, description, range, {}});
}

void ConfigSchema::addInteger(const std::string& name, std::int64_t defaultValue, const std::string& unit,
                              const std::string& description, Range range) {
    add({name, ConfigType::Integer, defaultValue, unit, description, range, {}});
}

void ConfigSchema::addBool(const std::string& name, bool defaultValue, const std::string& description) {
    add({name, ConfigType::Bool, defaultValue, "", description, Range(), {}});
}

void ConfigSchema::addString(const std::string& name, const std::string& defaultValue,
                             const std::string& description, std::vector<std::string> allowed) {
    add({name, ConfigType::String, defaultValue, "", description, Range(), std::move(allowed)});
}

void ConfigSchema::add(ConfigKey key) {
    const auto dot = key.name.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == key.name.size() ||
        key.name.find('.', dot + 1) != std::string::npos) {
        throw std::logic_error("config key '" + key.name + "' must be written section.key");
    }
    if (find(key.name) != nullptr) {
        throw std::logic_error("config key '" + key.name + "' is declared twice");
    }
    keys_.push_back(std::move(key));
    const ConfigValue value = keys_.back().defaultValue;
    try {
        setDefault(keys_.back().name, value); // checks the default like any other value
    } catch (...) {
        keys_.pop_back();
        throw;
    }
}

void ConfigSchema::setDefault(const std::string& name, ConfigValue value) {
    auto key = std::find_if(keys_.begin(), keys_.end(), [&](const ConfigKey& k) { return k.name == name; });
    if (key == keys_.end()) {
        throw std::logic_error("setDefault: config key '" + name + "' is not declared");
    }
    if (key->type == ConfigType::Double && std::holds_alternative<std::int64_t>(value)) {
        value = static_cast<double>(std::get<std::int64_t>(value)); // setDefault("time.max", 2) is meant
    }
    if (typeOf(value) != key->type) {
        throw std::logic_error("default of config key '" + name + "' must be a " + typeName(key->type));
    }
    const auto checked = parse(*key, formatConfigValue(value));
    if (const auto* message = std::get_if<std::string>(&checked)) {
        throw std::logic_error("default of " + *message);
    }
    key->defaultValue = std::move(value);
}

const ConfigKey* ConfigSchema::find(const std::string& name) const {
    const auto key =
        std::find_if(keys_.begin(), keys_.end(), [&](const ConfigKey& k) { return k.name == name; });
    return key == keys_.end() ? nullptr : &*key;
}

std::variant<ConfigValue, std::string> ConfigSchema::parse(const ConfigKey& key, const std::string& rawText) {
    const std::string text = key.type == ConfigType::String ? rawText : trimmed(rawText);
    const std::string quoted = "config key '" + key.name + "' = '" + text + "'";
    const auto outsideRange = [&] {
        return "config key '" + key.name + "' = " + text + " is outside its allowed range " +
               key.range.toString();
    };
    switch (key.type) {
    case ConfigType::Double: {
        const auto value = parseDouble(text);
        if (!value) {
            return quoted + " is not a number";
        }
        if (!key.range.contains(*value)) {
            return outsideRange();
        }
        return ConfigValue(*value);
    }
    case ConfigType::Integer: {
        const auto value = parseInteger(text);
        if (!value) {
            return quoted + " is not an integer";
        }
        if (!key.range.contains(static_cast<double>(*value))) {
            return outsideRange();
        }
        return ConfigValue(*value);
    }
    case ConfigType::Bool: {
        const auto value = parseBool(text);
        if (!value) {
            return quoted + " is not a bool (true or false)";
        }
        return ConfigValue(*value);
    }
    case ConfigType::String:
        if (!key.allowedStrings.empty() && std::find(key.allowedStrings.begin(), key.allowedStrings.end(),
                                                     text) == key.allowedStrings.end()) {
            return quoted + " is not one of the allowed values: " + joined(key.allowedStrings);
        }
        return ConfigValue(text);
    }
    return std::string("config key '" + key.name + "' has an unknown type");
}

std::string formatConfigValue(const ConfigValue& value) {
    struct Formatter {
        std::string operator()(double number) const {
            // The shortest text that reads back to the same double.
            std::array<char, 32> buffer{};
            const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), number);
            return std::string(buffer.data(), result.ptr);
        }
        std::string operator()(std::int64_t number) const { return std::to_string(number); }
        std::string operator()(bool flag) const { return flag ? "true" : "false"; }
        std::string operator()(const std::string& text) const { return text; }
    };
    return std::visit(Formatter{}, value);
}

} // namespace janssen
