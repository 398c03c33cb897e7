#pragma once
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace macchia::geo {

struct GeoTiffOptions {
  std::optional<double> nodata;
  // Byte rasters only: a palette (RGBA per value) so GIS tools show classes.
  std::vector<std::array<std::uint8_t, 4>> colourTable;
  std::vector<std::string> categoryNames;
  std::string description;
  bool alpha = false; // the last of 4 byte bands is alpha (RGBA imagery)
};

// Writes bands of one grid geometry as a DEFLATE-compressed GeoTIFF in the
// frame's CRS (QGIS and GDAL place it exactly). Output is byte-identical for
// identical input.
void writeGeoTiff(const std::string& path, const std::vector<const Grid<float>*>& bands,
                  const LocalFrame& frame, const GeoTiffOptions& options = {});
void writeGeoTiff(const std::string& path, const std::vector<const Grid<std::uint8_t>*>& bands,
                  const LocalFrame& frame, const GeoTiffOptions& options = {});
void writeGeoTiff(const std::string& path, const std::vector<const Grid<std::uint16_t>*>& bands,
                  const LocalFrame& frame, const GeoTiffOptions& options = {});

// Reads a single-band GeoTIFF that we wrote back into a grid of the frame
// (the stage cache and the tests use it). Throws InputError when the file's
// grid does not match a frame-aligned north-up grid.
Grid<float> readLocalGeoTiff(const std::string& path, const LocalFrame& frame, int band = 1);

} // namespace macchia::geo
