// `macchia build SCENE -o DIR`: every stage that exists, into one bundle.
#include "app/commands.hpp"
#include "app/progress_line.hpp"
#include "pipeline/build.hpp"
#include "scene/scene.hpp"

#include <cstdio>

namespace macchia::app {

void addBuildCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("build", "Build a scene: georeference, ... and write DIR "
                                          "(GeoTIFFs, previews, report.json)");
  auto scenePath = std::make_shared<std::string>();
  auto outDir = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto noCache = std::make_shared<bool>(false);
  auto cacheDir = std::make_shared<std::string>();
  cmd->add_option("SCENE", *scenePath, "Scene file (TOML)")->required();
  cmd->add_option("-o,--output", *outDir, "Output folder (the scene bundle)")->required();
  cmd->add_flag("-q,--quiet", *quiet, "No progress or summary");
  cmd->add_flag("--no-cache", *noCache, "Recompute every stage and store nothing");
  auto force = std::make_shared<bool>(false);
  cmd->add_flag("--force", *force,
                "Replace DIR even when it is not a Macchia bundle (its files are lost)");
  cmd->add_option("--cache-dir", *cacheDir,
                  "Stage cache folder (default $MACCHIA_CACHE_DIR, $XDG_CACHE_HOME/macchia or "
                  "~/.cache/macchia)");
  auto inventory = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--inventory", *inventory,
                  "Plant inventories besides plants.gpkg: csv, geojson (comma-separated), or "
                  "none; default both when the scene has at most 500,000 plants")
      ->delimiter(',')
      ->check(CLI::IsMember({"csv", "geojson", "none"}));
  auto until = std::make_shared<std::string>();
  cmd->add_option("--until", *until,
                  "Stop after a stage and write what there is, a partial bundle marked as such "
                  "in report.json (partial): coast (the DEM, classes, sea, lakes, coast: a "
                  "whole island's previews in seconds), texture, scatter, town, mesh")
      ->check(CLI::IsMember({"coast", "texture", "scatter", "town", "mesh"}));
  cmd->callback([=, &exitCode] {
    const Scene scene = loadScene(*scenePath);
    ProgressLine line;
    BuildOptions options;
    options.force = *force;
    if (!until->empty()) options.until = *buildUntilNamed(*until);
    if (!inventory->empty()) options.inventory = *inventory;
    if (!*noCache)
      options.cache =
          cacheDir->empty() ? cache::StageCache::defaultLocation() : cache::StageCache(*cacheDir);
    if (!*quiet) options.progress = [&line](const std::string& s, double f) { line.update(s, f); };
    const BuildResult r = buildScene(scene, *outDir, options);
    line.done();
    for (const auto& w : r.warnings)
      std::fprintf(stderr, "macchia: warning: %s\n", w.c_str());
    if (!*quiet) {
      std::printf("built %s into %s/\n", scene.name.c_str(), r.dir.string().c_str());
      for (const auto& f : r.files)
        std::printf("  %s\n", f.c_str());
      std::printf("stage timings:\n");
      double total = 0;
      for (const auto& s : r.stages) {
        std::printf("  %-14s %8.3f s%s\n", s.name.c_str(), s.seconds, s.reused ? "  (reused)" : "");
        total += s.seconds;
      }
      std::printf("  %-14s %8.3f s\n", "total", total);
    }
    exitCode = 0;
  });
}

} // namespace macchia::app
