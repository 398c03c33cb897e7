#pragma once
// The terrain as a quadtree for 3D Tiles: the bundle's tiles (LOD 0) are the
// leaves; a parent one level up is its children's LOD 1 merged, two levels
// up their LOD 2, and so on; above the coarsest LOD the merged coarsest
// meshes are simplified again (meshoptimizer, tile borders locked) to twice
// the error of the level below. Every node keeps the error bound it was
// meshed or simplified to (its 3D Tiles geometric error) and a skirt: its
// border walls hang below it, so that neighbours of different levels leave
// no crack.
#include "bundle/bundle.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace macchia::tiles {

struct NodeMesh {
  std::vector<std::array<float, 3>> positions, normals; // local metres (z up)
  std::vector<std::array<float, 2>> uvs;                // over the whole terrain, (0,0) north-west
  std::vector<std::uint32_t> indices;
};

struct TerrainNode {
  int level = 0;        // 0: the root
  int col = 0, row = 0; // at this level (row 0 at the north)
  int span = 1;         // leaf tiles across
  double errorM = 0;    // the mesh's error bound against the DEM
  double skirtM = 0;    // how far the skirt hangs
  int sourceLod = 0;    // the bundle LOD merged into it
  bool simplified = false;
  int tile = -1;                                 // a leaf's index into the bundle's tiles
  std::vector<int> children;                     // indices into TerrainTree::nodes
  double minX = 0, minY = 0, maxX = 0, maxY = 0; // extent, local metres
};

struct TerrainTree {
  std::vector<TerrainNode> nodes; // nodes[0] is the root; parents before children
  int levels = 1;
};

// The layout from the bundle's tiles (errors as meshed; a simplified node's
// is known once its mesh is made). Throws InputError when there are none.
TerrainTree terrainTree(const std::vector<bundle::TileData>& tiles);

// The water over a point (local x, y): its level (NaN where there is none)
// and how far its bed may sink there (0 at the shore).
struct WaterAt {
  double levelM = NAN, sinkM = 0;
};
using WaterLevel = std::function<WaterAt(float x, float y)>;

// The mesh of one node (merged, simplified, skirted), made on demand so that
// an island's tree never holds every level's meshes at once; `errorM` is set
// to its error bound. With `waterLevel`, a simplified node keeps what lies
// under water and what does not apart: the triangles wholly under water and
// the rest are simplified each with their shared shore locked, so that no
// coarse triangle spans from one breakwater to the next over the water; and
// the bed away from the shore sinks (WaterAt::sinkM, up to kTileWaterDepthM
// under the water), so that a client's depth buffer tells the water's surface
// (tile_content.hpp) from it even from afar.
constexpr double kTileWaterDepthM = 5.0;
NodeMesh nodeMesh(const std::vector<bundle::TileData>& tiles, const TerrainTree& tree, int node,
                  double& errorM, const WaterLevel& waterLevel = {});

} // namespace macchia::tiles
