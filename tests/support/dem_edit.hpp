#pragma once
// Real DEMs read into memory, edited and written back as GeoTIFFs: the test
// cases of the nodata rule and the lakes are made from real data this way.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace macchia::test {

constexpr float kEditNodata = -9999.0f;

struct EditableDem {
  int w = 0, h = 0;
  std::vector<float> z; // the file's nodata as kEditNodata
  double gt[6] = {};
  std::string wkt;
  float& at(int c, int r) { return z[std::size_t(r) * std::size_t(w) + std::size_t(c)]; }
  float at(int c, int r) const { return z[std::size_t(r) * std::size_t(w) + std::size_t(c)]; }
  bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < w && r < h; }
  // The cell's size in metres (east-west, north-south), for lon/lat rasters too.
  double cellAreaM2() const;
  // Cells above `level` (the land a cut must give back), nodata never.
  std::size_t cellsAbove(float level) const;
  // The columns c0..c1-1, rows r0..r1-1 as a DEM of their own.
  EditableDem crop(int c0, int r0, int c1, int r1) const;
};

EditableDem readDem(const std::filesystem::path& file);
// Writes a Float32 GeoTIFF with `nodata` declared (none: std::nullopt).
std::filesystem::path writeDem(const EditableDem& d, const std::filesystem::path& file,
                               std::optional<float> nodata = kEditNodata);

// The sea (cells at or below `level`) as nodata, as clipped coastal DTMs ship it.
void cutSea(EditableDem& d, float level = 0.0f);
// Land within `cells` (8-connected steps) of the sea (cells at or below
// `level`) raised by a seeded 5..15 m: SRTM v4.1's shore pixels.
void raiseShore(EditableDem& d, int cells, float level, unsigned seed);
// A square of nodata, side n, its top-left corner at (c0, r0).
void punch(EditableDem& d, int c0, int r0, int n);

} // namespace macchia::test
