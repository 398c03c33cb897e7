#pragma once
#include "geo/grid.hpp"
#include "weights/weighting.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::texturing {

struct SplatMaps {
  geo::GridSpec grid;
  int textureCount = 0;
  // ceil(textures / 4) RGBA maps, row-major, 4 bytes a texel; texture k is
  // map k / 4, channel k % 4. On every texel all channels of all maps sum to 255.
  std::vector<std::vector<std::uint8_t>> maps;
  geo::Grid<geo::Rgb8> colourMap;   // weighted mean colours, mixed in linear light
  std::vector<double> coverage;     // mean normalised weight per texture
  std::vector<bool> everywhereZero; // raw weight 0 on every texel
  double uncoveredFraction = 0.0;   // texels where no texture had weight (fallback used)
};

// Eq. (1) for every texture on every texel, normalised to sum to 1, quantised
// to bytes that still sum to 255 (largest remainder), and the colour map.
SplatMaps computeSplat(const weights::GridWeighting& weighting,
                       const std::vector<std::array<double, 3>>& meanSrgb, int fallback);

} // namespace macchia::texturing
