#include "mesh/gltf_writer.hpp"

#include "geo/error.hpp"
#include "mesh/glb_builder.hpp"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>

namespace macchia::mesh {

using json = nlohmann::ordered_json;

void writeTerrainGlb(const std::string& path, const TerrainMesh& mesh, const GltfOptions& o) {
  GlbBuilder b;
  b.textLists = true; // views and accessors as text (see below), from the first one
  json sceneNodes = json::array();
  int material = -1;
  json images = json::array(), textures = json::array(), materials = json::array(),
       samplers = json::array();
  if (!o.baseColourPng.empty()) {
    const int v = b.view(o.baseColourPng.data(), o.baseColourPng.size(), 0);
    images.push_back({{"bufferView", v}, {"mimeType", "image/png"}, {"name", "colormap"}});
    samplers.push_back(
        {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}});
    textures.push_back({{"source", 0}, {"sampler", 0}});
    materials.push_back({{"name", "terrain colour map"},
                         {"pbrMetallicRoughness",
                          {{"baseColorTexture", {{"index", 0}}},
                           {"metallicFactor", 0.0},
                           {"roughnessFactor", 0.95}}}});
  } else {
    materials.push_back({{"name", "terrain"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.62, 0.55, 0.42, 1.0}},
                           {"metallicFactor", 0.0},
                           {"roughnessFactor", 0.95}}}});
  }
  material = 0;

  // LOD 0 nodes first (indices 0..tiles-1), then the coarser ones.
  const std::size_t lods = mesh.tiles.empty() ? 0 : mesh.tiles[0].lods.size();
  const std::size_t tileCount = mesh.tiles.size();
  // Node and mesh k * tiles + t are tile t at LOD k. Every list of the JSON
  // is kept as text (an island's 80,000 meshes made ~0.5 GB of objects).
  JsonListText meshText;
  // The mesh data is streamed into the file at the end, tile by tile, in
  // the order its views are reserved here: it is never held a second time.
  for (std::size_t level = 0; level < lods; ++level)
    for (std::size_t t = 0; t < mesh.tiles.size(); ++t) {
      const TileLod& lod = mesh.tiles[t].lods[level];
      // glTF axes: X east, Y up, Z south.
      float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                     std::numeric_limits<float>::max()};
      float hi[3] = {-lo[0], -lo[0], -lo[0]};
      for (const auto& p : lod.positions) {
        const float q[3] = {p[0], p[2], -p[1]};
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], q[k]);
          hi[k] = std::max(hi[k], q[k]);
        }
      }
      const std::size_t n = lod.positions.size();
      const int ap = b.accessor(b.deferredView(n * 12, kArrayBuffer), kFloat, n, "VEC3",
                                {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]});
      const int an = b.accessor(b.deferredView(n * 12, kArrayBuffer), kFloat, n, "VEC3");
      const int at = b.accessor(b.deferredView(n * 8, kArrayBuffer), kFloat, n, "VEC2");
      const std::uint32_t maxIndex =
          lod.indices.empty() ? 0 : *std::max_element(lod.indices.begin(), lod.indices.end());
      const int ai = b.accessor(b.deferredView(lod.indices.size() * 4, kElementArrayBuffer),
                                kUint32, lod.indices.size(), "SCALAR", {0}, {maxIndex});
      const std::string name = o.name + "_" + std::to_string(mesh.tiles[t].col) + "_" +
                               std::to_string(mesh.tiles[t].row) + "_lod" + std::to_string(level);
      meshText.add(json({{"name", name},
                         {"primitives",
                          {{{"attributes", {{"POSITION", ap}, {"NORMAL", an}, {"TEXCOORD_0", at}}},
                            {"indices", ai},
                            {"material", material},
                            {"mode", 4}}}}})
                       .dump());
    }
  JsonListText nodeText;
  for (std::size_t level = 0; level < lods; ++level)
    for (std::size_t t = 0; t < tileCount; ++t) {
      const Tile& tile = mesh.tiles[t];
      json node = {{"name", o.name + "_" + std::to_string(tile.col) + "_" +
                                std::to_string(tile.row) + "_lod" + std::to_string(level)},
                   {"mesh", int(level * tileCount + t)},
                   {"extras",
                    {{"tile", {tile.col, tile.row}},
                     {"lod", level},
                     {"error_bound_m", tile.lods[level].errorBoundM}}}};
      if (level == 0 && lods > 1) {
        json ids = json::array(), cover = json::array();
        for (std::size_t k = 1; k < lods; ++k)
          ids.push_back(int(k * tileCount + t));
        // Screen coverage at which each LOD takes over (LOD 0 above the first value).
        for (std::size_t k = 0; k + 1 < lods; ++k)
          cover.push_back(0.5 / double(1u << k));
        node["extensions"] = {{"MSFT_lod", {{"ids", ids}}}};
        node["extras"]["MSFT_screencoverage"] = cover;
      }
      nodeText.add(node.dump());
    }
  for (std::size_t t = 0; t < tileCount; ++t)
    sceneNodes.push_back(int(t));

  json asset = {{"version", "2.0"}, {"generator", "Macchia"}};
  json extras = {{"units", "metres"},
                 {"axes", "x east, y up, z south of the frame origin"},
                 {"tiles", {mesh.cols, mesh.rows}},
                 {"tile_m", mesh.tileM},
                 {"lod_error_bounds_m", mesh.boundsM}};
  if (const auto& frame = o.frame) {
    extras["origin_lat"] = frame->originLat;
    extras["origin_lon"] = frame->originLon;
    extras["crs"] = frame->crs;
  }
  asset["extras"] = extras;
  json root = {{"asset", asset}};
  if (lods > 1) root["extensionsUsed"] = {"MSFT_lod"};
  root["scene"] = 0;
  root["scenes"] = {{{"name", o.name}, {"nodes", sceneNodes}}};
  root["nodes"] = "@macchia:nodes@";
  b.spliceList("@macchia:nodes@", nodeText.take());
  root["meshes"] = "@macchia:meshes@";
  b.spliceList("@macchia:meshes@", meshText.take());
  root["materials"] = std::move(materials);
  if (!images.empty()) {
    root["images"] = std::move(images);
    root["samplers"] = std::move(samplers);
    root["textures"] = std::move(textures);
  }
  b.writeStreamed(path, root, [&](std::ostream& out) {
    std::vector<float> pos, nrm, uv; // one tile's attributes, reused
    for (std::size_t level = 0; level < lods; ++level)
      for (const Tile& tile : mesh.tiles) {
        const TileLod& lod = tile.lods[level];
        pos.clear(), nrm.clear(), uv.clear();
        for (std::size_t i = 0; i < lod.positions.size(); ++i) {
          const auto& p = lod.positions[i];
          const auto& q = lod.normals[i];
          pos.insert(pos.end(), {p[0], p[2], -p[1]});
          nrm.insert(nrm.end(), {q[0], q[2], -q[1]});
          uv.insert(uv.end(), {lod.uvs[i][0], lod.uvs[i][1]});
        }
        for (const std::vector<float>* v : {&pos, &nrm, &uv})
          out.write(reinterpret_cast<const char*>(v->data()), std::streamsize(v->size() * 4));
        out.write(reinterpret_cast<const char*>(lod.indices.data()),
                  std::streamsize(lod.indices.size() * 4));
      }
  });
}

} // namespace macchia::mesh
