#pragma once
// What the OpenStreetMap tests read apart from Macchia's own readers: a
// bundle's byte rasters (classes.tif, sea_mask.tif) with their CRS, and an
// extract opened with GDAL's own OSM configuration.
#include <filesystem>
#include <gdal_priv.h>
#include <memory>
#include <ogr_spatialref.h>
#include <string>
#include <vector>

namespace macchia::test {

struct ByteRaster {
  int w = 0, h = 0;
  double gt[6]{};
  std::vector<std::uint8_t> v;
  std::vector<std::string> names; // band 1's category names, where it has them
  OGRSpatialReference srs;        // x = east / longitude first
  // The value at a point in the raster's CRS; -1 outside it.
  int at(double x, double y) const;
};
// Throws std::runtime_error naming the file when it cannot be read.
ByteRaster readByteRaster(const std::filesystem::path& tif);

// data_samples/monaco_osm/monaco.osm.pbf.
std::filesystem::path monacoExtract();
// An extract opened with GDAL's OSM driver and its default osmconf.ini
// (warnings about unclosed rings silenced); throws when it cannot be opened.
std::unique_ptr<GDALDataset> openExtract(const std::filesystem::path& osm);

} // namespace macchia::test
