// `macchia plan SCENE -o JOB [--tile-km K]`: the first step of a tiled build
// (issue 38, docs/tiling.md): the stages that need the whole island, once, into
// JOB/global (the sea decided once), and JOB/plan.json, the tile grid with each
// tile's core, halo and estimate.
#include "app/commands.hpp"
#include "app/progress_line.hpp"
#include "cache/hasher.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/geotiff.hpp"
#include "pipeline/build.hpp"
#include "pipeline/build_estimate.hpp"
#include "pipeline/tile_input.hpp"
#include "pipeline/tile_plan.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/osm_buildings.hpp"
#include "stages/sky_view.hpp"
#include "stages/texturing.hpp"
#include "stages/town.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace macchia::app {

namespace {

using json = nlohmann::ordered_json;

json windowJson(const geo::GridSpec& island, double regionM, const RegionWindow& w) {
  const WindowM m = windowMetres(island, regionM, w);
  return {{"regions", {w.col0, w.row0, w.cols, w.rows}}, {"extent_m", {m.x0, m.y0, m.x1, m.y1}}};
}

json estimateJson(const BuildEstimate& e) {
  return {{"dem_cells", e.demCells},
          {"land_km2", std::round(e.landKm2 * 1e4) / 1e4},
          {"high_cover_plants", e.highCoverPlants},
          {"grass_instances", e.grassInstances},
          {"memory_mb", std::llround(e.memoryBytes / 1048576.0)},
          {"seconds", std::round(e.seconds * 10) / 10}};
}

// JOB may be new, empty, or a plan this command wrote (replaced).
void checkJobFolder(const fs::path& job) {
  std::error_code ec;
  if (!fs::exists(job, ec)) return;
  if (!fs::is_directory(job, ec))
    throw InputError("plan -o: " + job.string() + " exists and is not a folder");
  if (fs::is_empty(job, ec)) return;
  // A plan that stopped before its plan.json holds only what plan writes.
  bool ours = true;
  for (const auto& e : fs::directory_iterator(job, ec)) {
    const std::string n = e.path().filename().string();
    ours = ours && (n == "global" || n == "inputs" || n == "plan.json.tmp");
  }
  if (ours) return;
  bool plan = false;
  if (fs::is_regular_file(job / "plan.json", ec)) try {
      const std::string text =
          geo::readRegularFile((job / "plan.json").string(), 1u << 30, "plan -o");
      plan = nlohmann::json::parse(text).value("format", "") == "macchia-plan";
    } catch (const std::exception&) {
      plan = false;
    }
  if (!plan)
    throw InputError("plan -o: " + job.string() +
                     " is neither empty nor a plan (no plan.json of macchia plan); give a new "
                     "folder");
}

} // namespace

void addPlanCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "plan", "Plan a tiled build: the whole-island stages once into JOB/global (DEM, classes, "
              "sea, coast) and JOB/plan.json, the tile grid with each tile's core, halo and "
              "estimate (docs/tiling.md)");
  auto scenePath = std::make_shared<std::string>();
  auto job = std::make_shared<std::string>();
  auto tileKm = std::make_shared<double>(8.0);
  auto quiet = std::make_shared<bool>(false);
  auto noCache = std::make_shared<bool>(false);
  auto cacheDir = std::make_shared<std::string>();
  cmd->add_option("SCENE", *scenePath, "Scene file (TOML)")->required();
  cmd->add_option("-o,--output", *job, "The job folder: global/ and plan.json")->required();
  cmd->add_option("--tile-km", *tileKm,
                  "A tile's side in km, 0.5..1000, rounded to whole mesh tiles (default 8)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress or summary");
  cmd->add_flag("--no-cache", *noCache, "Recompute every stage and store nothing");
  cmd->add_option("--cache-dir", *cacheDir, "Stage cache folder (as for build)");
  cmd->callback([=, &exitCode] {
    const fs::path dir(*job);
    checkJobFolder(dir);
    const Scene scene = loadScene(*scenePath);
    const Georeferencer georeferencer(scene.georeference);
    const GeorefPlan& plan = georeferencer.plan();
    const geo::GridSpec& island = plan.demGrid;
    // The mesh tiles as the mesher makes them.
    const TileGrid grid =
        planTileGrid(island, scene.scatter.regionM, meshTileM(scene.mesh, island.cellM), *tileKm);

    // The whole island's stages, once.
    ProgressLine line;
    BuildOptions options;
    options.until = BuildUntil::Coast;
    if (!*noCache)
      options.cache =
          cacheDir->empty() ? cache::StageCache::defaultLocation() : cache::StageCache(*cacheDir);
    if (!*quiet) options.progress = [&line](const std::string& s, double f) { line.update(s, f); };
    fs::create_directories(dir);
    // An older plan goes first: never a plan over another plan's global pass.
    fs::remove(dir / "plan.json");
    fs::remove_all(dir / "inputs");
    fs::create_directories(dir / "inputs");
    // Each tile's share of the island's results, cut while the island is in
    // memory: a task reads its own and nothing else.
    std::vector<std::uint64_t> inputKeys;
    std::optional<Town> town;
    options.atCoast = [&](const Georeferenced& geo, const std::optional<Classification>& classes,
                          const classify::Coast& coast) {
      if (!(geo.elevationM.spec() == island))
        throw std::logic_error("plan: the global pass is not on the island's grid");
      // The sky view is the island's: a cell's horizon reaches beyond a halo.
      if (!*quiet) line.update("sky", 0.0);
      const SkyView sky = computeSkyView(geo);
      // And the de-lit image: its sun's shadows reach 6 km, its sun is the
      // island's centre's.
      const std::optional<Texturing::DeLit> delit =
          scene.texturing.textures.empty() ? std::nullopt
                                           : deLitImage(scene.texturing, geo, classes, coast, sky);
      // So is the town: its districts, streets and overlaps span tiles. It
      // leaves OpenStreetMap's buildings their districts, as a build does.
      if (classes && scene.town.enabled) {
        if (!*quiet) line.update("town", 0.0);
        std::optional<OsmBuildings> osm;
        if (geo.osm && !geo.osm->buildings.empty() && scene.classify.osm &&
            scene.classify.osm->buildings)
          osm = osmBuildings(*geo.osm, scene.town, geo.elevationM.spec().cellM);
        town = layOutTown(scene.town, geo.elevationM, *classes, coast.wet(), &coast,
                          osm ? &osm->footprints : nullptr);
      }
      for (const PlannedTile& t : grid.tiles) {
        if (!*quiet) line.update("tile inputs", double(inputKeys.size()) / grid.tiles.size());
        inputKeys.push_back(writeTileInput(dir / "inputs" / (t.id + ".bin"),
                                           cutTileInput(t.id, island, grid.regionM, t.core, t.halo,
                                                        geo, classes, coast, sky.open,
                                                        town ? &town->buildings : nullptr, delit)));
      }
    };
    const BuildResult global = buildScene(scene, dir / "global", options);
    line.done();
    if (inputKeys.size() != grid.tiles.size())
      throw std::logic_error("plan: the global pass wrote no tile inputs");

    // Land per tile from the one sea mask.
    const geo::Grid<float> sea =
        geo::readLocalGeoTiff((dir / "global" / "sea_mask.tif").string(), plan.frame);
    if (sea.spec().width != island.width || sea.spec().height != island.height)
      throw std::logic_error("plan: global/sea_mask.tif is not on the island's grid");
    std::size_t islandLand = 0;
    for (const float v : sea.values())
      islandLand += v == 0.0f;
    // The cells whose centres lie in a window: the cores share none.
    auto cellsIn = [&](const RegionWindow& w, std::size_t& land) {
      const WindowM m = windowMetres(island, grid.regionM, w);
      auto first = [](double d, int n) { return std::clamp(int(std::ceil(d - 0.5)), 0, n); };
      const int c0 = first((m.x0 - island.xMinM) / island.cellM, island.width),
                c1 = first((m.x1 - island.xMinM) / island.cellM, island.width);
      const int r0 = first((island.yMaxM - m.y1) / island.cellM, island.height),
                r1 = first((island.yMaxM - m.y0) / island.cellM, island.height);
      land = 0;
      for (int r = r0; r < r1; ++r)
        for (int c = c0; c < c1; ++c)
          land += sea(c, r) == 0.0f;
      return std::size_t(std::max(0, c1 - c0)) * std::size_t(std::max(0, r1 - r0));
    };

    std::error_code ec;
    const BuildEstimate whole = estimateBuild(scene, plan);
    const double cells = double(island.width) * double(island.height);
    json tiles = json::array();
    std::size_t coreLand = 0, corePlants = 0, taskPlants = 0, taskCells = 0;
    const std::string sceneAbs = fs::weakly_canonical(fs::absolute(*scenePath), ec).string();
    const std::string jobAbs = fs::absolute(dir).lexically_normal().string();
    for (std::size_t k = 0; k < grid.tiles.size(); ++k) {
      const PlannedTile& t = grid.tiles[k];
      std::size_t land = 0, haloLand = 0;
      const std::size_t coreCells = cellsIn(t.core, land), haloCells = cellsIn(t.halo, haloLand);
      const double landShare = islandLand ? double(haloLand) / double(islandLand) : 0.0;
      const BuildEstimate task =
          estimatePart(scene, plan, whole, double(haloCells) / cells, landShare);
      // The limits hold per task: a tile's build is a build.
      if (task.highCoverPlants > scene.scatter.maxPlants)
        throw InputError("plan: tile " + t.id + " would ask for about " +
                         std::to_string(task.highCoverPlants) +
                         " high-cover plants, over scatter.max_plants = " +
                         std::to_string(scene.scatter.maxPlants) + "; lower --tile-km");
      const BuildEstimate core = estimatePart(scene, plan, whole, double(coreCells) / cells,
                                              islandLand ? double(land) / double(islandLand) : 0.0);
      coreLand += land;
      corePlants += core.highCoverPlants;
      taskPlants += task.highCoverPlants;
      taskCells += haloCells;
      tiles.push_back({{"id", t.id},
                       {"col", t.col},
                       {"row", t.row},
                       {"core", windowJson(island, grid.regionM, t.core)},
                       {"halo", windowJson(island, grid.regionM, t.halo)},
                       {"core_land_km2",
                        std::round(double(land) * island.cellM * island.cellM / 1e6 * 1e4) / 1e4},
                       {"estimate", estimateJson(task)},
                       {"input", "inputs/" + t.id + ".bin"},
                       {"input_key", cache::hex(inputKeys[k])},
                       {"dir", "tiles/" + t.id},
                       {"command",
                        {"build", sceneAbs, "--tile", t.id, "--plan", jobAbs, "-o",
                         jobAbs + "/tiles/" + t.id}}});
    }
    json j = {{"format", "macchia-plan"},
              {"version", 2},
              {"scene", fs::weakly_canonical(fs::absolute(*scenePath), ec).string()},
              {"frame",
               {{"crs", plan.frame.crsName()},
                {"origin_lat", plan.frame.originLat()},
                {"origin_lon", plan.frame.originLon()},
                {"cell_m", island.cellM},
                {"width", island.width},
                {"height", island.height},
                {"x_min_m", island.xMinM},
                {"y_max_m", island.yMaxM}}},
              {"grids",
               {{"region_m", grid.regionM},
                {"mesh_tile_m", grid.meshTileM},
                {"island_regions", {grid.islandCols, grid.islandRows}}}},
              {"tile",
               {{"regions", grid.tileRegions},
                {"side_m", grid.tileRegions * grid.regionM},
                {"cols", grid.cols},
                {"rows", grid.rows}}},
              // docs/tiling.md: what each layer's halo is, and what is not yet local.
              {"halo",
               {{"regions_east_west", grid.halo.cols},
                {"regions_north_south", grid.halo.rows},
                {"exact", {"grass", "collision scatter", "mesh"}},
                {"exact_as_measured", {"survival"}},
                {"island_wide", {"sky view", "de-lit image", "town"}},
                {"not_yet_local", {"crop rows"}}}},
              {"global", {{"dir", "global"}, {"files", global.files}}},
              // The island's town, laid out here: the tiles draw its buildings.
              {"town", town ? nlohmann::ordered_json{{"buildings", town->buildings.size()},
                                                     {"districts", town->districts},
                                                     {"blocks", town->blocks},
                                                     {"lots", town->lots},
                                                     {"dropped_overlapping", town->overlapping},
                                                     {"dropped_on_osm", town->onOsm}}
                            : nlohmann::ordered_json(nullptr)},
              {"island",
               {{"land_km2",
                 std::round(double(islandLand) * island.cellM * island.cellM / 1e6 * 1e4) / 1e4},
                {"estimate", estimateJson(whole)},
                // The work the tasks do over the island's: the halos' share on top.
                {"tasks_over_island",
                 {{"dem_cells", std::round(double(taskCells) / cells * 1000) / 1000},
                  {"high_cover_plants",
                   corePlants ? std::round(double(taskPlants) / double(corePlants) * 1000) / 1000
                              : 1.0}}}}},
              {"tiles", tiles}};
    if (coreLand != islandLand)
      throw std::logic_error("plan: the tiles' cores do not cover the island's land once");
    const std::string text = j.dump(1) + "\n";
    const fs::path tmp = dir / "plan.json.tmp";
    geo::writeWholeFile(tmp.string(), text.data(), text.size());
    fs::rename(tmp, dir / "plan.json");
    if (!*quiet) {
      std::printf("planned %s: %d x %d tiles of %.3g km (%d regions) over %d x %d regions, halo %d "
                  "regions east-west and %d north-south; about %zu high-cover plants in the "
                  "cores\n",
                  scene.name.c_str(), grid.cols, grid.rows, grid.tileRegions * grid.regionM / 1000,
                  grid.tileRegions, grid.islandCols, grid.islandRows, grid.halo.cols,
                  grid.halo.rows, corePlants);
      std::printf("  %s\n  %s\n", (dir / "plan.json").string().c_str(),
                  (dir / "global/").string().c_str());
    }
    exitCode = 0;
  });
}

} // namespace macchia::app
