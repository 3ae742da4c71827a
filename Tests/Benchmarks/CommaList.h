#pragma once
/// \file CommaList.h
/// The benchmarks' comma-separated lists of whole numbers ("1,10,100").

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

/// The numbers of a comma-separated list; std::stoul's std::invalid_argument for a bad item.
inline std::vector<std::size_t> parseCommaList(const std::string& text) {
    std::vector<std::size_t> values;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        values.push_back(std::stoul(item));
    }
    return values;
}
