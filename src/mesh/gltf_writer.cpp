#include "mesh/gltf_writer.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

namespace macchia::mesh {

namespace {

using json = nlohmann::ordered_json;

class GlbBuilder {
public:
  // Appends bytes to the binary chunk (4-byte aligned) and returns a bufferView index.
  int view(const void* data, std::size_t bytes, int target) {
    while (bin_.size() % 4)
      bin_.push_back(0);
    const std::size_t offset = bin_.size();
    bin_.insert(bin_.end(), static_cast<const char*>(data), static_cast<const char*>(data) + bytes);
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    views_.push_back(v);
    return int(views_.size() - 1);
  }
  int accessor(int view, int componentType, std::size_t count, const char* type, json min = nullptr,
               json max = nullptr) {
    json a = {
        {"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}};
    if (!min.is_null()) a["min"] = min, a["max"] = max;
    accessors_.push_back(a);
    return int(accessors_.size() - 1);
  }
  json& views() { return views_; }
  json& accessors() { return accessors_; }
  std::vector<char>& bin() { return bin_; }

private:
  std::vector<char> bin_;
  json views_ = json::array(), accessors_ = json::array();
};

constexpr int kFloat = 5126, kUint32 = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

} // namespace

void writeTerrainGlb(const std::string& path, const TerrainMesh& mesh, const geo::LocalFrame* frame,
                     const GltfOptions& o) {
  GlbBuilder b;
  json meshes = json::array(), nodes = json::array(), sceneNodes = json::array();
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
  std::vector<std::vector<int>> nodeOf(mesh.tiles.size(), std::vector<int>(lods, -1));
  std::vector<json> pending(mesh.tiles.size() * lods);
  for (std::size_t level = 0; level < lods; ++level)
    for (std::size_t t = 0; t < mesh.tiles.size(); ++t) {
      const TileLod& lod = mesh.tiles[t].lods[level];
      // glTF axes: X east, Y up, Z south.
      std::vector<float> pos, nrm, uv;
      pos.reserve(lod.positions.size() * 3);
      float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                     std::numeric_limits<float>::max()};
      float hi[3] = {-lo[0], -lo[0], -lo[0]};
      for (std::size_t i = 0; i < lod.positions.size(); ++i) {
        const auto& p = lod.positions[i];
        const float q[3] = {p[0], p[2], -p[1]};
        for (int k = 0; k < 3; ++k) {
          pos.push_back(q[k]);
          lo[k] = std::min(lo[k], q[k]);
          hi[k] = std::max(hi[k], q[k]);
        }
        const auto& n = lod.normals[i];
        nrm.insert(nrm.end(), {n[0], n[2], -n[1]});
        uv.insert(uv.end(), {lod.uvs[i][0], lod.uvs[i][1]});
      }
      const std::size_t n = lod.positions.size();
      const int ap = b.accessor(b.view(pos.data(), pos.size() * 4, kArrayBuffer), kFloat, n, "VEC3",
                                {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]});
      const int an =
          b.accessor(b.view(nrm.data(), nrm.size() * 4, kArrayBuffer), kFloat, n, "VEC3");
      const int at = b.accessor(b.view(uv.data(), uv.size() * 4, kArrayBuffer), kFloat, n, "VEC2");
      const std::uint32_t maxIndex =
          lod.indices.empty() ? 0 : *std::max_element(lod.indices.begin(), lod.indices.end());
      const int ai =
          b.accessor(b.view(lod.indices.data(), lod.indices.size() * 4, kElementArrayBuffer),
                     kUint32, lod.indices.size(), "SCALAR", {0}, {maxIndex});
      const std::string name = o.name + "_" + std::to_string(mesh.tiles[t].col) + "_" +
                               std::to_string(mesh.tiles[t].row) + "_lod" + std::to_string(level);
      meshes.push_back({{"name", name},
                        {"primitives",
                         {{{"attributes", {{"POSITION", ap}, {"NORMAL", an}, {"TEXCOORD_0", at}}},
                           {"indices", ai},
                           {"material", material},
                           {"mode", 4}}}}});
      nodes.push_back({{"name", name},
                       {"mesh", int(meshes.size() - 1)},
                       {"extras",
                        {{"tile", {mesh.tiles[t].col, mesh.tiles[t].row}},
                         {"lod", level},
                         {"error_bound_m", lod.errorBoundM}}}});
      nodeOf[t][level] = int(nodes.size() - 1);
    }
  for (std::size_t t = 0; t < mesh.tiles.size(); ++t) {
    json& n0 = nodes[std::size_t(nodeOf[t][0])];
    if (lods > 1) {
      json ids = json::array(), cover = json::array();
      for (std::size_t level = 1; level < lods; ++level)
        ids.push_back(nodeOf[t][level]);
      // Screen coverage at which each LOD takes over (LOD 0 above the first value).
      for (std::size_t level = 0; level + 1 < lods; ++level)
        cover.push_back(0.5 / double(1u << level));
      n0["extensions"] = {{"MSFT_lod", {{"ids", ids}}}};
      n0["extras"]["MSFT_screencoverage"] = cover;
    }
    sceneNodes.push_back(nodeOf[t][0]);
  }

  json asset = {{"version", "2.0"}, {"generator", "Macchia"}};
  json extras = {{"units", "metres"},
                 {"axes", "x east, y up, z south of the frame origin"},
                 {"tiles", {mesh.cols, mesh.rows}},
                 {"tile_m", mesh.tileM},
                 {"lod_error_bounds_m", mesh.boundsM}};
  if (frame) {
    extras["origin_lat"] = frame->originLat();
    extras["origin_lon"] = frame->originLon();
    extras["crs"] = frame->crsName();
  }
  asset["extras"] = extras;
  json root = {{"asset", asset}};
  if (lods > 1) root["extensionsUsed"] = {"MSFT_lod"};
  root["scene"] = 0;
  root["scenes"] = {{{"name", o.name}, {"nodes", sceneNodes}}};
  root["nodes"] = nodes;
  root["meshes"] = meshes;
  root["materials"] = materials;
  if (!images.empty()) {
    root["images"] = images;
    root["samplers"] = samplers;
    root["textures"] = textures;
  }
  root["accessors"] = b.accessors();
  root["bufferViews"] = b.views();
  while (b.bin().size() % 4)
    b.bin().push_back(0);
  root["buffers"] = {{{"byteLength", b.bin().size()}}};

  std::string text = root.dump();
  while (text.size() % 4)
    text.push_back(' ');
  const std::uint32_t total =
      12 + 8 + std::uint32_t(text.size()) + 8 + std::uint32_t(b.bin().size());
  std::ofstream f(path, std::ios::binary);
  auto u32 = [&](std::uint32_t v) { f.write(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67); // "glTF"
  u32(2);
  u32(total);
  u32(std::uint32_t(text.size()));
  u32(0x4E4F534A); // "JSON"
  f.write(text.data(), std::streamsize(text.size()));
  u32(std::uint32_t(b.bin().size()));
  u32(0x004E4942); // "BIN\0"
  f.write(b.bin().data(), std::streamsize(b.bin().size()));
  if (!f) throw InputError("output: cannot write " + path);
}

} // namespace macchia::mesh
