#pragma once
/// \file CGCoordinates.h
/// Which directions a coarse-grained field is resolved in (MercuryCG's O, X, ..., XYZ). A field is
/// a function of the resolved coordinates only; in every other direction it is the average over
/// the CG domain's extent. O is averaged over all space (one number per field), Z is a vertical
/// profile averaged over x and y, XZ a vertical slice averaged over y, XYZ the full 3-D grid.

#include <array>
#include <string_view>

namespace janssen {

/// The directions a CG field resolves; along the others it is averaged over the CG domain.
enum class CGCoordinates { O, X, Y, Z, XY, XZ, YZ, XYZ };

/// resolved[k] is true when direction k (0 = x, 1 = y, 2 = z) is resolved.
constexpr std::array<bool, 3> resolvedDirections(CGCoordinates coordinates) {
    switch (coordinates) {
    case CGCoordinates::O:
        return {false, false, false};
    case CGCoordinates::X:
        return {true, false, false};
    case CGCoordinates::Y:
        return {false, true, false};
    case CGCoordinates::Z:
        return {false, false, true};
    case CGCoordinates::XY:
        return {true, true, false};
    case CGCoordinates::XZ:
        return {true, false, true};
    case CGCoordinates::YZ:
        return {false, true, true};
    case CGCoordinates::XYZ:
        return {true, true, true};
    }
    return {false, false, false};
}

/// The number D of resolved directions: the kernel is a D-dimensional function.
constexpr int resolvedDimensionCount(CGCoordinates coordinates) {
    const auto resolved = resolvedDirections(coordinates);
    return int{resolved[0]} + int{resolved[1]} + int{resolved[2]};
}

/// The enumerator's name ("O", "X", ..., "XYZ"), for file headers and messages.
constexpr std::string_view coordinatesName(CGCoordinates coordinates) {
    switch (coordinates) {
    case CGCoordinates::O:
        return "O";
    case CGCoordinates::X:
        return "X";
    case CGCoordinates::Y:
        return "Y";
    case CGCoordinates::Z:
        return "Z";
    case CGCoordinates::XY:
        return "XY";
    case CGCoordinates::XZ:
        return "XZ";
    case CGCoordinates::YZ:
        return "YZ";
    case CGCoordinates::XYZ:
        return "XYZ";
    }
    return "?";
}

} // namespace janssen
