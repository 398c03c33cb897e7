#pragma once
// `macchia build`: runs the stages of a scene and writes the DIR bundle.
#include "cache/stage_cache.hpp"
#include "classify/coast.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/sky_view.hpp"
#include "stages/texturing.hpp"
#include "town/buildings.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

struct StageRun {
  std::string name;
  double seconds = 0.0; // spent in this run
  bool reused = false;
  double computedSeconds = 0.0; // what computing it took (in an earlier run when reused)
  double peakRssMb = 0.0;       // the process's peak resident memory at the stage's end
};

// Where a build may stop (--until): after this stage, writing what it has.
enum class BuildUntil { Everything, Coast, Texture, Scatter, Town, Mesh };
// "coast", "texture", ...; nullopt for an unknown name.
std::optional<BuildUntil> buildUntilNamed(const std::string& name);
const char* buildUntilName(BuildUntil until);

// A tile of a tiled build (`build --tile`, docs/tiling.md): the whole
// island's stages come from the plan, cut to the tile's core, and its cover
// was scattered over core and halo and kept in the core.
struct TileStart {
  std::string id;
  Georeferenced geo; // cut to the core
  std::optional<Classification> classes;
  classify::Coast coast;
  std::optional<Scattering> scattered;
  SkyView sky;                           // the island's, cut to the core
  std::optional<Texturing::DeLit> delit; // the island's, cut to the core
  // The island's town (laid out by plan), the buildings that reach the tile:
  // all clear its cover, those whose centre is in `core` are its own.
  std::optional<std::vector<town::Building>> buildings;
  double coreX0 = 0, coreY0 = 0, coreX1 = 0, coreY1 = 0;
  bool inCore(double x, double y) const {
    return x >= coreX0 && x < coreX1 && y > coreY0 && y <= coreY1;
  }
  // What the mesh and the textures read: the core and a few cells more, so
  // that a mesh border, a normal or the image's bicubic at the core's edge
  // reads the island's cells, not the edge of a cut. The mesh is the island's
  // mesh tiles in the core (neighbours share their border vertices).
  Georeferenced wideGeo;
  std::optional<Classification> wideClasses;
  classify::Coast wideCoast;
  SkyView wideSky;
  std::optional<Texturing::DeLit> wideDelit;
  mesh::MeshSettings::IslandWindow meshWindow;
  std::string reportJson; // report.json "tile"
};

struct BuildOptions {
  // Progress of the named stage in [0, 1]; empty: silent.
  std::function<void(const std::string& stage, double fraction)> progress;
  // Where stage results are reused from and stored (disabled by default).
  cache::StageCache cache;
  // Replace DIR even when it is not a Macchia bundle (--force).
  bool force = false;
  // Plant inventories besides plants.gpkg ("csv", "geojson"); unset: both when
  // the scene has at most kInventoryAutoPlants high-cover plants, else none.
  std::optional<std::vector<std::string>> inventory;
  static constexpr std::size_t kInventoryAutoPlants = 500'000;
  // Stop after a stage: a partial bundle (report.json "partial"), which GIS
  // reads and the renderers refuse, naming what it lacks.
  BuildUntil until = BuildUntil::Everything;
  // Called with the island's results once its coast is reconstructed (plan
  // cuts each tile's input from them).
  std::function<void(const Georeferenced&, const std::optional<Classification>&,
                     const classify::Coast&)>
      atCoast;
  // Set: build this tile, not the scene's whole extent (the cache is not used:
  // its keys are the island's).
  const TileStart* tile = nullptr;
};

struct BuildResult {
  std::filesystem::path dir;
  std::vector<std::string> files; // relative to dir, in write order
  std::vector<StageRun> stages;
  std::vector<std::string> warnings; // also in report.json "warnings"
};

// Validates everything first (InputError before any output exists: `dir` must
// not hold any of the scene's inputs, and must be new, empty or a Macchia
// bundle), runs the stages, then swaps the new bundle in for `dir` at once.
BuildResult buildScene(const Scene& scene, const std::filesystem::path& dir,
                       const BuildOptions& options = {});

} // namespace macchia
