#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace macchia::mesh {

// One level of detail of one tile: local metres (x east, y north, z up).
struct TileLod {
  double errorBoundM = 1.0;
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<float, 3>> normals;
  std::vector<std::array<float, 2>> uvs; // planar over the whole terrain: (0,0) north-west
  std::vector<std::uint32_t> indices;    // counter-clockwise seen from above
  std::size_t triangles() const { return indices.size() / 3; }
};

struct Tile {
  int col = 0, row = 0;                  // tile position, row 0 at the north
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0; // extent in local metres
  std::vector<TileLod> lods;             // lods[0] finest
};

struct TerrainMesh {
  std::vector<Tile> tiles;
  int cols = 0, rows = 0;
  std::vector<double> boundsM; // error bound per LOD
  double tileM = 0;
  double maxErrorM = 0, rmsErrorM = 0; // LOD 0 against every DEM sample
  std::size_t triangles(int lod = 0) const;
  std::size_t vertices(int lod = 0) const;
};

} // namespace macchia::mesh
