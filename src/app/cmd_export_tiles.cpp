// `macchia export-tiles BUNDLE -o DIR`: a 3D Tiles tileset and its offline page.
#include "app/commands.hpp"
#include "app/scene_or_bundle.hpp"
#include "geo/files.hpp"
#include "tiles/export_tiles.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace macchia::app {

void addExportTilesCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "export-tiles", "Export a built bundle as an OGC 3D Tiles 1.1 tileset with an offline "
                      "page (index.html) that flies and walks over it; prints a JSON summary");
  auto o = std::make_shared<tiles::ExportOptions>();
  auto input = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("BUNDLE", *input, "A bundle built by macchia build")->required();
  cmd->add_option("-o,--output", *out, "Output folder (the tileset)")->required();
  cmd->add_option("--texture-px", o->maxTexturePx,
                  "A terrain tile's colour-map texture, at most this many pixels a side (64..4096)")
      ->capture_default_str();
  cmd->add_option("--cover-block-m", o->coverBlockM,
                  "Side of a cover tile (plants, buildings, grass), metres (32..4096)")
      ->capture_default_str();
  cmd->add_option("--grass-per-block", o->grassPerBlock,
                  "Grass points a cover tile keeps at most (every k-th instance; 0: none)")
      ->capture_default_str();
  cmd->add_option("--model-lod", o->modelLod, "The plant models' level of detail (0 finest..2)")
      ->capture_default_str();
  cmd->add_option("--path", o->paths,
                  "A macchia walk path file (TOML or GPX) for the page's player (repeatable)");
  cmd->add_flag("--force", o->force, "Replace the output folder even when it is not a tileset");
  cmd->callback([=, &exitCode] {
    for (const auto& p : o->paths)
      geo::requireRegularFile(p, "export-tiles --path");
    tiles::ExportOptions opt = *o;
    opt.bundle = bundleFor(*input);
    opt.out = *out;
    const tiles::ExportStats st = tiles::exportTiles(opt);
    const nlohmann::ordered_json j = {{"output", *out},
                                      {"levels", st.levels},
                                      {"terrain_tiles", st.terrainContents},
                                      {"cover_tiles", st.coverContents},
                                      {"leaf_triangles", st.triangles},
                                      {"plants", st.plants},
                                      {"grass_points", st.grass},
                                      {"buildings", st.buildings},
                                      {"roads", st.roads},
                                      {"root_error_m", st.rootErrorM},
                                      {"bytes", st.bytes},
                                      {"seconds", st.seconds}};
    std::printf("%s\n", j.dump().c_str());
    exitCode = 0;
  });
}

} // namespace macchia::app
