#pragma once
// Training labels from a vector file (GeoJSON or GeoPackage, any CRS): points
// and polygons with a class name, in WGS 84 lon/lat.
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace macchia::geo {

using LonLatRing = std::vector<LonLat>;

struct LabelledShape {
  std::string label;
  std::size_t feature = 0;                       // 1-based feature number in the file, for messages
  std::vector<LonLat> points;                    // a Point or MultiPoint
  std::vector<std::vector<LonLatRing>> polygons; // each: outer ring, then holes
};

// Reads every feature with a non-empty string `property`; a feature without it
// or with another geometry type is an error naming the file and the feature.
// Throws InputError; at most maxFeatures features.
std::vector<LabelledShape> readLabelledShapes(const std::string& path, const std::string& property,
                                              std::size_t maxFeatures);

// Every LineString / MultiLineString of a vector file (GeoJSON, GeoPackage;
// any CRS) in WGS 84 lon/lat: a digitised shoreline. Throws InputError.
std::vector<std::vector<LonLat>> readLines(const std::string& path, const std::string& what);

// Cells of `grid` whose centres lie inside the polygon (rings in the grid's
// metres: outer ring, then holes), as row-major indices (GDAL's rasterizer).
std::vector<std::size_t> cellsInPolygon(const GridSpec& grid,
                                        const std::vector<std::vector<LocalXY>>& rings);

} // namespace macchia::geo
