#include "pipeline/tile_build.hpp"

#include "cache/hasher.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "io/json_file.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/code_hash.hpp"
#include "pipeline/stage_keys.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace macchia {

std::optional<Scattering> scatterTile(const Scene& scene, const TileInput& in) {
  const scatter::RegionGrid halo = in.haloRegions(), core = in.coreRegions();
  return scatterCover(scene.scatter, in.geo, in.classes, in.coast, &halo, &core);
}

TileStart tileStart(const Scene& scene, const TileInput& in) {
  TileStart t;
  t.id = in.id;
  t.scattered = scatterTile(scene, in);
  const WindowM core = windowMetres(in.island, in.regionM, in.core);
  t.geo = cutGeoreferenced(in.geo, core, 0);
  // OSM's shapes as the input holds them (reaching the halo): a building or
  // street just beyond the core still clears the core's plants. Each is drawn
  // by the tile that holds its centre.
  if (t.geo.osm && in.geo.osm) {
    geo::Grid<float> landuse = std::move(t.geo.osm->landuse);
    t.geo.osm = in.geo.osm;
    t.geo.osm->landuse = std::move(landuse);
  }
  t.sky.open = cutBytes(in.skyView, core, 0);
  t.delit = cutDeLit(in.delit, core, 0);
  if (in.town) t.buildings = in.buildings;
  t.coreX0 = core.x0, t.coreY0 = core.y0, t.coreX1 = core.x1, t.coreY1 = core.y1;
  if (in.classes) t.classes = cutClassification(*in.classes, core, 0);
  t.coast = cutCoast(in.coast, core, 0);
  // The mesh and the textures: from the core and its margin. The mesh is the
  // island's mesh tiles in the core (the core begins on one: a tile is whole
  // mesh tiles).
  const double marginM = kTileMarginCells * in.island.cellM;
  t.wideGeo = cutGeoreferenced(in.geo, core, kTileMarginCells);
  if (in.classes) t.wideClasses = cutClassification(*in.classes, core, marginM);
  t.wideCoast = cutCoast(in.coast, core, marginM);
  t.wideSky.open = cutBytes(in.skyView, core, marginM);
  t.wideDelit = cutDeLit(in.delit, core, marginM);
  const int meshRegions =
      std::max(1, int(std::lround(meshTileM(scene.mesh, in.island.cellM) / in.regionM)));
  const scatter::RegionGrid island = in.islandRegions();
  const auto onMeshTiles = [&](int first, int count, int all) {
    return first % meshRegions == 0 && ((first + count) % meshRegions == 0 || first + count == all);
  };
  if (!onMeshTiles(in.core.col0, in.core.cols, island.islandCols) ||
      !onMeshTiles(in.core.row0, in.core.rows, island.islandRows))
    throw InputError("build --tile: tile " + in.id +
                     ": its core is not whole mesh tiles of the island (mesh.tile_m changed since "
                     "the plan? plan it again)");
  t.meshWindow.island = in.island;
  t.meshWindow.uvGrid = t.geo.elevationM.spec();
  t.meshWindow.tileCol0 = in.core.col0 / meshRegions;
  t.meshWindow.tileRow0 = in.core.row0 / meshRegions;
  t.meshWindow.tileCols = (in.core.cols + meshRegions - 1) / meshRegions;
  t.meshWindow.tileRows = (in.core.rows + meshRegions - 1) / meshRegions;
  const WindowM halo = windowMetres(in.island, in.regionM, in.halo);
  const scatter::RegionGrid regions = in.coreRegions();
  t.reportJson = nlohmann::ordered_json{
      {"id", in.id},
      {"core_regions", {in.core.col0, in.core.row0, in.core.cols, in.core.rows}},
      {"halo_regions", {in.halo.col0, in.halo.row0, in.halo.cols, in.halo.rows}},
      // What grass.bin and plants.bin begin at: the core's first region.
      {"regions_corner_m", {regions.x0(0), regions.y1(0)}},
      {"core_extent_m", {core.x0, core.y0, core.x1, core.y1}},
      {"halo_extent_m",
       {halo.x0, halo.y0, halo.x1,
        halo.y1}}}.dump();
  return t;
}

std::uint64_t tileKey(const Scene& scene, std::uint64_t inputKey) {
  const StageKeys k = stageKeys(scene);
  cache::Hasher h;
  h.str(codeHash()).u64(k.texture).u64(k.scatter).u64(k.mesh).file(scene.file).u64(inputKey);
  return h.digest();
}

TileBuild buildTile(const Scene& scene, const fs::path& job, const std::string& id,
                    const fs::path& dir, BuildOptions options) {
  const fs::path planPath = job / "plan.json";
  const auto plan = io::readJsonFile(planPath, "build --plan");
  if (!plan.is_object() || !plan.contains("format") || plan["format"] != "macchia-plan" ||
      !plan.contains("version") || plan["version"] != 2 || !plan.contains("scene") ||
      !plan["scene"].is_string())
    throw InputError(planPath.string() + ": not a plan of this macchia (format macchia-plan, "
                                         "version 2 expected): run macchia plan again");
  std::error_code ec;
  if (plan.value("scene", "") != fs::weakly_canonical(fs::absolute(scene.file), ec).string())
    throw InputError(planPath.string() + ": planned for the scene " +
                     plan.value("scene", std::string("?")) + ", not " + scene.file.string());
  std::string inputName;
  std::uint64_t inputKey = 0;
  try {
    const nlohmann::ordered_json* entry = nullptr;
    for (const auto& t : plan.at("tiles"))
      if (t.value("id", "") == id) entry = &t;
    if (!entry)
      throw InputError("build --tile: " + planPath.string() + " holds no tile " + id +
                       " (its ids are t<row>_<col>, as in plan.json \"tiles\")");
    inputName = entry->at("input").get<std::string>();
    const std::string hexKey = entry->at("input_key").get<std::string>();
    std::size_t used = 0;
    inputKey = std::stoull(hexKey, &used, 16);
    if (used != hexKey.size()) throw std::invalid_argument("input_key");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(planPath.string() + ": tile " + id + ": input and input_key expected (" +
                     e.what() + ")");
  } catch (const std::logic_error&) { // stoull's
    throw InputError(planPath.string() + ": tile " + id + ": input_key: a hex key expected");
  }
  // The input lies in the job: a plan naming a path out of it is not plan's.
  const fs::path rel = fs::path(inputName).lexically_normal();
  if (rel.is_absolute() || rel.empty() || *rel.begin() == "..")
    throw InputError(planPath.string() + ": tile " + id +
                     ": input: a path inside the job folder expected");
  const std::string key = cache::hex(tileKey(scene, inputKey));

  TileBuild out;
  const fs::path marker = dir / "tile.json";
  if (fs::is_regular_file(marker, ec) && fs::is_regular_file(dir / "report.json", ec)) try {
      const auto m = io::readJsonFile(marker, "tile marker");
      if (m.value("format", "") == "macchia-tile" && m.value("id", "") == id &&
          m.value("key", "") == key) {
        out.skipped = true;
        out.build.dir = dir;
        return out;
      }
    } catch (const InputError&) {
      // A damaged marker is no marker: the tile is built again.
    }

  const TileInput in = readTileInput(job / rel, scene.classify, inputKey);
  if (in.id != id) throw InputError("build --tile: the input of " + id + " is " + in.id + "'s");
  const TileStart start = tileStart(scene, in);
  options.tile = &start;
  options.cache = {};
  out.build = buildScene(scene, dir, options);
  // The marker last: a tile killed before it is built again.
  io::writeFileAtomic(
      marker,
      nlohmann::ordered_json{{"format", "macchia-tile"}, {"version", 1}, {"id", id}, {"key", key}}
              .dump(1) +
          "\n");
  return out;
}

} // namespace macchia
