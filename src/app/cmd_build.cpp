// `macchia build SCENE -o DIR`: every stage that exists, into one bundle.
#include "app/commands.hpp"
#include "app/progress_line.hpp"
#include "geo/error.hpp"
#include "pipeline/build.hpp"
#include "pipeline/tile_build.hpp"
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
  auto tile = std::make_shared<std::string>();
  auto planDir = std::make_shared<std::string>();
  cmd->add_option("--tile", *tile,
                  "Build one tile of a plan (macchia plan): its id in plan.json, t<row>_<col>; "
                  "needs --plan. A tile whose DIR/tile.json matches its inputs is skipped");
  cmd->add_option("--plan", *planDir, "The plan's job folder (macchia plan -o JOB)");
  cmd->callback([=, &exitCode] {
    if (tile->empty() != planDir->empty())
      throw InputError("build: --tile and --plan go together (the tile's id and the plan's "
                       "folder)");
    if (!tile->empty() && !until->empty())
      throw InputError("build --tile: --until is not for tiles (plan runs the coast)");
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
    BuildResult r;
    if (!tile->empty()) {
      TileBuild t = buildTile(scene, *planDir, *tile, *outDir, options);
      line.done();
      if (t.skipped) {
        if (!*quiet)
          std::printf("tile %s: %s/ holds it, built from the same inputs (skipped)\n",
                      tile->c_str(), t.build.dir.string().c_str());
        exitCode = 0;
        return;
      }
      r = std::move(t.build);
    } else {
      r = buildScene(scene, *outDir, options);
    }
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
