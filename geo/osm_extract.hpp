#pragma once
// An OpenStreetMap extract (.osm.pbf, .osm, .osm.gz) read with GDAL's OSM
// driver under our osmconf.ini (geo/osmconf.ini, compiled in): the areas,
// lines and nodes that carry a tag a stage reads, in WGS 84 lon/lat, and the
// extract's bounds. Everything else in the file is skipped while reading.
#include "geo/labelled_shapes.hpp"
#include "geo/local_frame.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace macchia::geo {

// The tags osmconf.ini makes fields, as the file gives them (only those set).
struct OsmTags {
  std::vector<std::pair<std::string, std::string>> kv;
  const std::string* get(std::string_view key) const {
    for (const auto& [k, v] : kv)
      if (k == key) return &v;
    return nullptr;
  }
};

struct OsmArea {
  std::int64_t id = 0; // the way's or the relation's id
  bool relation = false;
  OsmTags tags;
  std::vector<std::vector<LonLatRing>> polygons; // each: outer ring, then holes
};

struct OsmLine {
  std::int64_t id = 0;
  OsmTags tags;
  std::vector<LonLat> points;
};

struct OsmNode {
  std::int64_t id = 0;
  OsmTags tags;
  LonLat at;
};

struct OsmExtract {
  LonLatBox bounds; // the file's own bounds, else its data's
  std::vector<OsmArea> areas;
  std::vector<OsmLine> lines;
  std::vector<OsmNode> nodes;
  std::size_t featuresRead = 0; // every feature the driver gave, kept or not
};

// Reads `path` (a regular file; .osm.gz through /vsigzip/). At most
// maxFeatures features and maxVertices vertices are kept: an InputError
// naming the file beyond them, as for unreadable or malformed files.
OsmExtract readOsmExtract(const std::string& path, const std::string& what,
                          std::size_t maxFeatures = 5'000'000,
                          std::size_t maxVertices = 100'000'000);

// The osmconf.ini text.
std::string_view osmconfText();

} // namespace macchia::geo
