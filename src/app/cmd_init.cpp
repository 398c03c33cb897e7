// `macchia init DIR --dem FILE... [--image FILE] [--landcover FILE] [--osm FILE] [--name N]`:
// a first scene of a new place from its inputs. It looks at them
// (pipeline/init_scene.hpp), estimates the build it would start, writes
// DIR/scene.toml with only the keys the inputs decide, and says each decision
// in the same words, with what to look at first.
#include "app/commands.hpp"
#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/build_estimate.hpp"
#include "pipeline/init_scene.hpp"
#include "pipeline/size_checks.hpp"
#include "scene/preset.hpp"
#include "scene/scene.hpp"
#include "scene/scene_table.hpp"

#include <cstdio>
#include <filesystem>

namespace macchia::app {

namespace fs = std::filesystem;

namespace {

std::string thousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3)
    s.insert(std::size_t(i), ",");
  return s;
}

// The scene as a build would read it from DIR/scene.toml, and its estimate.
BuildEstimate estimateOf(const std::string& text, const fs::path& file, Scene& scene) {
  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view(text), std::string_view(file.string()));
  } catch (const toml::parse_error& e) {
    throw std::logic_error(std::string("init wrote a scene it cannot read: ") + e.what());
  }
  toml::table resolved = scene::resolvePreset(std::move(parsed), file.string());
  scene = loadSceneTable(resolved, file);
  const Georeferencer g(scene.georeference);
  return estimateBuild(scene, g.plan());
}

} // namespace

void addInitCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "init", "Write DIR/scene.toml for a new place from its inputs: looks at the DEM (its sea "
              "convention, voids, spacing), the image (bands, bit depth, sensor, time) and the "
              "land-cover map (its codes), picks the frame, the cell and the classification, "
              "estimates the build and says why each key is there");
  auto dir = std::make_shared<std::string>();
  auto dems = std::make_shared<std::vector<std::string>>();
  auto image = std::make_shared<std::string>();
  auto landcover = std::make_shared<std::string>();
  auto osm = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  cmd->add_option("DIR", *dir, "Folder for scene.toml (made if missing)")->required();
  cmd->add_option("--dem", *dems, "The DEM: one file, or the tiles of one mosaic")->required();
  cmd->add_option("--image", *image, "A georeferenced satellite or aerial image (RGB)");
  cmd->add_option("--landcover", *landcover,
                  "A land-cover map (CORINE, its EEA index raster, or ESA WorldCover)");
  cmd->add_option("--osm", *osm, "An OpenStreetMap extract (.osm.pbf, .osm, .osm.gz)");
  cmd->add_option("--name", *name, "The place's name (scene.name)");
  cmd->add_flag("--force", *force, "Replace an existing DIR/scene.toml");
  cmd->callback([=, &exitCode] {
    if (dir->empty()) throw InputError("init: DIR is empty: give the folder for scene.toml");
    if (name->size() > 200) throw InputError("init --name: at most 200 characters");
    const fs::path folder(*dir);
    const fs::path file = folder / "scene.toml";
    std::error_code ec;
    if (fs::exists(file, ec) && !*force)
      throw InputError("init: " + file.string() +
                       " exists; --force replaces it (or choose another folder)");
    if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
      throw InputError("init: " + folder.string() + " exists and is not a folder");
    InitRequest rq;
    for (const auto& d : *dems)
      rq.dems.emplace_back(d);
    if (!image->empty()) rq.image = fs::path(*image);
    if (!landcover->empty()) rq.landcover = fs::path(*landcover);
    if (!osm->empty()) rq.osm = fs::path(*osm);
    rq.name = *name;
    rq.dir = folder;
    const bool made = !fs::exists(folder, ec);
    if (made && !fs::create_directories(folder, ec))
      throw OutputError("init: cannot make " + folder.string() + ": " + ec.message());
    try {
      const InitPlan plan = planInit(rq);
      Scene scene;
      const BuildEstimate e = estimateOf(plan.sceneText, file, scene);
      io::writeFileAtomic(file, plan.sceneText);

      std::printf("Wrote %s. What the inputs decided:\n", file.c_str());
      for (const std::string& s : plan.said)
        std::printf("  - %s\n", s.c_str());
      for (const std::string& w : plan.warnings)
        std::printf("  ! %s\n", w.c_str());
      std::printf("The build it starts: %s DEM cells (%.0f km² of land), %s plants and %s grass "
                  "instances; about %.1f GB of memory and %.0f s on a machine like this one.\n",
                  thousands(e.demCells).c_str(), e.landKm2, thousands(e.highCoverPlants).c_str(),
                  thousands(e.grassInstances).c_str(), e.memoryBytes / 1e9, e.seconds);
      const std::size_t memory = physicalMemoryBytes();
      if (e.memoryBytes > double(memory) || e.highCoverPlants > scene.scatter.maxPlants) {
        std::printf(
            "  ! That is beyond this machine (%.1f GB of memory, scatter.max_plants %s): lower "
            "the species' density_per_ha, or a coarser [frame] cell_m (twice the cell, a "
            "quarter of the cells and grass), or narrow [frame] extent_lonlat; --until coast "
            "needs none of the plants' memory and shows the whole place.\n",
            double(memory) / 1e9, thousands(scene.scatter.maxPlants).c_str());
      }
      std::printf("Look first at the coast and the classes (seconds):\n"
                  "  macchia build %s -o OUT --until coast   # OUT/coast.png, OUT/classes.png\n"
                  "then the whole landscape:\n  macchia build %s -o OUT\n",
                  file.c_str(), file.c_str());
    } catch (...) {
      if (made) fs::remove(folder, ec); // nothing half-made left behind
      throw;
    }
    exitCode = 0;
  });
}

} // namespace macchia::app
