#pragma once
// Inside bundle/: what a BundleReader reads its parts from, and the readers
// of a bundle's files that a single bundle and a merged island share
// (bundle.cpp, merged_bundle.cpp).
#include "bundle/bundle.hpp"
#include "scatter/cover_files.hpp"

#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace macchia::bundle {

namespace detail {

// A bundle whose cover and terrain a reader draws from: the bundle itself, or
// one tile of a merged island (its core's regions on the island's grid).
struct Part {
  std::filesystem::path dir;
  int col0 = 0, row0 = 0, cols = 0, rows = 0; // its regions on the reader's grid
  // Its DEM grid's cells on the reader's (terrain UVs span its own maps).
  int demCol0 = 0, demRow0 = 0, demWidth = 0, demHeight = 0;
  std::unique_ptr<scatter::RegionFile> grass, plants;
  int localRegion(const scatter::RegionGrid& g, int region) const {
    return (region / g.cols - row0) * cols + (region % g.cols - col0);
  }
};

std::filesystem::path need(const std::filesystem::path& dir, const std::string& name);
nlohmann::json readReport(const std::filesystem::path& dir);
// report.json light: the moment, the sun and the air.
void readLight(const nlohmann::json& report, const std::filesystem::path& dir, SceneBundle& b);
// report.json splat: the ground textures and the detail tint; with `maps`, the
// splat and colour maps too.
void readSplat(const nlohmann::json& report, const std::filesystem::path& dir, SceneBundle& b,
               bool maps);
std::vector<SpeciesInfo> readSpecies(const std::filesystem::path& file);
// water_mask (a GeoTIFF, or a merged island's VRT) with report.json water.lakes.
void readWater(const nlohmann::json& report, const std::filesystem::path& reportPath,
               const std::filesystem::path& mask, SceneBundle& b);
void readSkyView(const std::filesystem::path& file, SceneBundle& b);
// terrain.glb's tiles, every LOD.
std::vector<TileData> readTerrainGlb(const std::filesystem::path& file);

} // namespace detail

struct BundleReader::Files {
  std::once_flag tilesOnce, grassOnce, coverOnce;
  std::vector<TileData> tiles;
  scatter::GrassField grass; // whole, for loadBundle
  std::vector<detail::Part> parts;
  std::vector<int> regionPart;   // merged: the part holding each region (-1: none)
  bool merged = false;           // parts are a merged island's tiles
  std::vector<int> grassSpecies; // grass.bin's grass index -> species index
  const detail::Part* partOf(int region) const {
    if (!merged) return parts.empty() ? nullptr : &parts[0];
    if (region < 0 || std::size_t(region) >= regionPart.size() ||
        regionPart[std::size_t(region)] < 0)
      return nullptr;
    return &parts[std::size_t(regionPart[std::size_t(region)])];
  }
};

} // namespace macchia::bundle
