#pragma once
// `macchia export-tiles BUNDLE -o DIR`: the bundle as an OGC 3D Tiles 1.1
// tileset with a page that flies over it offline.
//
// DIR/tileset.json  the tree: the terrain quadtree (tiles/terrain_tree.hpp,
//                   REPLACE), its leaves refined by ADD into cover blocks
//                   (plants and buildings instanced, grass as points);
// DIR/tiles/*.glb   the contents, placed on the globe vertex by vertex;
// DIR/models/       the plant models and town meshes every cover block uses;
// DIR/macchia.json  the frame on the globe, the light, camera paths;
// DIR/light/        the sky and air tables and grids the page lights with;
// DIR/index.html    the page, with its renderer under DIR/lib/.
#include "tiles/web_assets.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace macchia::tiles {

struct ExportOptions {
  std::filesystem::path bundle, out;
  bool force = false;
  int maxTexturePx = 512;         // a terrain content's colour-map window, pixels a side (64..4096)
  double coverBlockM = 256;       // a cover block's side, metres (a multiple of the scatter region)
  int grassPerBlock = 1500;       // grass points a block keeps at most (every k-th)
  int modelLod = 1;               // the plant models' LOD in the tiles (0 finest .. 2)
  std::vector<std::string> paths; // `macchia walk` path files to bake for the page's player
};

struct ExportStats {
  std::size_t terrainContents = 0, coverContents = 0, bytes = 0;
  std::size_t plants = 0, grass = 0, buildings = 0, roads = 0, triangles = 0;
  int levels = 0;
  double seconds = 0, rootErrorM = 0;
};

ExportStats exportTiles(const ExportOptions& options);

} // namespace macchia::tiles
