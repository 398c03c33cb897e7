#pragma once
// A large point layer (millions of points) as a spatially indexed GeoPackage,
// WGS 84 lon/lat, written through GDAL's GPKG driver.
#include "geo/local_frame.hpp"

#include <string>
#include <vector>

namespace macchia::geo {

// Integer codes 0..n-1 with their names (a GeoPackage coded field domain: GIS
// programs show the names).
struct CodedDomain {
  std::string name, description;
  std::vector<std::string> values;
};

// One attribute per point: Int16 (integer) or Float32 values.
struct PointColumn {
  std::string name;
  bool integer = false;
  std::string domain; // a CodedDomain's name, or empty
  std::vector<float> values;
};

struct PointLayer {
  std::string name, description;
  std::vector<LocalXY> points; // local metres
  std::vector<PointColumn> columns;
  std::vector<CodedDomain> domains;
};

// Byte-identical for the same layer: what GDAL stamps (OGR_CURRENT_DATE) is
// pinned. The layer is taken by value and freed as it is written (an island's
// inventory is tens of millions of points). Throws OutputError naming the file.
void writePointGeoPackage(const std::string& path, PointLayer layer, const LocalFrame& frame);

} // namespace macchia::geo
