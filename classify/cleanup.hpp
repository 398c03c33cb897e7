#pragma once
#include "geo/grid.hpp"

#include <cstdint>

namespace macchia::classify {

// Removes speckle: every 8-connected patch of one class smaller than
// `minAreaPx` pixels takes the class of the
// nearest pixel outside such patches.
// kNoClass pixels stay as they are and never spread. Returns pixels changed.
std::size_t removeSpeckle(geo::Grid<std::uint8_t>& classMap, int classCount, int minAreaPx);

} // namespace macchia::classify
