#pragma once
// The built scene as the renderer needs it, read from a DIR bundle: the
// renderer draws what the pipeline produced and computes none of it.
#include "bundle/water_surfaces.hpp"
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"
#include "geo/solar.hpp"
#include "geo/terrain_surface.hpp"
#include "io/image_file.hpp"
#include "scatter/cover_files.hpp"
#include "scatter/plants.hpp"
#include "town/buildings.hpp"
#include "town/footprints.hpp"
#include "town/roads.hpp"

#include <array>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace macchia::bundle {

struct TileLodData {
  double errorBoundM = 1.0;
  std::vector<float> vertices; // x, y, z, nx, ny, nz, u, v (local metres, z up)
  std::vector<std::uint32_t> indices;
};

struct TileData {
  int col = 0, row = 0;
  std::array<float, 3> boxMin{}, boxMax{};
  std::vector<TileLodData> lods; // finest first
};

struct GroundTexture {
  std::string name;
  double tileM = 4.0;
  io::Image8 image; // RGB
};

struct SpeciesInfo {
  scatter::SpeciesDef def; // name, kind, heights, radius, colour
  std::string model;       // model archetype, or "grass"
};

class BundleReader;

struct SceneBundle {
  std::filesystem::path dir;
  geo::LocalFrame frame = geo::LocalFrame::enu(0, 0);
  geo::GridSpec grid;
  double seaLevelM = 0.5;
  // The scene's moment and its sun at the grid's centre (report.json light);
  // none when the scene names no moment.
  std::optional<geo::UtcTime> lightMoment;
  std::optional<geo::SunPosition> sun;
  double visibilityM = 40000; // report.json light.visibility_km: the air's haze
  geo::LonLat centreLonLat() const;
  std::vector<TileData> tiles;
  std::vector<GroundTexture> textures;
  double detailTint = 0; // report.json splat.detail_tint: near detail scaled to the colour map
  std::vector<io::Image8> splatMaps; // RGBA; texture k: map k / 4, channel k % 4
  io::Image8 colourMap;              // RGB
  geo::Grid<float> elevationM;       // the DEM grid
  geo::Grid<float> shoreDistanceM;   // > 0 on land, < 0 at sea
  // Water on the DEM grid: 0 land, 1 sea, k + 2 lake k (water_mask.tif; in
  // older bundles, the sea from the shore distance), each lake's level
  // (report.json water.lakes) and surface.
  geo::Grid<std::uint16_t> waterMask;
  std::vector<double> lakeLevelsM;
  std::vector<WaterSurface> lakes;
  geo::Grid<std::uint8_t> skyView; // sky_view.tif (255 = the whole sky); empty in older bundles
  // Terrain cover, when the scene has species.
  std::vector<SpeciesInfo> species;
  scatter::GrassField grass;
  std::vector<scatter::PlacedPlant> plants; // region by region (plants.bin order)
  // openBundle: grass and plants stay on disk, read region by region from here
  // (grass and plants above are empty).
  std::shared_ptr<const BundleReader> cover;
  // The town, when the scene has one (buildings.bin; older bundles have none).
  std::vector<town::Building> buildings;
  // OpenStreetMap's buildings with their meshes (footprints.bin), when the scene has an extract.
  std::vector<town::Footprint> footprints;
  // OpenStreetMap's streets and paths with their meshes (roads.bin).
  std::vector<town::Road> roads;
  std::size_t triangles(int lod) const;
  // The drawn terrain (LOD 0 of the tiles, over the DEM where no tile is), with
  // the shore distance as its sea test: what cameras and walks stand on. Built
  // on first use; a copy or a move builds its own.
  const geo::TerrainSurface& surface() const;

private:
  struct SurfaceCache {
    SurfaceCache() = default;
    SurfaceCache(const SurfaceCache&) {}
    SurfaceCache& operator=(const SurfaceCache&) {
      surface.reset();
      return *this;
    }
    std::mutex mutex;
    std::unique_ptr<geo::MeshSurface> surface;
  };
  mutable SurfaceCache surface_;
};

// A merged island's index (`macchia merge`, docs/tiling.md): its tiles'
// bundles, each with its core's regions on the island's grid. A bundle
// directory holding it is read as one island from the tiles' own files.
inline constexpr const char* kMergedIndexFile = "bundle.json";
inline constexpr const char* kMergedIndexFormat = "macchia-merged-bundle";
inline constexpr int kMergedIndexVersion = 1;

// A bundle read region by region — a region is a scatter.region_m square of
// the DEM grid, and a terrain tile covers whole regions — so that a viewer can
// page in what is near and drop what is far. The constructor reads the index
// (report.json, species.json), the grids and the textures; tiles, grass and
// plants are read on first request. Copies share what was read; thread-safe.
class BundleReader {
public:
  explicit BundleReader(const std::filesystem::path& dir);
  // Everything but tiles, grass and plants.
  const SceneBundle& header() const { return header_; }
  const scatter::RegionGrid& regions() const { return regions_; }
  bool hasCover() const;
  const std::vector<TileData>& terrainTiles() const;
  std::optional<TileData> terrainTile(int col, int row) const;
  // A region's cover, read from grass.bin / plants.bin on each call (pread:
  // nothing else of the file is read or kept).
  std::vector<scatter::GrassInstance> grass(int region) const;
  std::vector<scatter::PlacedPlant> plants(int region) const;
  // grass.bin's grass index -> species index (into header().species).
  const std::vector<int>& grassSpecies() const;
  // Every grass instance at once (loadBundle).
  const scatter::GrassField& grassField() const;

private:
  // DIR/bundle.json: a merged island (merged_bundle.cpp).
  void openMerged(const std::filesystem::path& dir);
  friend SceneBundle loadBundle(const std::filesystem::path& dir);
  friend SceneBundle openBundle(const std::filesystem::path& dir);
  void openCover() const;
  struct Files;
  SceneBundle header_;
  double regionM_ = 128.0;
  scatter::RegionGrid regions_;
  std::shared_ptr<Files> files_;
};

// The whole bundle at once: DIR's report.json, terrain.glb, the splat and
// colour maps, textures/, dem_local.tif, shore_distance.tif and the cover.
// Throws InputError naming a missing or broken file.
SceneBundle loadBundle(const std::filesystem::path& dir);

// The same but the cover: grass and plants stay on disk and the renderer pages
// them in by distance through `cover` (what render, walk and the viewer use:
// an island's 30 M instances are never all in memory).
SceneBundle openBundle(const std::filesystem::path& dir);

} // namespace macchia::bundle
