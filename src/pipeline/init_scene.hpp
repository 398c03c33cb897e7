#pragma once
// `macchia init`: a first scene for a place from its inputs alone. The
// inputs' metadata and a decimated look at their values decide the few keys a
// scene needs beyond the preset (the frame and its cell, the DEM's sea
// convention, the image's range, sensor and time, the land-cover codes and
// the classification), each with a one-line reason; nothing here depends on
// the machine it runs on.
#include "geo/local_frame.hpp"

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

struct InitRequest {
  std::vector<std::filesystem::path> dems; // one file, or tiles of one mosaic
  std::optional<std::filesystem::path> image;
  std::optional<std::filesystem::path> landcover;
  std::optional<std::filesystem::path> osm; // an OpenStreetMap extract
  std::string name;
  std::filesystem::path dir; // where scene.toml goes: its paths start there
};

// What the look at the DEM found.
enum class SeaConvention { AtZero, AsNodata, TopoBathymetric, None };

struct DemLook {
  std::string crs;
  int width = 0, height = 0;
  std::array<double, 2> pixelM{};
  geo::LonLatBox box;
  double minM = 0, maxM = 0;
  double nodataShare = 0;  // of the looked cells
  double borderNodata = 0; // share of nodata cells connected to the raster's edge
  double zeroShare = 0;    // cells exactly 0
  double belowShare = 0;   // cells under -2 m
  double landShare = 0;    // valid cells above 0
  SeaConvention sea = SeaConvention::None;
};

struct ImageLook {
  std::string crs, dataType;
  int width = 0, height = 0, bands = 0;
  std::array<double, 2> pixelM{};
  geo::LonLatBox box;
  std::optional<std::array<double, 2>> valueRange; // for non-8-bit data
  std::string sensor;                              // "" unknown
  std::optional<std::array<double, 3>> wavelengthsNm;
  std::optional<std::string> acquired;                 // ISO 8601 with a zone
  std::string acquiredWhy;                             // where it came from, or why there is none
  std::vector<std::pair<std::string, int>> extraBands; // band descriptions we know
  std::array<int, 3> rgb{1, 2, 3};
};

struct LandcoverLook {
  std::string crs;
  std::array<double, 2> pixelM{};
  geo::LonLatBox box;
  std::string codes; // "corine", "corine-index", "worldcover"
  std::string codesWhy;
  std::size_t distinct = 0;
};

struct InitPlan {
  DemLook dem;
  std::optional<ImageLook> image;
  std::optional<LandcoverLook> landcover;
  geo::LonLatBox extent;
  double cellM = 0;
  std::string sceneText; // scene.toml
  // The decisions and what a user should know, in the scene's own words.
  std::vector<std::string> said, warnings;
};

// Inspects the inputs and writes the scene text. Throws InputError for an
// input that does not open, has no CRS, holds no data, or does not overlap
// the others (naming both boxes).
InitPlan planInit(const InitRequest& request);

// The DEM's convention from a look at its values (NaN = nodata) on a grid of
// `width` columns: exposed for tests and the fuzz target.
DemLook lookAtDem(const std::vector<float>& values, int width);

// The land-cover codes family from the values a map holds ("" when none fits).
std::string guessLandcoverCodes(const std::vector<float>& values, std::string& why);

} // namespace macchia
