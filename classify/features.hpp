#pragma once
// Per-pixel features for the trained classifier: colour after haze correction
// (HSV and CIE Lab), local texture, the scene's further image bands with the
// indices they allow, and the terrain under the pixel.
#include "geo/grid.hpp"

#include <string>
#include <utility>
#include <vector>

namespace macchia::classify {

struct FeatureInputs {
  const geo::Grid<geo::Rgb8>* rgb = nullptr; // haze-corrected; defines the pixel grid
  // Further bands on rgb's grid, by name ("nir", "swir1", ...; NaN = no data).
  // NDVI is added when "nir" and "red" are named, NDWI when "green" and "nir".
  std::vector<std::pair<std::string, const geo::Grid<float>*>> bands;
  // Terrain on any grid of the same frame, sampled at pixel centres (optional).
  const geo::Grid<float>* heightM = nullptr;
  const geo::Grid<float>* slopeDeg = nullptr;
  // Heights below this read as it, with slope 0: on the low coast the image
  // alone decides water from land (SRTM predates the port's quays; a height
  // feature taught the forest that breakwaters at 0 m are sea).
  double terrainFloorM = -1e9;
  int windowPx = 5; // texture window (odd)
};

struct Features {
  std::vector<std::string> names;
  int count = 0;             // features per pixel
  std::vector<float> values; // pixel-major: values[pixel * count + k]
  const float* row(std::size_t pixel) const { return values.data() + pixel * std::size_t(count); }
};

Features computeFeatures(const FeatureInputs& in);

} // namespace macchia::classify
