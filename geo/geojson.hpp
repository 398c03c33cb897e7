#pragma once
#include "geo/local_frame.hpp"

#include <string>
#include <variant>
#include <vector>

namespace macchia::geo {

using PropertyValue = std::variant<std::int64_t, double, std::string>;

// A feature in local metres; written in WGS 84 lon/lat.
struct Feature {
  enum class Kind { Point, LineString, MultiLineString, Polygon };
  Kind kind = Kind::Point;
  // Point: parts[0][0]; LineString: parts[0]; MultiLineString: each part a line;
  // Polygon: parts[0] the outer ring, the rest holes (implicitly closed).
  std::vector<std::vector<LocalXY>> parts;
  std::vector<std::pair<std::string, PropertyValue>> properties;
};

// Writes an RFC 7946 GeoJSON FeatureCollection with GDAL's GeoJSON driver.
// Every property name must appear with one value type across features.
void writeGeoJson(const std::string& path, const std::vector<Feature>& features,
                  const LocalFrame& frame, const std::string& layerName);

} // namespace macchia::geo
