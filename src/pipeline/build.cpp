#include "pipeline/build.hpp"

#include "cache/stage_codec.hpp"
#include "export/scene_glb.hpp"
#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/build_estimate.hpp"
#include "pipeline/outputs.hpp"
#include "pipeline/report.hpp"
#include "pipeline/shoreline_check.hpp"
#include "pipeline/stage_keys.hpp"
#include "pipeline/tile_plan.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/osm_buildings.hpp"
#include "stages/osm_roads.hpp"
#include "stages/scattering.hpp"
#include "stages/sky_view.hpp"
#include "stages/texturing.hpp"
#include "stages/town.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <nlohmann/json.hpp>
#include <sys/resource.h>

namespace macchia {

namespace {
// Monotonic: the stage whose figure jumps is the one that raised the peak.
double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::round(double(u.ru_maxrss) / 1024.0 * 10.0) / 10.0;
}
} // namespace

namespace {

// Runs a stage through the cache: decode the stored result when its key is
// known, otherwise compute, time and store it. An entry starts with the
// seconds its computation took (the report's computed_seconds when reused).
template <class T, class Compute, class Decode>
T cachedStage(const std::string& name, std::uint64_t key, const cache::StageCache& cache,
              std::vector<StageRun>& runs, Compute compute, Decode decode) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (auto bytes = cache.get(name, key); bytes && bytes->size() >= sizeof(double)) {
    try {
      double computed = 0;
      std::memcpy(&computed, bytes->data(), sizeof computed);
      bytes->erase(bytes->begin(), bytes->begin() + sizeof computed); // in place: no copy
      T value = decode(*bytes);
      runs.push_back({name, seconds(), true, computed, peakRssMb()});
      return value;
    } catch (const std::exception&) {
      // A damaged entry is a miss.
    }
  }
  T value = compute();
  const double took = seconds();
  runs.push_back({name, took, false, took, peakRssMb()});
  if (cache.enabled()) {
    // The seconds go in front of the body in place (encoders leave room), not
    // into a second copy: an island's scatter entry is hundreds of MB.
    std::vector<char> entry = cache::encode(value);
    const auto* t = reinterpret_cast<const char*>(&took);
    entry.insert(entry.begin(), t, t + sizeof took);
    cache.put(name, key, entry);
  }
  return value;
}

// The bundle replaces `dir` whole: a scene whose inputs live inside it would
// lose them (or read its own outputs as inputs next time).
void refuseOutputHoldingInputs(const Scene& scene, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::absolute(dir), ec);
  std::vector<fs::path> inputs{scene.file};
  const auto& g = scene.georeference;
  for (const auto* r : {g.dem ? &*g.dem : nullptr, g.image ? &*g.image : nullptr})
    if (r) inputs.insert(inputs.end(), r->paths.begin(), r->paths.end());
  for (const auto& r : g.rasters)
    inputs.insert(inputs.end(), r.input.paths.begin(), r.input.paths.end());
  for (const auto& t : scene.texturing.textures)
    if (!t.procedural) inputs.push_back(t.path);
  if (scene.classify.training) inputs.push_back(*scene.classify.training);
  if (scene.referenceShoreline) inputs.push_back(*scene.referenceShoreline);
  if (g.osm) inputs.push_back(g.osm->path);
  for (const fs::path& in : inputs) {
    const fs::path p = fs::weakly_canonical(fs::absolute(in), ec);
    const auto [a, b] = std::mismatch(out.begin(), out.end(), p.begin(), p.end());
    if (a == out.end())
      throw InputError("output: " + dir.string() + " holds the scene's input " + in.string() +
                       ", which a build would replace: give another output folder");
  }
}

} // namespace

std::optional<BuildUntil> buildUntilNamed(const std::string& name) {
  for (BuildUntil u : {BuildUntil::Coast, BuildUntil::Texture, BuildUntil::Scatter,
                       BuildUntil::Town, BuildUntil::Mesh})
    if (name == buildUntilName(u)) return u;
  return std::nullopt;
}

const char* buildUntilName(BuildUntil until) {
  switch (until) {
  case BuildUntil::Coast:
    return "coast";
  case BuildUntil::Texture:
    return "texture";
  case BuildUntil::Scatter:
    return "scatter";
  case BuildUntil::Town:
    return "town";
  case BuildUntil::Mesh:
    return "mesh";
  case BuildUntil::Everything:
    break;
  }
  return "everything";
}

BuildResult buildScene(const Scene& scene, const std::filesystem::path& dir,
                       const BuildOptions& options) {
  BuildResult result;
  result.dir = dir;
  auto progressOf = [&](const std::string& stage) -> ProgressFn {
    if (!options.progress) return {};
    return [&options, stage](double f) { options.progress(stage, f); };
  };
  auto showProgress = [&](const std::string& stage, double f) {
    if (options.progress) options.progress(stage, f);
  };
  // A stage without progress of its own shows 0 % when it starts and 100 % when done.
  auto shown = [&](const std::string& stage, auto&& compute) {
    showProgress(stage, 0.0);
    auto r = compute();
    showProgress(stage, 1.0);
    return r;
  };

  const TileStart* tile = options.tile;
  // Validation before any work: inputs open, overlap, limits (a tile's were
  // checked by its plan, per task).
  std::optional<Georeferencer> georeferencer;
  if (!tile) georeferencer.emplace(scene.georeference);
  if (georeferencer)
    for (const std::string& w : georeferencer->plan().warnings)
      result.warnings.push_back(w);
  if (georeferencer) {
    // Only the stages that will run count: --until coast on a whole island
    // needs no memory for its plants.
    Scene runs = scene;
    const auto before = [&](BuildUntil stage) {
      return options.until != BuildUntil::Everything && int(options.until) < int(stage);
    };
    if (before(BuildUntil::Texture)) runs.texturing.textures.clear();
    if (before(BuildUntil::Scatter)) runs.scatter.species.clear();
    checkBuildLimits(runs, georeferencer->plan());
  }
  refuseOutputHoldingInputs(scene, dir);
  io::OutputBundle bundle(dir, "bundle", options.force);

  const StageKeys keys = stageKeys(scene);
  const cache::StageCache noCache;
  const cache::StageCache& cache = tile ? noCache : options.cache;

  Georeferenced geo = tile ? tile->geo
                           : cachedStage<Georeferenced>(
                                 "georeference", keys.georeference, cache, result.stages,
                                 [&] { return georeferencer->run(progressOf("georeference")); },
                                 cache::decodeGeoreferenced);
  // Names as this scene writes them (the cached entry may come from a copy elsewhere).
  if (scene.georeference.dem) geo.dem.sources = scene.georeference.dem->pathsAsWritten;

  std::optional<Classification> classes;
  if (tile)
    classes = tile->classes;
  else if (classifies(scene.classify, geo))
    classes = cachedStage<Classification>(
        "classify", keys.classify, cache, result.stages,
        [&] { return shown("classify", [&] { return *classifyImage(scene.classify, geo); }); },
        [&](const std::vector<char>& b) { return cache::decodeClassification(b, scene.classify); });

  if (classes && !tile)
    for (std::string& w :
         classificationWarnings(scene.classify, *classes, geo, scene.sea.seaLevelM))
      result.warnings.push_back(std::move(w));

  // The coast without the image's fusion, for the reference shoreline's
  // comparison only (the DEM's own threshold line).
  std::optional<ShorelineDistance> demOnly;
  std::vector<std::vector<geo::LocalXY>> reference;
  // The extract's coastline ways are the reference where no file is given.
  // A tile's coast is the island's: its comparison is the plan's.
  const bool osmShore =
      !tile && !scene.referenceShoreline && geo.osm && !geo.osm->coastline.empty();
  if (!tile && (scene.referenceShoreline || osmShore)) {
    reference = osmShore ? geo.osm->coastline
                         : readReferenceShoreline(scene.referenceShoreline->string(), geo.frame);
    Georeferenced plain = geo;
    DemOptions noFusion = scene.dem;
    noFusion.fuseImage = false;
    noFusion.seaFromOsm = false; // the DEM's own threshold line
    resolveDem(noFusion, plain, classes);
    demOnly = shorelineDistance(reference, reconstructCoastline(scene.sea, plain, classes),
                                plain.elevationM.spec());
  }

  if (!tile) {
    // Cheap next to the stages around it, so not cached: holes, fill, slope.
    const auto start = std::chrono::steady_clock::now();
    for (std::string& w : resolveDem(scene.dem, geo, classes))
      result.warnings.push_back(std::move(w));
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.stages.push_back({"dem", took, false, took, peakRssMb()});
  }

  // Stages after `until` do not run: a partial bundle of what there is.
  auto runs = [&](BuildUntil stage) {
    return options.until == BuildUntil::Everything || int(stage) <= int(options.until);
  };
  // The sky view serves the textures, the renderer and sky_view.tif: a build
  // stopped at the coast has none.
  std::optional<SkyView> sky;
  if (tile && runs(BuildUntil::Texture))
    sky = tile->sky;
  else if (runs(BuildUntil::Texture))
    sky = cachedStage<SkyView>(
        "sky", keys.sky, cache, result.stages,
        [&] { return shown("sky", [&] { return computeSkyView(geo); }); }, cache::decodeSkyView);

  const classify::Coast coast = tile ? tile->coast
                                     : cachedStage<classify::Coast>(
                                           "coast", keys.coast, cache, result.stages,
                                           [&] {
                                             return shown("coast", [&] {
                                               return reconstructCoastline(scene.sea, geo, classes);
                                             });
                                           },
                                           cache::decodeCoast);
  geo.lakes.ids = {}; // the coast holds the lakes' cells from here on
  if (options.atCoast) options.atCoast(geo, classes, coast);

  std::optional<Texturing> textured;
  if (!scene.texturing.textures.empty() && runs(BuildUntil::Texture))
    textured = cachedStage<Texturing>(
        "texture", keys.texture, cache, result.stages,
        [&] {
          return shown("texture", [&] {
            if (!tile) return *textureTerrain(scene.texturing, geo, classes, coast, *sky);
            // A tile's maps are the island's texels over its core's cells,
            // from the wider cut's rasters (the image's bicubic at the core's
            // edge reads the island's cells); its albedo is the core's.
            const geo::GridSpec on = texelsOver(
                splatGrid(scene.texturing.cellM, tile->meshWindow.island), geo.elevationM.spec());
            Texturing t = *textureTerrain(scene.texturing, tile->wideGeo, tile->wideClasses,
                                          tile->wideCoast, tile->wideSky, &tile->wideDelit, &on);
            t.delit = tile->delit;
            return t;
          });
        },
        cache::decodeTexturing);

  std::optional<Scattering> scattered;
  if (tile && runs(BuildUntil::Scatter))
    scattered = tile->scattered;
  else if (!tile && !scene.scatter.species.empty() && runs(BuildUntil::Scatter))
    scattered = cachedStage<Scattering>(
        "scatter", keys.scatter, cache, result.stages,
        [&] {
          return shown("scatter",
                       [&] { return *scatterCover(scene.scatter, geo, classes, coast); });
        },
        cache::decodeScattering);

  // Built land as a town: not cached (it takes a fraction of a second); no
  // plant stands inside a building.
  // OpenStreetMap's buildings first: the generated town fills what they leave.
  Town town;
  CoverCleared cleared, osmCleared;
  std::optional<OsmBuildings> osmBuilt;
  if (geo.osm && !geo.osm->buildings.empty() && scene.classify.osm &&
      scene.classify.osm->buildings && runs(BuildUntil::Town)) {
    const auto start = std::chrono::steady_clock::now();
    osmBuilt = shown("osm buildings", [&] {
      return osmBuildings(*geo.osm, scene.town, geo.elevationM.spec().cellM);
    });
    if (scattered) osmCleared = clearFootprintsOfCover(*scattered, osmBuilt->footprints);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.stages.push_back({"osm_buildings", took, false, took, peakRssMb()});
  }
  const bool townRuns = (tile ? tile->buildings.has_value() : classes && scene.town.enabled) &&
                        runs(BuildUntil::Town);
  if (townRuns) {
    const auto start = std::chrono::steady_clock::now();
    // A tile's town is the island's, laid out by plan.
    if (tile)
      town.buildings = *tile->buildings;
    else
      town = shown("town", [&] {
        return layOutTown(scene.town, geo.elevationM, *classes, coast.wet(), &coast,
                          osmBuilt ? &osmBuilt->footprints : nullptr);
      });
    if (scattered) cleared = clearBuildingsOfCover(*scattered, town.buildings);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.stages.push_back({"town", took, false, took, peakRssMb()});
  }

  // OpenStreetMap's streets and paths: nothing stands on them.
  std::optional<OsmRoads> roadsBuilt;
  RoadsCleared roadsCleared;
  if (geo.osm && !geo.osm->highways.empty() && scene.classify.osm && scene.classify.osm->roads &&
      runs(BuildUntil::Town)) {
    const auto start = std::chrono::steady_clock::now();
    if (tile) {
      // A tile draws the streets over its core (a street across a seam is two
      // pieces that meet there) but clears its cover and the town's buildings
      // with those a little beyond it, as the island does.
      const double m = kTileRoadReachM;
      const OsmRoads reach = osmRoads(*geo.osm, tile->coreX0 - m, tile->coreY0 - m,
                                      tile->coreX1 + m, tile->coreY1 + m);
      roadsCleared =
          clearRoads(reach.roads, scattered ? &*scattered : nullptr, &town, &geo.osm->trees);
      roadsBuilt = shown("roads", [&] {
        return osmRoads(*geo.osm, tile->coreX0, tile->coreY0, tile->coreX1, tile->coreY1);
      });
    } else {
      roadsBuilt = shown("roads", [&] { return osmRoads(*geo.osm, geo.elevationM.spec()); });
      roadsCleared =
          clearRoads(roadsBuilt->roads, scattered ? &*scattered : nullptr, &town, &geo.osm->trees);
    }
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.stages.push_back({"roads", took, false, took, peakRssMb()});
  }

  // A tile draws its own buildings, those whose centre is in its core: each
  // building (and each OSM footprint, from the tile's extract) stands in one
  // tile. All of them cleared the cover above.
  if (tile) {
    std::erase_if(town.buildings, [&](const town::Building& b) { return !tile->inCore(b.x, b.y); });
    for (const town::Building& b : town.buildings) {
      town.footprintM2 += b.areaM2();
      ++town.storeys[std::size_t(b.storeys - 1)];
      town.tiled += b.roof == town::Roof::Tiled;
    }
    if (osmBuilt)
      std::erase_if(osmBuilt->footprints, [&](const town::Footprint& f) {
        const auto b = f.bounds();
        return !tile->inCore(0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
      });
  }

  std::optional<Meshing> meshed;
  if (runs(BuildUntil::Mesh))
    meshed = cachedStage<Meshing>(
        "mesh", keys.mesh, cache, result.stages,
        [&] {
          return shown("mesh", [&] {
            return tile ? meshTerrain(scene.mesh, tile->wideGeo, tile->wideCoast, tile->meshWindow)
                        : meshTerrain(scene.mesh, geo, coast);
          });
        },
        cache::decodeMeshing);

  nlohmann::ordered_json exported, inventory, writeSeconds = nlohmann::ordered_json::object();
  {
    const auto start = std::chrono::steady_clock::now();
    auto lap = [&, t = start](const char* what) mutable {
      const auto now = std::chrono::steady_clock::now();
      writeSeconds[what] = std::round(std::chrono::duration<double>(now - t).count() * 1e3) / 1e3;
      t = now;
    };
    showProgress("write", 0.0);
    // The drawn surface (the finest LOD's triangles, indexed: 52 bytes a
    // triangle) is what plants and buildings stand on; a build with neither
    // never makes it.
    const bool standsOnGround =
        meshed && (scattered || !town.buildings.empty() || osmBuilt || roadsBuilt);
    const std::unique_ptr<geo::MeshSurface> drawn =
        standsOnGround ? drawnSurface(geo, *meshed, coast, scene.sea.seaLevelM) : nullptr;
    // The plant inventory (a GeoPackage's index is built on one thread) is
    // written beside everything else.
    std::future<double> inventoryJob;
    if (scattered && drawn) {
      InventoryFormats formats;
      if (options.inventory) {
        const auto& l = *options.inventory;
        formats.csv = std::find(l.begin(), l.end(), "csv") != l.end();
        formats.geojson = std::find(l.begin(), l.end(), "geojson") != l.end();
      } else {
        formats.csv = formats.geojson =
            scattered->plants.size() <= BuildOptions::kInventoryAutoPlants;
      }
      inventory = nlohmann::ordered_json::array({"gpkg"});
      if (formats.csv) inventory.push_back("csv");
      if (formats.geojson) inventory.push_back("geojson");
      const InventoryPaths paths = claimInventory(bundle, formats);
      inventoryJob = std::async(std::launch::async, [&, paths] {
        const auto t = std::chrono::steady_clock::now();
        writePlantInventory(paths, scene, geo, *scattered, *drawn);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      });
    }
    if (!town.buildings.empty() && drawn) standOnGround(town.buildings, *drawn, scene.town.storeyM);
    if (osmBuilt && drawn) standFootprintsOnGround(*osmBuilt, *drawn);
    if (roadsBuilt && drawn) meshRoads(*roadsBuilt, *drawn);
    lap("surface");
    {
      ConcurrentWrites writes;
      ReliefPictures relief(geo, coast);
      writeGeorefOutputs(bundle, scene, geo, sky ? &*sky : nullptr, writes, relief);
      if (classes) writeClassOutputs(bundle, geo, *classes);
      writeCoastOutputs(bundle, geo, coast, classes, writes, relief);
      writes.wait();
    }
    lap("rasters");
    showProgress("write", 0.2);
    if (textured) writeTexturingOutputs(bundle, geo, *textured);
    lap("textures");
    showProgress("write", 0.4);
    // Plants and buildings stand on the drawn terrain: a build stopped before
    // the mesh writes neither.
    if (scattered && drawn) writeScatterOutputs(bundle, scene, geo, coast, *scattered, *drawn);
    if ((townRuns || osmBuilt) && meshed)
      writeTownOutputs(bundle, geo, town, scene.town.storeyM,
                       osmBuilt ? &osmBuilt->footprints : nullptr);
    if (roadsBuilt && meshed) writeRoadOutputs(bundle, geo, roadsBuilt->roads);
    lap("cover");
    showProgress("write", 0.6);
    if (meshed) writeMeshOutputs(bundle, geo, *meshed, textured);
    lap("terrain.glb");
    showProgress("write", 0.7);
    if (scattered && drawn) {
      const auto st = exporting::writeSceneGlb(
          bundle.path("scene.glb"), scene, geo, *meshed, *scattered, textured, *drawn,
          town.buildings, osmBuilt ? osmBuilt->footprints : std::vector<town::Footprint>{},
          roadsBuilt ? roadsBuilt->roads : std::vector<town::Road>{},
          exporting::SceneGlbOptions{100000, scene.output.sceneGlbMeshopt,
                                     scene.output.sceneGlbPlainNodes,
                                     std::size_t(scene.output.sceneGlbPlantNodes)});
      exported = {{"plant_instances", st.plantInstances},
                  {"building_instances", st.buildingInstances},
                  {"osm_buildings", st.footprintBuildings},
                  {"roads", st.roads},
                  {"grass_instances", st.grassInstances},
                  {"grass_total", st.grassTotal},
                  {"plants", scene.output.sceneGlbPlainNodes ? "nodes" : "instanced"},
                  {"plant_subset_every", st.plantSubsetEvery}};
    }
    lap("scene.glb");
    if (inventoryJob.valid()) {
      const double took = inventoryJob.get(); // rethrows what the writer threw
      writeSeconds["inventory"] = std::round(took * 1e3) / 1e3;
      lap("inventory_wait");
    }
    showProgress("write", 1.0);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.stages.push_back({"write", took, false, took, peakRssMb()});
  }

  nlohmann::ordered_json report = georefReport(scene, geo);
  if (tile) report["tile"] = nlohmann::ordered_json::parse(tile->reportJson);
  if (classes) {
    report["classes"] = classesReport(*classes);
    if (geo.image) report["haze"] = hazeReport(scene, *classes);
    report["classify"] = classifyReport(scene, *classes);
  }
  report["coast"] = coastReport(scene, coast);
  if (geo.osm) report["osm"] = osmReport(scene, geo);
  report["water"] = waterReport(geo, coast);
  report["light"] = lightReport(scene, geo);
  report["coast"]["fused_raised_cells"] = geo.dem.fusedRaised;
  report["coast"]["fused_lowered_cells"] = geo.dem.fusedLowered;
  report["coast"]["fused_edge_cells"] = geo.dem.fusedEdge;
  report["coast"]["from"] = geo.dem.osmShore ? "osm" : "dem";
  if (geo.dem.osmShore)
    report["coast"]["osm_shore"] = {{"sea_cells", geo.dem.osmSeaCells},
                                    {"land_cells", geo.dem.osmLandCells},
                                    {"lowered_cells", geo.dem.osmLowered},
                                    {"raised_cells", geo.dem.osmRaised}};
  if (scene.referenceShoreline || osmShore) {
    const ShorelineDistance fused = shorelineDistance(reference, coast, geo.elevationM.spec());
    auto r3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
    report["coast"]["reference_shoreline"] = {
        {"file",
         osmShore ? scene.georeference.osm->pathAsWritten : scene.referenceShorelineAsWritten},
        {"source", osmShore ? "osm natural=coastline" : "file"},
        {"length_m", r3(fused.referenceLengthM)},
        {"mean_distance_m", r3(fused.meanM)},
        {"median_distance_m", r3(fused.medianM)},
        {"p90_distance_m", r3(fused.p90M)},
        {"dem_only_mean_distance_m", r3(demOnly->meanM)},
        {"dem_only_median_distance_m", r3(demOnly->medianM)},
        {"dem_only_p90_distance_m", r3(demOnly->p90M)}};
  }
  if (textured) report["splat"] = splatReport(scene, *textured);
  if (meshed) report["mesh"] = meshReport(*meshed);
  if (!exported.is_null()) report["export"] = exported;
  if (scattered && meshed) {
    report["plants"] = plantsReport(scene, *scattered);
    report["scatter"] = scatterReport(scene, *scattered);
    if (!scene.scatter.crops.empty()) {
      nlohmann::ordered_json crops = nlohmann::ordered_json::object();
      for (std::size_t k = 0; k < scattered->crops.perClass.size(); ++k) {
        const auto& c = scattered->crops.perClass[k];
        const CropRowSpec& spec = scene.scatter.crops[k];
        crops[spec.className] = {
            {"species", spec.speciesName}, {"row_m", spec.rowM}, {"spacing_m", spec.spacingM},
            {"fields", c.fields},          {"rows", c.rows},     {"plants", c.plants}};
      }
      report["scatter"]["crops"] = {{"classes", crops},
                                    {"scattered_plants_cleared", scattered->crops.cleared}};
    }
    if (geo.osm) {
      const OsmTreeStats& t = scattered->osmTrees;
      report["scatter"]["osm_trees"] = {{"tagged", t.tagged},
                                        {"placed", t.placed},
                                        {"by_species_tag", t.bySpeciesTag},
                                        {"plants_cleared", t.plantsCleared}};
    }
    if (classes) {
      report["scatter"]["built_and_water"] = builtCoverReport(scene, *scattered, *classes);
      report["cover"] = coverReport(scene, *scattered, *classes, coast);
    }
    report["inventory"] = {{"formats", inventory}};
  }
  if ((townRuns || osmBuilt) && meshed)
    report["buildings"] =
        townReport(scene, town, cleared, osmBuilt ? &*osmBuilt : nullptr, osmCleared);
  if (roadsBuilt && meshed) report["roads"] = roadsReport(*roadsBuilt, roadsCleared);
  if (osmBuilt && meshed)
    report["water"]["pools"] = {{"count", osmBuilt->stats.pools},
                                {"area_m2", std::round(osmBuilt->stats.poolM2 * 10) / 10},
                                {"source", "osm: swimming pools and water under 4 DEM cells"}};
  if (options.until != BuildUntil::Everything) {
    // A partial bundle says so: GIS reads it, the renderers refuse it.
    nlohmann::ordered_json ran = nlohmann::ordered_json::array();
    for (const StageRun& st : result.stages)
      ran.push_back(st.name);
    report["partial"] = {{"until", buildUntilName(options.until)}, {"stages", std::move(ran)}};
  }
  report["stages"] = stagesReport(result.stages);
  report["stages"]["write"]["parts"] = writeSeconds;
  // One list every stage appends to; empty when all went as expected.
  report["warnings"] = result.warnings;
  io::writeFileAtomic(bundle.path("report.json"), report.dump(2) + "\n");
  bundle.commit();
  result.files = bundle.files();
  return result;
}

} // namespace macchia
