#pragma once
#include "geo/grid.hpp"

#include <cstdint>
#include <vector>

namespace macchia::classify {

struct ClassWeights {
  // Per class: 1 inside the class, 0 outside, ramping across class borders.
  std::vector<geo::Grid<float>> perClass;
  // How much image data stands behind a cell: 1 inside the image, ramping to
  // 0 across its nodata edges. Where it is 0 class factors count as 1.
  geo::Grid<float> coverage;
};

// Gaussian-smoothed class memberships (OpenCV), normalised by the smoothed
// validity so nodata never dilutes a class: the 10-90 % ramp across a border is
// `widthM` wide.
ClassWeights classWeights(const geo::Grid<std::uint8_t>& classMap, int classCount, double widthM);

} // namespace macchia::classify
