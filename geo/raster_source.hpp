#pragma once
#include "geo/local_frame.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace macchia::geo {

// How a source raster is georeferenced when the file itself does not say
// (the scene's `crs` / `bounds_lonlat` keys). `what` names the scene key for
// error messages, e.g. "scene.toml dem".
struct SourceOptions {
  std::optional<std::string> crs;        // e.g. "EPSG:32636", for a file with none (world files)
  std::optional<std::string> assignCrs;  // replaces the file's own CRS (a wrong or datum-less one)
  std::optional<LonLatBox> boundsLonLat; // plain image: its outer corners
  std::optional<double> nodata;          // overrides the file's nodata value
  std::string what = "raster";
};

struct BandStats {
  double min = 0.0, max = 0.0;
  std::size_t valid = 0, nodata = 0;
  std::optional<double> nodataValue;
  // Over 2^26 pixels the statistics come from an evenly spread sample of at
  // most 4096 x 4096 pixels (counts scaled to the whole band).
  bool approximate = false;
};

// An opened georeferenced raster (one file, or a seamless mosaic of several
// tiles in one CRS). GDAL stays inside the .cpp; this type speaks in numbers.
class RasterSource {
public:
  // Opens and validates: the file exists and opens, it has georeferencing and a
  // CRS (or `options` supply them). Throws InputError naming the file otherwise.
  static RasterSource open(const std::string& path, const SourceOptions& options = {});
  // Several tiles mosaicked into one virtual raster with GDAL (no seam, no gap
  // where tiles share an edge row/column); all tiles must share one CRS.
  static RasterSource mosaic(const std::vector<std::string>& paths,
                             const SourceOptions& options = {});

  RasterSource(RasterSource&&) noexcept;
  RasterSource& operator=(RasterSource&&) noexcept;
  ~RasterSource();

  const std::vector<std::string>& paths() const;
  std::string driver() const;
  int width() const;
  int height() const;
  int bandCount() const;
  std::string dataType(int band = 1) const; // GDAL name: Byte, Int16, Float32, ...
  bool isByte(int band = 1) const;
  std::string bandDescription(int band) const; // "" when the file names none
  std::string crsName() const;
  std::optional<int> epsg() const;
  std::string crsWkt() const;
  bool crsIsGeographic() const;
  // The CRS names no datum (only an ellipsoid, or "unknown"): PROJ can then
  // apply no datum shift to WGS 84, and WGS 84 data laid over it is off by
  // the datum's shift (tens to hundreds of metres).
  bool crsLacksDatum() const;
  std::string datumName() const;
  // GDAL geotransform (corner convention): x = gt0 + col*gt1 + row*gt2, ...
  std::array<double, 6> geoTransform() const;
  // Bounds in WGS 84 lon/lat (GDAL's TransformBounds over a densified edge).
  LonLatBox boundsLonLat() const;
  // Pixel size in metres (x, y) near the raster centre.
  std::array<double, 2> pixelSizeMeters() const;
  std::optional<double> nodata(int band = 1) const;
  // Statistics over every pixel of a band (nodata and NaN excluded); of a
  // sample for rasters over 2^26 pixels (a VRT can claim 10^12).
  BandStats stats(int band = 1) const;
  // The value of the pixel that contains lon/lat (nearest, no interpolation),
  // or nullopt when outside. For tests and `info`.
  std::optional<double> valueAt(double lon, double lat, int band = 1) const;
  // Whether any pixel inside a lon/lat box holds data (not nodata, not NaN).
  // Reads the window at up to 2048² samples: a cheap check before real work.
  bool hasDataIn(const LonLatBox& box, int band = 1) const;
  // Native-CRS coordinates of WGS84 lon/lat.
  std::array<double, 2> fromLonLat(double lon, double lat) const;
  std::array<double, 2> toLonLat(double x, double y) const;

  // An in-memory copy of source pixels [x0, x0 + w) x [y0, y0 + h) of `bands`
  // (numbered 1.. in the copy) at outW x outH pixels, read by GDAL at that
  // resolution: through the file's overviews where it has them, averaging
  // (nearest: picking) otherwise, nodata honoured. The cost follows the output
  // size, not the file's. Byte bands stay Byte, others become Float32.
  RasterSource decimatedWindow(int x0, int y0, int w, int h, int outW, int outH,
                               const std::vector<int>& bands, bool nearest) const;

  // The whole band read at most `maxSide` pixels a side (nearest: the
  // values as they are), NaN at nodata: a cheap look at a raster's values.
  // Returns the values row by row and their width.
  std::pair<std::vector<float>, int> look(int band, int maxSide) const;
  // The dataset's metadata (the default domain and IMAGERY's), then band 1's,
  // as KEY=VALUE pairs in GDAL's order.
  std::vector<std::pair<std::string, std::string>> metadata() const;

  // For the warper: the GDALDatasetH behind this source.
  void* gdalHandle() const;

private:
  struct Impl;
  explicit RasterSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The other files GDAL reads for the raster at `path` (a VRT's sources, a
// world file, a .prj), sorted; empty when GDAL cannot open it. Stage keys hash
// them, so editing a VRT's tile or a world file changes the key.
std::vector<std::string> rasterSideFiles(const std::string& path);

// GDAL is registered once per process, quietly (its errors become our InputErrors).
void initGdal();

} // namespace macchia::geo
