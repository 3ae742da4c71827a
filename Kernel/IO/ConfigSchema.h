#pragma once
/// \file ConfigSchema.h
/// The typed registry of config keys. The kernel and each driver declare every key they read, with
/// its type, default, unit, description and allowed values; a config file can then only set keys
/// that exist, to values of the right type inside their range, and --help can list them all.
///
///     void declareConfig(ConfigSchema& schema) override {
///         DPMBase::declareConfig(schema); // the kernel's [time], [output], [random] keys
///         schema.addDouble("species.restitution", 0.8, "", "normal restitution", Range::leftOpen(0, 1));
///         schema.addInteger("particles.count", 400, "", "number of particles", Range::atLeast(1));
///     }
///
/// Keys are "section.key", where the section is the INI section (or JSON object) they live in.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace janssen {

/// The type of a config key's value.
enum class ConfigType { Double, Integer, Bool, String };

/// "double", "integer", "bool" or "string": the words error messages and --help use.
const char* typeName(ConfigType type);

/// A typed config value.
using ConfigValue = std::variant<double, std::int64_t, bool, std::string>;

/// One end of a numeric range; inclusive for ']' or '[', exclusive for ')' or '('.
struct Bound {
    /// The end point.
    double value = 0.0;
    /// True if the end point itself is allowed.
    bool inclusive = true;
};

/// The values a numeric key may take: an interval with optional ends (a missing end is infinite).
class Range {
public:
    /// Any finite number.
    Range() = default;
    /// The interval between `lower` and `upper`; a missing bound is infinite.
    Range(std::optional<Bound> lower, std::optional<Bound> upper) : lower_(lower), upper_(upper) {}

    /// [low, high]
    static Range closed(double low, double high) { return {Bound{low, true}, Bound{high, true}}; }
    /// (low, high)
    static Range open(double low, double high) { return {Bound{low, false}, Bound{high, false}}; }
    /// (low, high]
    static Range leftOpen(double low, double high) { return {Bound{low, false}, Bound{high, true}}; }
    /// [low, high)
    static Range rightOpen(double low, double high) { return {Bound{low, true}, Bound{high, false}}; }
    /// [low, inf)
    static Range atLeast(double low) { return {Bound{low, true}, std::nullopt}; }
    /// (low, inf)
    static Range greaterThan(double low) { return {Bound{low, false}, std::nullopt}; }
    /// (0, inf)
    static Range positive() { return greaterThan(0.0); }
    /// [0, inf)
    static Range nonNegative() { return atLeast(0.0); }

    /// True if `value` is finite and lies in the range.
    bool contains(double value) const;
    /// Interval notation, e.g. "(0, 1]" or "[0, inf)".
    std::string toString() const;

private:
    std::optional<Bound> lower_;
    std::optional<Bound> upper_;
};

/// Everything declared about one key.
struct ConfigKey {
    std::string name; ///< "section.key"
    /// The value's type.
    ConfigType type = ConfigType::Double;
    /// The value when no config file or --set gives one.
    ConfigValue defaultValue;
    std::string unit;                        ///< SI unit, empty for dimensionless numbers, flags and names
    std::string description;                 ///< one line, for --help
    Range range;                             ///< Double and Integer keys
    std::vector<std::string> allowedStrings; ///< String keys; empty means any string

    /// The allowed values in words: "(0, 1]", "one of: glass, steel", "true or false", "any text".
    std::string allowedText() const;
    /// The part of the name before the first '.': the INI section.
    std::string section() const;
    /// The part of the name after the first '.'.
    std::string keyInSection() const;
};

/// A declaration that cannot be right (a duplicate key, a name without a section, a default outside
/// its range) throws std::logic_error: a programming error in the driver, found the first time it runs.
class ConfigSchema {
public:
    /// Declares a floating-point key with its default, SI unit ("" if none), one-line description and range.
    void addDouble(const std::string& name, double defaultValue, const std::string& unit,
                   const std::string& description, Range range = Range());
    /// Declares an integer key with its default, unit, description and range.
    void addInteger(const std::string& name, std::int64_t defaultValue, const std::string& unit,
                    const std::string& description, Range range = Range());
    /// Declares a true/false key.
    void addBool(const std::string& name, bool defaultValue, const std::string& description);
    /// `allowed` lists the accepted values; leave it empty to accept any text.
    void addString(const std::string& name, const std::string& defaultValue, const std::string& description,
                   std::vector<std::string> allowed = {});

    /// Changes the default of a key declared before (e.g. the kernel's time.max for one driver).
    /// The value must have the key's type and lie in its range.
    void setDefault(const std::string& name, ConfigValue value);

    /// The declared key, or nullptr.
    const ConfigKey* find(const std::string& name) const;
    /// In the order they were declared.
    const std::vector<ConfigKey>& keys() const { return keys_; }

    /// Parses a value as written in a config file for the key `key`; returns an error message
    /// (without the "error: " prefix) if its type or range is wrong.
    static std::variant<ConfigValue, std::string> parse(const ConfigKey& key, const std::string& text);

private:
    void add(ConfigKey key);
    std::vector<ConfigKey> keys_;
};

/// The text a value is written as in a resolved config; parse() reads it back to the same value.
std::string formatConfigValue(const ConfigValue& value);

} // namespace janssen
