#include "Math/RandomGenerator.h"

#include <sstream>
#include <stdexcept>

namespace janssen {

std::string RandomGenerator::state() const {
    std::ostringstream out;
    out << engine_;
    return out.str();
}

void RandomGenerator::setState(const std::string& state) {
    std::istringstream in(state);
    std::mt19937_64 restored;
    in >> restored;
    if (in.fail()) {
        throw std::invalid_argument("random generator state is malformed");
    }
    engine_ = restored;
}

} // namespace janssen
