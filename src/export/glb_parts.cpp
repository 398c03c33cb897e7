#include "export/glb_parts.hpp"

#include "geo/colour_space.hpp"
#include "io/image_file.hpp"

#include <cmath>

namespace macchia::exporting {

using mesh::GlbBuilder;
using mesh::kArrayBuffer;
using mesh::kFloat;
using mesh::kUint32;

GltfDoc::GltfDoc() {
  samplers.push_back(
      {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}});
  samplers.push_back(
      {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}});
}

int GltfDoc::addImage(const io::Image8& img, const std::string& name, int sampler) {
  if (imageUri) {
    images.push_back({{"uri", imageUri(img)}, {"mimeType", "image/png"}, {"name", name}});
  } else {
    const auto png = io::encodePng(img);
    images.push_back({{"bufferView", b.view(png.data(), png.size(), 0)},
                      {"mimeType", "image/png"},
                      {"name", name}});
  }
  textures.push_back({{"source", int(images.size() - 1)}, {"sampler", sampler}});
  return int(textures.size() - 1);
}

void GltfDoc::write(const std::string& path, json& root) {
  root["nodes"] = nodes;
  root["meshes"] = meshes;
  if (!materials.empty()) root["materials"] = materials;
  if (!images.empty()) {
    root["images"] = images;
    root["samplers"] = samplers;
    root["textures"] = textures;
  }
  b.write(path, root);
}

int positionsAccessor(GlbBuilder& b, const std::vector<std::array<float, 3>>& p) {
  std::array<float, 3> lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const auto& v : p)
    for (std::size_t k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  return b.accessor(b.attributeView(p.data(), p.size(), 12, kArrayBuffer), kFloat, p.size(), "VEC3",
                    {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]});
}

int normalsAccessor(GlbBuilder& b, const std::vector<std::array<float, 3>>& n) {
  return b.accessor(b.attributeView(n.data(), n.size(), 12, kArrayBuffer), kFloat, n.size(),
                    "VEC3");
}

int vec2Accessor(GlbBuilder& b, const std::vector<float>& uv) {
  return b.accessor(b.attributeView(uv.data(), uv.size() / 2, 8, kArrayBuffer), kFloat,
                    uv.size() / 2, "VEC2");
}

int indicesAccessor(GlbBuilder& b, const std::vector<std::uint32_t>& idx) {
  std::uint32_t lo = idx.empty() ? 0 : idx[0], hi = 0;
  for (auto i : idx)
    lo = std::min(lo, i), hi = std::max(hi, i);
  return b.accessor(b.indexView(idx.data(), idx.size(), std::size_t(hi) + 1), kUint32, idx.size(),
                    "SCALAR", {lo}, {hi});
}

json instancing(GlbBuilder& b, std::vector<std::array<float, 3>>&& t, std::vector<float>&& angle,
                std::vector<float>&& scale, std::vector<float>&& across,
                std::vector<float>&& depth) {
  const std::size_t n = t.size();
  const int at = b.accessor(b.attributeView(t.data(), n, 12, 0), kFloat, n, "VEC3");
  t = {};
  std::vector<float> v;
  v.reserve(4 * n);
  for (std::size_t i = 0; i < n; ++i)
    v.insert(v.end(), {0.0f, std::sin(angle[i] * 0.5f), 0.0f, std::cos(angle[i] * 0.5f)});
  angle = {};
  const int ar = b.accessor(b.attributeView(v.data(), n, 16, 0), kFloat, n, "VEC4");
  v.clear();
  for (std::size_t i = 0; i < n; ++i)
    v.insert(v.end(), {across.empty() ? scale[i] : across[i], scale[i],
                       depth.empty() ? (across.empty() ? scale[i] : across[i]) : depth[i]});
  scale = {};
  across = {};
  depth = {};
  const int as = b.accessor(b.attributeView(v.data(), n, 12, 0), kFloat, n, "VEC3");
  return {{"EXT_mesh_gpu_instancing",
           {{"attributes", {{"TRANSLATION", at}, {"ROTATION", ar}, {"SCALE", as}}}}}};
}

namespace {
struct InstanceScale {
  float x, y, z;
};
InstanceScale scaleOf(std::size_t i, const std::vector<float>& scale,
                      const std::vector<float>& across, const std::vector<float>& depth) {
  const float x = across.empty() ? scale[i] : across[i];
  return {x, scale[i], depth.empty() ? x : depth[i]};
}
} // namespace

json plainInstanceNodes(GltfDoc& d, int mesh, const std::string& name,
                        const std::vector<std::array<float, 3>>& t, const std::vector<float>& angle,
                        const std::vector<float>& scale, const std::vector<float>& across,
                        const std::vector<float>& depth) {
  json children = json::array();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const InstanceScale s = scaleOf(i, scale, across, depth);
    d.nodes.push_back(
        {{"name", name + " " + std::to_string(i + 1)},
         {"mesh", mesh},
         {"translation", {t[i][0], t[i][1], t[i][2]}},
         {"rotation", {0.0f, std::sin(angle[i] * 0.5f), 0.0f, std::cos(angle[i] * 0.5f)}},
         {"scale", {s.x, s.y, s.z}}});
    children.push_back(int(d.nodes.size() - 1));
  }
  return children;
}

void bakeInstances(const std::vector<std::array<float, 3>>& pos,
                   const std::vector<std::array<float, 3>>& nrm,
                   const std::vector<std::uint32_t>& idx,
                   const std::vector<std::array<float, 3>>& t, const std::vector<float>& angle,
                   const std::vector<float>& scale, const std::vector<float>& across,
                   const std::vector<float>& depth, std::vector<std::array<float, 3>>& outPos,
                   std::vector<std::array<float, 3>>& outNrm, std::vector<std::uint32_t>& outIdx) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    const InstanceScale s = scaleOf(i, scale, across, depth);
    // The quaternion (0, sin a/2, 0, cos a/2) of instancing(): a turn about +Y.
    const float c = std::cos(angle[i]), sn = std::sin(angle[i]);
    auto turn = [&](float x, float y, float z) {
      return std::array<float, 3>{c * x + sn * z, y, -sn * x + c * z};
    };
    const auto first = std::uint32_t(outPos.size());
    for (std::size_t k = 0; k < pos.size(); ++k) {
      const auto p = turn(pos[k][0] * s.x, pos[k][1] * s.y, pos[k][2] * s.z);
      outPos.push_back({p[0] + t[i][0], p[1] + t[i][1], p[2] + t[i][2]});
      // Normals by the inverse scale (the inverse transpose of a diagonal), renormalised.
      auto n = turn(nrm[k][0] / s.x, nrm[k][1] / s.y, nrm[k][2] / s.z);
      const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      outNrm.push_back(std::isfinite(len) && len > 0
                           ? std::array<float, 3>{n[0] / len, n[1] / len, n[2] / len}
                           : nrm[k]);
    }
    for (const std::uint32_t v : idx)
      outIdx.push_back(first + v);
  }
}

void inGltfAxes(const town::UnitMesh& m, std::vector<std::array<float, 3>>& pos,
                std::vector<std::array<float, 3>>& nrm, std::vector<std::uint32_t>& idx) {
  for (std::size_t k = 0; k < m.positions.size(); ++k) {
    pos.push_back(gl(m.positions[k][0], m.positions[k][1], m.positions[k][2]));
    nrm.push_back(gl(m.normals[k][0], m.normals[k][1], m.normals[k][2]));
  }
  idx = m.indices;
}

PlantMaterials addPlantMaterials(GltfDoc& d, const std::string& name, models::Archetype archetype,
                                 std::uint64_t seed) {
  PlantMaterials m;
  const auto tex = models::makePlantTextures(archetype, seed);
  if (tex.bark.pixels.empty()) {
    d.materials.push_back(
        {{"name", name},
         {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.9}}}});
    m.plain = int(d.materials.size() - 1);
    return m;
  }
  d.materials.push_back(
      {{"name", name + " bark"},
       {"pbrMetallicRoughness",
        {{"baseColorTexture", {{"index", d.addImage(tex.bark, name + " bark", 1)}}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 0.95}}}});
  m.bark = int(d.materials.size() - 1);
  d.materials.push_back(
      {{"name", name + " leaves"},
       {"alphaMode", "MASK"},
       {"alphaCutoff", 0.5},
       {"doubleSided", true},
       {"pbrMetallicRoughness",
        {{"baseColorTexture", {{"index", d.addImage(tex.leaves, name + " leaves", 0)}}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 0.8}}}});
  m.leaves = int(d.materials.size() - 1);
  return m;
}

int addPlantMesh(GltfDoc& d, const std::string& name, const models::PlantMesh& lod,
                 const PlantMaterials& mats) {
  std::vector<std::array<float, 3>> pos, nrm;
  std::vector<float> col, uv;
  for (std::size_t i = 0; i < lod.positions.size(); ++i) {
    pos.push_back(gl(lod.positions[i][0], lod.positions[i][1], lod.positions[i][2]));
    nrm.push_back(gl(lod.normals[i][0], lod.normals[i][1], lod.normals[i][2]));
    for (std::size_t k = 0; k < 3; ++k)
      col.push_back(float(geo::srgb8ToLinear(lod.colours[i][k]))); // linear
    uv.insert(uv.end(), {lod.uvs[i][0], lod.uvs[i][1]});
  }
  json attributes = {
      {"POSITION", positionsAccessor(d.b, pos)},
      {"NORMAL", normalsAccessor(d.b, nrm)},
      {"COLOR_0", d.b.accessor(d.b.attributeView(col.data(), col.size() / 3, 12, kArrayBuffer),
                               kFloat, pos.size(), "VEC3")}};
  if (mats.plain < 0) attributes["TEXCOORD_0"] = vec2Accessor(d.b, uv);
  // One primitive per material: a triangle's vertices share theirs.
  std::vector<std::uint32_t> solid, leaves;
  for (std::size_t k = 0; k < lod.indices.size(); k += 3) {
    auto& into = lod.materials[lod.indices[k]] == models::Material::Leaves ? leaves : solid;
    into.insert(into.end(), lod.indices.begin() + std::ptrdiff_t(k),
                lod.indices.begin() + std::ptrdiff_t(k + 3));
  }
  json primitives = json::array();
  if (!solid.empty())
    primitives.push_back({{"attributes", attributes},
                          {"indices", indicesAccessor(d.b, solid)},
                          {"material", mats.plain >= 0 ? mats.plain : mats.bark}});
  if (!leaves.empty())
    primitives.push_back({{"attributes", attributes},
                          {"indices", indicesAccessor(d.b, leaves)},
                          {"material", mats.leaves}});
  d.meshes.push_back({{"name", name}, {"primitives", primitives}});
  return int(d.meshes.size() - 1);
}

int addColourMaterial(GltfDoc& d, const std::string& name, const std::array<std::uint8_t, 3>& c,
                      double roughness) {
  d.materials.push_back(
      {{"name", name},
       {"pbrMetallicRoughness",
        {{"baseColorFactor",
          {geo::srgb8ToLinear(c[0]), geo::srgb8ToLinear(c[1]), geo::srgb8ToLinear(c[2]), 1.0}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", roughness}}}});
  return int(d.materials.size() - 1);
}

int addPlainMesh(GltfDoc& d, const std::string& name, const std::vector<std::array<float, 3>>& pos,
                 const std::vector<std::array<float, 3>>& nrm,
                 const std::vector<std::uint32_t>& idx, int material) {
  d.meshes.push_back(
      {{"name", name},
       {"primitives",
        {{{"attributes",
           {{"POSITION", positionsAccessor(d.b, pos)}, {"NORMAL", normalsAccessor(d.b, nrm)}}},
          {"indices", indicesAccessor(d.b, idx)},
          {"material", material}}}}});
  return int(d.meshes.size() - 1);
}

namespace {
// The local-to-glTF mapping given, else gl().
PlaceFn orGl(const PlaceFn& f) {
  if (f) return f;
  return [](double x, double y, double z) { return gl(float(x), float(y), float(z)); };
}
std::array<float, 3> linearOf(const std::array<std::uint8_t, 3>& c) {
  return {geo::srgb8ToLinear(c[0]), geo::srgb8ToLinear(c[1]), geo::srgb8ToLinear(c[2])};
}
} // namespace

int addFootprintMesh(GltfDoc& d, const std::string& name,
                     const std::vector<const town::Footprint*>& footprints, const PlaceFn& place,
                     const PlaceFn& turn) {
  const PlaceFn at = orGl(place), dir = orGl(turn);
  std::vector<std::array<float, 3>> pos, nrm, col;
  std::vector<std::uint32_t> idx;
  for (const town::Footprint* f : footprints) {
    if (!f->drawn || f->indices.empty()) continue;
    const auto wall = linearOf(f->wall), roof = linearOf(f->roofColour);
    const auto base = std::uint32_t(pos.size());
    for (const town::FootprintVertex& v : f->vertices) {
      pos.push_back(at(v.x, v.y, v.z));
      nrm.push_back(dir(v.nx, v.ny, v.nz));
      col.push_back(v.kind == town::FaceKind::Wall ? wall : roof);
    }
    for (std::uint32_t k : f->indices)
      idx.push_back(base + k);
  }
  return addColouredMesh(d, name, pos, nrm, col, idx);
}

int addColouredMesh(GltfDoc& d, const std::string& name,
                    const std::vector<std::array<float, 3>>& pos,
                    const std::vector<std::array<float, 3>>& nrm,
                    const std::vector<std::array<float, 3>>& col,
                    const std::vector<std::uint32_t>& idx) {
  if (idx.empty()) return -1;
  const int material = addColourMaterial(d, name, {255, 255, 255}, 0.85);
  const int colours =
      d.b.accessor(d.b.attributeView(col.data(), col.size(), 12, mesh::kArrayBuffer), mesh::kFloat,
                   col.size(), "VEC3");
  d.meshes.push_back({{"name", name},
                      {"primitives",
                       {{{"attributes",
                          {{"POSITION", positionsAccessor(d.b, pos)},
                           {"NORMAL", normalsAccessor(d.b, nrm)},
                           {"COLOR_0", colours}}},
                         {"indices", indicesAccessor(d.b, idx)},
                         {"material", material}}}}});
  return int(d.meshes.size() - 1);
}

int addRoadMesh(GltfDoc& d, const std::string& name, const std::vector<const town::Road*>& roads,
                const PlaceFn& place, const PlaceFn& turn) {
  const PlaceFn at = orGl(place), dir = orGl(turn);
  std::vector<std::array<float, 3>> pos, nrm, col;
  std::vector<std::uint32_t> idx;
  for (const town::Road* r : roads) {
    const std::array<float, 3> lin = linearOf(town::surfaceColour(r->surface));
    const auto base = std::uint32_t(pos.size());
    for (const town::RoadVertex& v : r->vertices) {
      pos.push_back(at(v.x, v.y, v.z));
      nrm.push_back(dir(v.nx, v.ny, v.nz));
      col.push_back(lin);
    }
    for (std::uint32_t k : r->indices)
      idx.push_back(base + k);
  }
  return addColouredMesh(d, name, pos, nrm, col, idx);
}

} // namespace macchia::exporting
