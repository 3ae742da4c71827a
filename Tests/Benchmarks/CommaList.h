#pragma once
/// \file CommaList.h
/// The benchmarks' comma-separated lists of whole numbers ("1,10,100").

#include <charconv>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

/// The numbers of a comma-separated list; std::invalid_argument naming the list and the item if
/// an item is not a whole number (a sign, a fraction or trailing text included).
inline std::vector<std::size_t> parseCommaList(const std::string& text) {
    std::vector<std::size_t> values;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        std::size_t value = 0;
        const char* end = item.data() + item.size();
        const auto [stop, error] = std::from_chars(item.data(), end, value);
        if (item.empty() || error != std::errc() || stop != end) {
            throw std::invalid_argument("list '" + text + "': '" + item + "' is not a whole number");
        }
        values.push_back(value);
    }
    return values;
}
