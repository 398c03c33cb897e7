#include "tiles/terrain_tree.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <meshoptimizer.h>
#include <unordered_map>

namespace macchia::tiles {

TerrainTree terrainTree(const std::vector<bundle::TileData>& tiles) {
  if (tiles.empty()) throw InputError("terrain.glb: the bundle has no terrain tiles");
  int cols = 0, rows = 0;
  for (const auto& t : tiles)
    cols = std::max(cols, t.col + 1), rows = std::max(rows, t.row + 1);
  TerrainTree tree;
  while ((1 << (tree.levels - 1)) < std::max(cols, rows))
    ++tree.levels;
  const int leafLevel = tree.levels - 1;
  const int lods = int(tiles.front().lods.size());
  // Leaf tiles by position, and the extent of every tile.
  std::map<std::pair<int, int>, int> at;
  for (std::size_t i = 0; i < tiles.size(); ++i)
    at[{tiles[i].col, tiles[i].row}] = int(i);
  // Top down, breadth first: parents before children.
  tree.nodes.push_back({});
  tree.nodes[0].span = 1 << leafLevel;
  for (std::size_t n = 0; n < tree.nodes.size(); ++n) {
    TerrainNode& node = tree.nodes[n];
    const int k = leafLevel - node.level; // levels above the leaves
    node.sourceLod = std::min(k, lods - 1);
    node.simplified = k >= lods;
    bool any = false;
    for (const auto& [pos, i] : at) {
      if (pos.first < node.col * node.span || pos.first >= (node.col + 1) * node.span ||
          pos.second < node.row * node.span || pos.second >= (node.row + 1) * node.span)
        continue;
      const auto& t = tiles[std::size_t(i)];
      const double e = t.lods[std::size_t(node.sourceLod)].errorBoundM;
      node.errorM = std::max(node.errorM, node.simplified ? e * std::ldexp(1.0, k - lods + 1) : e);
      if (!any)
        node.minX = t.boxMin[0], node.minY = t.boxMin[1], node.maxX = t.boxMax[0],
        node.maxY = t.boxMax[1];
      node.minX = std::min(node.minX, double(t.boxMin[0]));
      node.minY = std::min(node.minY, double(t.boxMin[1]));
      node.maxX = std::max(node.maxX, double(t.boxMax[0]));
      node.maxY = std::max(node.maxY, double(t.boxMax[1]));
      any = true;
      if (k == 0) node.tile = i;
    }
    node.skirtM = 2 * node.errorM + 1;
    if (k == 0) continue;
    const int childSpan = node.span / 2, level = node.level, col = node.col, row = node.row;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        TerrainNode c;
        c.level = level + 1;
        c.col = col * 2 + dx;
        c.row = row * 2 + dy;
        c.span = childSpan;
        bool has = false;
        for (const auto& [pos, i] : at)
          has = has || (pos.first >= c.col * childSpan && pos.first < (c.col + 1) * childSpan &&
                        pos.second >= c.row * childSpan && pos.second < (c.row + 1) * childSpan);
        if (!has) continue;
        tree.nodes[n].children.push_back(int(tree.nodes.size()));
        tree.nodes.push_back(c); // `node` dangles from here on
      }
  }
  return tree;
}

namespace {

// Walls down from every border edge (an edge of one triangle), facing out.
void addSkirt(NodeMesh& m, float depthM) {
  std::unordered_map<std::uint64_t, int> edges;
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (std::size_t t = 0; t < m.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e)
      ++edges[key(m.indices[t + std::size_t(e)], m.indices[t + std::size_t((e + 1) % 3)])];
  const std::size_t triangles = m.indices.size();
  std::unordered_map<std::uint32_t, std::uint32_t> lowered;
  auto low = [&](std::uint32_t v) {
    auto [it, fresh] = lowered.try_emplace(v, std::uint32_t(m.positions.size()));
    if (fresh) {
      auto p = m.positions[v];
      p[2] -= depthM;
      m.positions.push_back(p);
      m.normals.push_back(m.normals[v]);
      m.uvs.push_back(m.uvs[v]);
    }
    return it->second;
  };
  for (std::size_t t = 0; t < triangles; t += 3)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = m.indices[t + std::size_t(e)],
                          b = m.indices[t + std::size_t((e + 1) % 3)];
      if (edges[key(a, b)] != 1) continue;
      // The triangle's inside is left of a -> b (counter-clockwise from above).
      const std::uint32_t la = low(a), lb = low(b);
      m.indices.insert(m.indices.end(), {la, lb, b, la, b, a});
    }
}

} // namespace

NodeMesh nodeMesh(const std::vector<bundle::TileData>& tiles, const TerrainTree& tree, int index,
                  double& errorM, const WaterLevel& waterLevel) {
  const TerrainNode& node = tree.nodes[std::size_t(index)];
  NodeMesh m;
  for (const auto& t : tiles) {
    if (t.col < node.col * node.span || t.col >= (node.col + 1) * node.span ||
        t.row < node.row * node.span || t.row >= (node.row + 1) * node.span)
      continue;
    const auto& l = t.lods[std::size_t(node.sourceLod)];
    const auto base = std::uint32_t(m.positions.size());
    for (std::size_t v = 0; v + 8 <= l.vertices.size(); v += 8) {
      const float* p = &l.vertices[v];
      m.positions.push_back({p[0], p[1], p[2]});
      m.normals.push_back({p[3], p[4], p[5]});
      m.uvs.push_back({p[6], p[7]});
    }
    for (auto i : l.indices)
      m.indices.push_back(base + i);
  }
  errorM = 0;
  for (const auto& t : tiles)
    if (t.col >= node.col * node.span && t.col < (node.col + 1) * node.span &&
        t.row >= node.row * node.span && t.row < (node.row + 1) * node.span)
      errorM = std::max(errorM, t.lods[std::size_t(node.sourceLod)].errorBoundM);
  // Tiles meet on shared border vertices: weld them, so that a merged mesh
  // is one surface (and simplifies as one).
  std::vector<unsigned int> remap(m.positions.size());
  const std::size_t unique =
      meshopt_generateVertexRemap(remap.data(), m.indices.data(), m.indices.size(),
                                  m.positions.data(), m.positions.size(), sizeof(m.positions[0]));
  NodeMesh w;
  w.positions.resize(unique);
  w.normals.resize(unique);
  w.uvs.resize(unique);
  for (std::size_t v = 0; v < remap.size(); ++v) {
    w.positions[remap[v]] = m.positions[v];
    w.normals[remap[v]] = m.normals[v];
    w.uvs[remap[v]] = m.uvs[v];
  }
  w.indices.resize(m.indices.size());
  meshopt_remapIndexBuffer(w.indices.data(), m.indices.data(), m.indices.size(), remap.data());
  std::vector<WaterAt> level;
  auto underWater = [&](std::size_t v) {
    return v < level.size() && w.positions[v][2] < level[v].levelM;
  };
  if (waterLevel) {
    level.resize(w.positions.size());
    for (std::size_t v = 0; v < level.size(); ++v)
      level[v] = waterLevel(w.positions[v][0], w.positions[v][1]);
  }
  if (node.simplified) {
    // Twice the level below's error, per level above the coarsest LOD; the
    // error meshoptimizer reports (relative to the mesh's extent) is added
    // to the source's bound.
    const double scale =
        meshopt_simplifyScale(&w.positions[0][0], w.positions.size(), sizeof(w.positions[0]));
    const double target = node.errorM - errorM;
    // The water's triangles and the land's, apart: a vertex on their shared
    // shore gets a twin for the water's, so that each part's shore is its
    // border, which the simplification keeps; the twins are welded back after.
    const std::size_t original = w.positions.size();
    std::vector<std::uint32_t> land, water;
    std::vector<std::uint32_t> twin;
    if (waterLevel) {
      std::vector<char> wet(original), onLand(original, 0);
      for (std::size_t v = 0; v < original; ++v)
        wet[v] = underWater(v);
      std::vector<char> wetTri(w.indices.size() / 3);
      for (std::size_t t = 0; t < wetTri.size(); ++t) {
        wetTri[t] = wet[w.indices[3 * t]] && wet[w.indices[3 * t + 1]] && wet[w.indices[3 * t + 2]];
        if (!wetTri[t])
          for (int k = 0; k < 3; ++k)
            onLand[w.indices[3 * t + std::size_t(k)]] = 1;
      }
      std::vector<std::uint32_t> twinOf(original, ~0u);
      for (std::size_t t = 0; t < wetTri.size(); ++t)
        for (int k = 0; k < 3; ++k) {
          std::uint32_t i = w.indices[3 * t + std::size_t(k)];
          if (wetTri[t] && onLand[i]) {
            if (twinOf[i] == ~0u) {
              twinOf[i] = std::uint32_t(w.positions.size());
              twin.push_back(i);
              w.positions.push_back(w.positions[i]);
              w.normals.push_back(w.normals[i]);
              w.uvs.push_back(w.uvs[i]);
              level.push_back(level[i]);
            }
            i = twinOf[i];
          }
          (wetTri[t] ? water : land).push_back(i);
        }
    } else {
      land = w.indices;
    }
    float reached = 0;
    auto simplify = [&](std::vector<std::uint32_t>& part) {
      if (part.empty()) return;
      std::vector<std::uint32_t> out(part.size());
      float r = 0;
      out.resize(meshopt_simplify(out.data(), part.data(), part.size(), &w.positions[0][0],
                                  w.positions.size(), sizeof(w.positions[0]), 0,
                                  float(std::max(0.0, target) / scale), meshopt_SimplifyLockBorder,
                                  &r));
      if (!out.empty()) part = std::move(out);
      reached = std::max(reached, r);
    };
    simplify(land);
    simplify(water);
    w.indices = std::move(land);
    w.indices.insert(w.indices.end(), water.begin(), water.end());
    for (auto& i : w.indices)
      if (i >= original) i = twin[i - original]; // the shore's twins welded back
    errorM += double(reached) * scale;
    // Drop the vertices no triangle uses any more.
    std::vector<unsigned int> keep(w.positions.size());
    const std::size_t n = meshopt_optimizeVertexFetchRemap(keep.data(), w.indices.data(),
                                                           w.indices.size(), w.positions.size());
    NodeMesh c;
    c.positions.resize(n);
    c.normals.resize(n);
    c.uvs.resize(n);
    for (std::size_t v = 0; v < keep.size(); ++v)
      if (keep[v] != ~0u)
        c.positions[keep[v]] = w.positions[v], c.normals[keep[v]] = w.normals[v],
        c.uvs[keep[v]] = w.uvs[v];
    std::vector<WaterAt> keptLevel(level.empty() ? 0 : n);
    for (std::size_t v = 0; v < keep.size(); ++v)
      if (keep[v] != ~0u && !level.empty()) keptLevel[keep[v]] = level[v];
    level = std::move(keptLevel);
    for (auto& i : w.indices)
      i = keep[i];
    c.indices = std::move(w.indices);
    w = std::move(c);
  }
  // The bed away from the shore sinks (the shore's own vertices stay, so the
  // water still meets the land where it does).
  for (std::size_t v = 0; v < level.size(); ++v)
    if (underWater(v))
      w.positions[v][2] = std::min(
          w.positions[v][2], float(level[v].levelM - std::min(level[v].sinkM, kTileWaterDepthM)));
  addSkirt(w, float(2 * errorM + 1));
  return w;
}

} // namespace macchia::tiles
