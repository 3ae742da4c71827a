#include "IO/CsvColumns.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace janssen {

void CsvColumns::addColumn(std::string name, std::string unit, std::function<double()> value,
                           Sampling sampling) {
    add({std::move(name), std::move(unit), std::move(value), sampling});
}

void CsvColumns::add(CsvColumn column) {
    const bool plainName =
        !column.name.empty() && std::all_of(column.name.begin(), column.name.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
        });
    if (!plainName) {
        throw std::logic_error("CSV column name '" + column.name +
                               "' must be letters, digits, '_', '.' or '-'");
    }
    const bool taken = std::any_of(columns_.begin(), columns_.end(),
                                   [&](const CsvColumn& other) { return other.name == column.name; });
    if (taken) {
        throw std::logic_error("CSV column '" + column.name + "' is added twice");
    }
    if (!column.value) {
        throw std::logic_error("CSV column '" + column.name + "' has no value function");
    }
    columns_.push_back(std::move(column));
}

} // namespace janssen
