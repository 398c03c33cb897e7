#pragma once
#include "geo/grid.hpp"
#include "geo/raster_source.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace macchia::geo {

// An 8-bit RGB image on a grid and where it has data (nodata is a mask, never filled).
struct RgbImage {
  Grid<Rgb8> rgb;
  Grid<std::uint8_t> valid; // 1 = data
  std::size_t validPixels = 0;
  // Further bands on the same grid, by name, in the source's units (NaN = no data).
  std::vector<std::pair<std::string, Grid<float>>> extra;
};

// Three float bands (NaN = no data) to 8-bit: [lo, hi] maps to 0..255.
RgbImage toRgbImage(const std::vector<Grid<float>>& bands, double lo, double hi);

// Reads bands of a raster on its own pixel grid (no resampling), NaN at nodata;
// the grid's metres are the raster's pixels (cell 1, origin at the top left).
std::vector<Grid<float>> readNativeBands(const RasterSource& source, const std::vector<int>& bands);

// toRgbImage(readNativeBands(source, bands), lo, hi), read a band of rows at
// a time: the float bands of a large image (12 bytes a pixel) never exist whole.
// 8-bit bands over 0..255 are read straight into the RGB grid (no floats).
RgbImage readNativeRgb(const RasterSource& source, const std::vector<int>& bands, double lo,
                       double hi);

} // namespace macchia::geo
