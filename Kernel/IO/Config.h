#pragma once
/// \file Config.h
/// A resolved config: every key of a schema with its value (the default unless a config file or
/// --set gave another), read through typed getters:
///
///     const double tc = config().get<double>("species.contact_time");
///     const auto count = config().get<std::size_t>("particles.count");
///
/// Asking for a key that was never declared, or with the wrong type, is a programming error
/// (std::logic_error naming the key).

#include "IO/ConfigSchema.h"

#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace janssen {

/// One value as the user wrote it, before it is checked against the schema.
struct ConfigSetting {
    std::string key;   ///< "section.key"
    std::string value; ///< as written
};

/// A resolved config: every declared key with its value (see the file comment).
class Config {
public:
    /// Every key of `schema` at its default.
    explicit Config(ConfigSchema schema = {});

    /// Applies `settings` in order (later ones win) over the defaults. Collects every unknown key,
    /// wrong type and out-of-range value and throws one InputError listing them all.
    static Config resolve(const ConfigSchema& schema, const std::vector<ConfigSetting>& settings);

    /// The value of key `name` as T (a floating-point type, an integer type, bool or std::string). Throws
    /// std::logic_error for an undeclared key, the wrong type, or an integer that does not fit T.
    template <class T>
    T get(const std::string& name) const;

    /// The stored value of key `name`; throws std::logic_error if it was never declared.
    const ConfigValue& value(const std::string& name) const;
    /// Sets a declared key; the value must have the key's type and lie in its range (logic_error).
    void set(const std::string& name, const ConfigValue& value);

    /// The schema the config was resolved against.
    const ConfigSchema& schema() const { return schema_; }

    /// The whole config as INI text, sections in the order their first key was declared; reading it
    /// back with resolve(schema, readIniText(...)) gives the same values.
    std::string toIni() const;

    /// Equal when every key has the same value.
    friend bool operator==(const Config& a, const Config& b) { return a.values_ == b.values_; }

private:
    const ConfigKey& declared(const std::string& name, ConfigType requestedType) const;

    ConfigSchema schema_;
    std::map<std::string, ConfigValue> values_;
};

template <class T>
T Config::get(const std::string& name) const {
    if constexpr (std::is_same_v<T, bool>) {
        return std::get<bool>(value(declared(name, ConfigType::Bool).name));
    } else if constexpr (std::is_same_v<T, std::string>) {
        return std::get<std::string>(value(declared(name, ConfigType::String).name));
    } else if constexpr (std::is_floating_point_v<T>) {
        return static_cast<T>(std::get<double>(value(declared(name, ConfigType::Double).name)));
    } else if constexpr (std::is_integral_v<T>) {
        const std::int64_t stored = std::get<std::int64_t>(value(declared(name, ConfigType::Integer).name));
        if (!std::in_range<T>(stored)) {
            throw std::logic_error("config key '" + name + "' = " + std::to_string(stored) +
                                   " does not fit the integer type the driver reads it as");
        }
        return static_cast<T>(stored);
    } else {
        static_assert(sizeof(T) == 0, "config values are double, integer, bool or std::string");
    }
}

} // namespace janssen
