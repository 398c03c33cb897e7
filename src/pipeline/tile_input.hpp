#pragma once
// One tile's share of the island (issue 38, docs/tiling.md): the whole-island
// stages' results (the georeferenced DEM after its holes, the classes, the
// coast) cut to the tile's halo window. `plan` writes one per tile while it
// holds the island; `build --tile` reads its own, so a task holds its window,
// never the island.
#include "classify/coast.hpp"
#include "pipeline/tile_plan.hpp"
#include "scatter/plants.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/texturing.hpp"
#include "town/buildings.hpp"

#include <filesystem>
#include <optional>

namespace macchia {

struct TileInput {
  std::string id;
  geo::GridSpec island; // the island's DEM grid
  double regionM = 0;
  RegionWindow core, halo; // on the island's region grid
  // Cut to the halo's extent and a margin of DEM cells (never past the island).
  Georeferenced geo;
  std::optional<Classification> classes;
  classify::Coast coast;
  // The island's sky view (its horizons reach 1.5 km: more than a halo),
  // on geo's DEM cells.
  geo::Grid<std::uint8_t> skyView;
  // The island's town (laid out once by plan: its districts, streets and
  // overlaps are the island's), the buildings whose footprints reach the cut.
  bool town = false;
  std::vector<town::Building> buildings;
  // The island's de-lit image (its acquisition sun's shadows reach 6 km, its
  // sun is at the island's centre), on geo's DEM cells; none when the scene
  // de-lights nothing.
  std::optional<Texturing::DeLit> delit;

  // The island's region grid, and the tile's windows of it.
  scatter::RegionGrid islandRegions() const;
  scatter::RegionGrid haloRegions() const;
  scatter::RegionGrid coreRegions() const;
};

// The cells of every grid a tile reads beyond its halo: what bilinear samples
// and the 3 x 3 slope at the halo's edge touch.
constexpr int kTileMarginCells = 3;

// The island's results cut to `m` and `marginCells` DEM cells around it, each
// grid to the cells of its own spacing that cover that (its corner is the
// island's, moved by whole cells). The vectors are kept where they reach in.
Georeferenced cutGeoreferenced(const Georeferenced& geo, const WindowM& m, int marginCells);
Classification cutClassification(const Classification& c, const WindowM& m, double marginM);
classify::Coast cutCoast(const classify::Coast& c, const WindowM& m, double marginM);
geo::Grid<std::uint8_t> cutBytes(const geo::Grid<std::uint8_t>& g, const WindowM& m,
                                 double marginM);

// The tile's input from the island's results (the halo and its margin).
TileInput cutTileInput(const std::string& id, const geo::GridSpec& island, double regionM,
                       const RegionWindow& core, const RegionWindow& halo, const Georeferenced& geo,
                       const std::optional<Classification>& classes, const classify::Coast& coast,
                       const geo::Grid<std::uint8_t>& skyView,
                       const std::vector<town::Building>* buildings,
                       const std::optional<Texturing::DeLit>& delit);
// The island's de-lit image cut as the DEM is.
std::optional<Texturing::DeLit> cutDeLit(const std::optional<Texturing::DeLit>& d, const WindowM& m,
                                         double marginM);

// JOB/tiles/ID/input.bin, written atomically. Only this build of Macchia reads
// it back (the code's hash is in the header: another build asks for a new plan).
// Returns the key of its bytes (plan.json "input_key").
std::uint64_t writeTileInput(const std::filesystem::path& path, const TileInput& in);
// Throws InputError naming the file and what is wrong; `key` set: also when
// its bytes are not those the plan wrote (plan.json "input_key").
TileInput readTileInput(const std::filesystem::path& path, const ClassifyOptions& classify,
                        std::optional<std::uint64_t> key = std::nullopt);

} // namespace macchia
