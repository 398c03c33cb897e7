#include "pipeline/build.hpp"

#include "cache/stage_codec.hpp"
#include "export/scene_glb.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/outputs.hpp"
#include "pipeline/report.hpp"
#include "pipeline/stage_keys.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/texturing.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

namespace macchia {

namespace {

// Runs a stage through the cache: decode the stored result when its key is
// known, otherwise compute, time and store it.
template <class T, class Compute, class Decode>
T cachedStage(const std::string& name, std::uint64_t key, const cache::StageCache& cache,
              std::vector<StageRun>& runs, Compute compute, Decode decode) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (auto bytes = cache.get(name, key)) {
    try {
      T value = decode(*bytes);
      runs.push_back({name, seconds(), true});
      return value;
    } catch (const std::exception&) {
      // A damaged entry is a miss.
    }
  }
  T value = compute();
  runs.push_back({name, seconds(), false});
  if (cache.enabled()) cache.put(name, key, cache::encode(value));
  return value;
}

} // namespace

BuildResult buildScene(const Scene& scene, const std::filesystem::path& dir,
                       const BuildOptions& options) {
  BuildResult result;
  result.dir = dir;
  auto progressOf = [&](const std::string& stage) -> ProgressFn {
    if (!options.progress) return {};
    return [&options, stage](double f) { options.progress(stage, f); };
  };

  // Validation before any work: inputs open, overlap, limits.
  Georeferencer georeferencer(scene);
  io::OutputBundle bundle(dir);

  const StageKeys keys = stageKeys(scene);
  const cache::StageCache& cache = options.cache;

  Georeferenced geo = cachedStage<Georeferenced>(
      "georeference", keys.georeference, cache, result.stages,
      [&] { return georeferencer.run(progressOf("georeference")); }, cache::decodeGeoreferenced);
  // Names as this scene writes them (the cached entry may come from a copy elsewhere).
  if (scene.dem) geo.dem.sources = scene.dem->pathsAsWritten;

  std::optional<Classification> classes;
  if (geo.image)
    classes = cachedStage<Classification>(
        "classify", keys.classify, cache, result.stages, [&] { return *classifyImage(scene, geo); },
        [&](const std::vector<char>& b) { return cache::decodeClassification(b, scene); });

  const classify::Coast coast = cachedStage<classify::Coast>(
      "coast", keys.coast, cache, result.stages,
      [&] { return reconstructCoastline(scene, geo, classes); }, cache::decodeCoast);

  std::optional<Texturing> textured;
  if (!scene.texturing.textures.empty())
    textured = cachedStage<Texturing>(
        "texture", keys.texture, cache, result.stages,
        [&] { return *textureTerrain(scene, geo, classes, coast); }, cache::decodeTexturing);

  std::optional<Scattering> scattered;
  if (!scene.species.empty())
    scattered = cachedStage<Scattering>(
        "scatter", keys.scatter, cache, result.stages,
        [&] { return *scatterCover(scene, geo, classes, coast); }, cache::decodeScattering);

  const Meshing meshed = cachedStage<Meshing>(
      "mesh", keys.mesh, cache, result.stages, [&] { return meshTerrain(scene, geo, coast); },
      cache::decodeMeshing);

  nlohmann::ordered_json exported;
  {
    const auto start = std::chrono::steady_clock::now();
    writeGeorefOutputs(bundle, scene, geo, coast);
    if (classes) writeClassOutputs(bundle, geo, *classes);
    writeCoastOutputs(bundle, geo, coast, classes);
    if (textured) writeTexturingOutputs(bundle, geo, *textured);
    if (scattered) writeScatterOutputs(bundle, scene, geo, coast, *scattered);
    writeMeshOutputs(bundle, geo, meshed, textured);
    if (scattered) {
      const auto st = exporting::writeSceneGlb(bundle.path("scene.glb"), scene, geo, meshed,
                                               *scattered, textured);
      exported = {{"plant_instances", st.plantInstances},
                  {"grass_instances", st.grassInstances},
                  {"grass_total", st.grassTotal}};
    }
    result.stages.push_back(
        {"write", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
         false});
  }

  nlohmann::ordered_json report = georefReport(scene, geo);
  if (classes) {
    report["classes"] = classesReport(*classes);
    report["haze"] = hazeReport(scene, *classes);
  }
  report["coast"] = coastReport(scene, coast);
  if (textured) report["splat"] = splatReport(scene, *textured);
  report["mesh"] = meshReport(meshed);
  if (!exported.is_null()) report["export"] = exported;
  if (scattered) {
    report["plants"] = plantsReport(scene, *scattered);
    report["scatter"] = scatterReport(scene, *scattered);
  }
  report["stages"] = stagesReport(result.stages);
  io::writeFileAtomic(bundle.path("report.json"), report.dump(2) + "\n");
  bundle.commit();
  result.files = bundle.files();
  return result;
}

} // namespace macchia
