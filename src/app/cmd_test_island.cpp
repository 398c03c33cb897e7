// `macchia test-island -o DIR --like SCENE`: a synthetic island of a chosen
// size for scale work (pipeline/test_island.hpp).
#include "app/commands.hpp"
#include "pipeline/test_island.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace macchia::app {

void addTestIslandCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "test-island",
      "Write a synthetic fBm island (DEM, class image, scene) of a chosen land area, "
      "with the classes, textures and species of another scene");
  auto out = std::make_shared<std::string>();
  auto like = std::make_shared<std::string>();
  auto o = std::make_shared<TestIslandOptions>();
  cmd->add_option("-o,--output", *out, "Folder for dem.tif, image.tif and scene.toml")->required();
  cmd->add_option("--like", *like, "Scene whose HSV classes, textures and species to use")
      ->required();
  cmd->add_option("--land-km2", o->landKm2, "Land area above sea level (0.01..100000)");
  cmd->add_option("--cell-m", o->cellM, "DEM and image cell in metres (1..1000)");
  cmd->add_option("--seed", o->seed, "Seed of the terrain and the cover");
  auto shares = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--share", *shares,
                  "CLASS=F: the land share (0..1) of the template's woodland, maquis, dry or "
                  "green grass class, e.g. maquis=0.21 (repeat for several); the others keep "
                  "the noise's own, bare ground takes what is left");
  cmd->callback([=, &exitCode] {
    for (const std::string& s : *shares) {
      const auto eq = s.find('=');
      double v = NAN;
      if (eq != std::string::npos && eq > 0) {
        const std::string num = s.substr(eq + 1);
        char* end = nullptr;
        v = std::strtod(num.c_str(), &end);
        if (num.empty() || *end) v = NAN;
      }
      if (!std::isfinite(v))
        throw InputError("test-island --share " + s + ": expected CLASS=F, e.g. maquis=0.21");
      o->shares.emplace_back(s.substr(0, eq), v);
    }
    const TestIsland t = makeTestIsland(*like, *out, *o);
    std::printf("wrote %s: %d x %d cells, %.2f km² of land\n", t.scene.string().c_str(), t.width,
                t.height, t.landKm2);
    exitCode = 0;
  });
}

} // namespace macchia::app
