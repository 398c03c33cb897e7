#pragma once
// A synthetic island for scale work (issue 18): a seeded fBm island of a
// chosen land area with a synthetic class image painted in colours the
// template scene's own HSV rules read as each class, written as GeoTIFFs and
// a scene that reuses the template's classes, textures and species.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace macchia {

struct TestIslandOptions {
  double landKm2 = 250.0; // land above sea level, 0.01..100000
  double cellM = 40.0;    // DEM and image cell, 1..1000
  double gridShare = 0.5; // land / grid area (the sea around it)
  std::uint64_t seed = 1;
  double originLat = 38.0, originLon = 15.0; // the frame's origin (a Mediterranean latitude)
  // --share CLASS=F: the land share of the template's woodland, maquis, dry or
  // green grass class, in place of the noise's own (e.g. the sample's 21 %
  // maquis); the classes not named keep theirs, bare ground takes what is left.
  std::vector<std::pair<std::string, double>> shares;
};

struct TestIsland {
  std::filesystem::path scene; // DIR/scene.toml
  int width = 0, height = 0;   // grid cells
  double landKm2 = 0.0;        // measured
};

// Writes DIR/dem.tif, DIR/image.tif and DIR/scene.toml. `templateScene` must
// use method = "hsv" (its rules pick the colours). Throws InputError.
TestIsland makeTestIsland(const std::filesystem::path& templateScene,
                          const std::filesystem::path& dir, const TestIslandOptions& options);

} // namespace macchia
