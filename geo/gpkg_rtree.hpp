#pragma once
// A GeoPackage point layer's R-tree spatial index (the gpkg_rtree_index
// extension), bulk-loaded. GDAL 3.6 builds the index by inserting every
// feature into SQLite's R*Tree one at a time (2.8 M points: ~22 s); a
// sort-tile-recursive packing written straight into the R*Tree's node tables
// takes a second or two and is an R*Tree like any other to every reader
// (SQLite's rtreecheck() verifies it). GDAL 3.7 does the same.
#include "geo/local_frame.hpp"

#include <string>
#include <vector>

namespace macchia::geo {

// The names the index is built for: rtree_<table>_<geom>, keyed by <fid>.
struct RtreeTarget {
  std::string table, geom, fid;
};

// Adds the R-tree over `points` (feature i has fid i + 1, its geometry the
// point lon, lat), its GeoPackage triggers and its gpkg_extensions row to the
// closed GeoPackage at `path`, whose layer has no index yet. Throws
// OutputError naming the file.
void addPointRtree(const std::string& path, const RtreeTarget& target,
                   const std::vector<LonLat>& points);

} // namespace macchia::geo
