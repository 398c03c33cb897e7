#include "export/scene_glb.hpp"

#include "geo/colour_space.hpp"
#include "io/image_file.hpp"
#include "mesh/glb_builder.hpp"
#include "models/plant_models.hpp"
#include "town/building_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace macchia::exporting {

namespace {

using json = nlohmann::ordered_json;
using mesh::GlbBuilder;
using mesh::kArrayBuffer;
using mesh::kElementArrayBuffer;
using mesh::kFloat;
using mesh::kUint32;

// Local (x east, y north, z up) to glTF (x east, y up, z south).
std::array<float, 3> gl(float x, float y, float z) {
  return {x, z, -y};
}

int positionsAccessor(GlbBuilder& b, const std::vector<std::array<float, 3>>& p) {
  std::array<float, 3> lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const auto& v : p)
    for (int k = 0; k < 3; ++k)
      lo[std::size_t(k)] = std::min(lo[std::size_t(k)], v[std::size_t(k)]),
      hi[std::size_t(k)] = std::max(hi[std::size_t(k)], v[std::size_t(k)]);
  return b.accessor(b.attributeView(p.data(), p.size(), 12, kArrayBuffer), kFloat, p.size(), "VEC3",
                    {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]});
}

int normalsAccessor(GlbBuilder& b, const std::vector<std::array<float, 3>>& n) {
  return b.accessor(b.attributeView(n.data(), n.size(), 12, kArrayBuffer), kFloat, n.size(),
                    "VEC3");
}

int indicesAccessor(GlbBuilder& b, const std::vector<std::uint32_t>& idx) {
  std::uint32_t lo = idx.empty() ? 0 : idx[0], hi = 0;
  for (auto i : idx)
    lo = std::min(lo, i), hi = std::max(hi, i);
  return b.accessor(b.indexView(idx.data(), idx.size(), std::size_t(hi) + 1), kUint32, idx.size(),
                    "SCALAR", {lo}, {hi});
}

// Instance transforms: translation (glTF axes), rotation about +Y, scale
// (across: `across`, or `scale` where it is empty; up: `scale`; along z:
// `depth`, else as across). Each array
// is encoded and freed before the next is made: on an island a species has
// millions of instances.
json instancing(GlbBuilder& b, std::vector<std::array<float, 3>>&& t, std::vector<float>&& angle,
                std::vector<float>&& scale, std::vector<float>&& across = {},
                std::vector<float>&& depth = {}) {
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

// A unit building mesh in glTF axes (x east, y up, z south).
void inGltfAxes(const town::UnitMesh& m, std::vector<std::array<float, 3>>& pos,
                std::vector<std::array<float, 3>>& nrm, std::vector<std::uint32_t>& idx) {
  for (std::size_t k = 0; k < m.positions.size(); ++k) {
    pos.push_back(gl(m.positions[k][0], m.positions[k][1], m.positions[k][2]));
    nrm.push_back(gl(m.normals[k][0], m.normals[k][1], m.normals[k][2]));
  }
  idx = m.indices;
}

} // namespace

SceneGlbStats writeSceneGlb(const std::string& path, const Scene& scene, const Georeferenced& geo,
                            const Meshing& m, const Scattering& cover,
                            const std::optional<Texturing>& texturing,
                            const geo::TerrainSurface& surface,
                            const std::vector<town::Building>& buildings, std::size_t maxGrass,
                            bool meshopt) {
  SceneGlbStats st;
  GlbBuilder b;
  b.meshopt = meshopt;
  json meshes = json::array(), nodes = json::array(), scene0 = json::array(),
       materials = json::array(), images = json::array(), textures = json::array(),
       samplers = json::array();
  // Sampler 0 clamps (the colour map, cut-outs), sampler 1 repeats (bark).
  samplers.push_back(
      {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}});
  samplers.push_back(
      {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}});
  auto addImage = [&](const io::Image8& img, const std::string& name, int sampler = 0) {
    const auto png = io::encodePng(img);
    images.push_back({{"bufferView", b.view(png.data(), png.size(), 0)},
                      {"mimeType", "image/png"},
                      {"name", name}});
    textures.push_back({{"source", int(images.size() - 1)}, {"sampler", sampler}});
    return int(textures.size() - 1);
  };

  // Terrain, LOD 0, with the colour map.
  json terrainMat = {
      {"name", "terrain"},
      {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.95}}}};
  if (texturing) {
    const auto& cm = texturing->splat.colourMap;
    io::Image8 img{cm.width(), cm.height(), 3, {}};
    for (const auto& p : cm.values())
      img.pixels.insert(img.pixels.end(), {p.r, p.g, p.b});
    terrainMat["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", addImage(img, "colormap")}};
  }
  materials.push_back(terrainMat);
  json terrainChildren = json::array();
  for (const auto& tile : m.mesh.tiles) {
    const auto& l = tile.lods[0];
    std::vector<std::array<float, 3>> pos, nrm;
    std::vector<float> uv;
    for (std::size_t i = 0; i < l.positions.size(); ++i) {
      pos.push_back(gl(l.positions[i][0], l.positions[i][1], l.positions[i][2]));
      nrm.push_back(gl(l.normals[i][0], l.normals[i][1], l.normals[i][2]));
      uv.insert(uv.end(), {l.uvs[i][0], l.uvs[i][1]});
    }
    const int ap = positionsAccessor(b, pos);
    const int an = normalsAccessor(b, nrm);
    const int at = b.accessor(b.attributeView(uv.data(), uv.size() / 2, 8, kArrayBuffer), kFloat,
                              pos.size(), "VEC2");
    meshes.push_back(
        {{"name", "terrain_" + std::to_string(tile.col) + "_" + std::to_string(tile.row)},
         {"primitives",
          {{{"attributes", {{"POSITION", ap}, {"NORMAL", an}, {"TEXCOORD_0", at}}},
            {"indices", indicesAccessor(b, l.indices)},
            {"material", 0}}}}});
    nodes.push_back({{"name", meshes.back()["name"]}, {"mesh", int(meshes.size() - 1)}});
    terrainChildren.push_back(int(nodes.size() - 1));
  }
  nodes.push_back({{"name", "terrain"}, {"children", terrainChildren}});
  scene0.push_back(int(nodes.size() - 1));

  // High cover: per species its bark and leaf materials, and one node per
  // model variant, its LOD 0 instanced at every plant drawn with it (the
  // renderer's choice: models::variantOf the plant's rotation).
  const auto ground = [&](double x, double y) { return float(surface.terrainM(x, y)); };
  json coverChildren = json::array();
  for (std::size_t s = 0; s < scene.scatter.species.size(); ++s) {
    const auto& sp = scene.scatter.species[s];
    if (!sp.def.highCover()) continue;
    const auto archetype = models::archetypeOf(sp.model, sp.def);
    const std::uint64_t seed = models::modelSeed(sp.def.name);
    const auto n = std::size_t(std::count_if(cover.plants.begin(), cover.plants.end(),
                                             [&](const auto& p) { return p.species == s; }));
    if (n == 0) continue;
    // Materials: plain (rocks: vertex colours alone), bark, leaves (cut out).
    int plainMat = -1, barkMat = -1, leafMat = -1;
    const auto tex = models::makePlantTextures(archetype, seed);
    if (tex.bark.pixels.empty()) {
      materials.push_back(
          {{"name", sp.def.name},
           {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.9}}}});
      plainMat = int(materials.size() - 1);
    } else {
      materials.push_back(
          {{"name", sp.def.name + " bark"},
           {"pbrMetallicRoughness",
            {{"baseColorTexture", {{"index", addImage(tex.bark, sp.def.name + " bark", 1)}}},
             {"metallicFactor", 0.0},
             {"roughnessFactor", 0.95}}}});
      barkMat = int(materials.size() - 1);
      materials.push_back(
          {{"name", sp.def.name + " leaves"},
           {"alphaMode", "MASK"},
           {"alphaCutoff", 0.5},
           {"doubleSided", true},
           {"pbrMetallicRoughness",
            {{"baseColorTexture", {{"index", addImage(tex.leaves, sp.def.name + " leaves", 0)}}},
             {"metallicFactor", 0.0},
             {"roughnessFactor", 0.8}}}});
      leafMat = int(materials.size() - 1);
    }
    for (int variant = 0; variant < models::kVariants; ++variant) {
      std::vector<std::array<float, 3>> t;
      std::vector<float> ang, sc, wide;
      const auto model = models::makePlantModel(sp.def, archetype, seed, variant);
      for (const auto& p : cover.plants) {
        if (p.species != s || models::variantOf(p.rotation) != variant) continue;
        t.push_back(gl(p.x, p.y, ground(p.x, p.y)));
        ang.push_back(float(p.rotation * 2.0 * M_PI / 256.0));
        sc.push_back(float(p.heightM * (p.radiusM / sp.def.radiusM) / model.heightM));
        wide.push_back(float(scatter::crownRadiusM(sp.def, p) / model.radiusM));
      }
      if (t.empty()) continue;
      const auto& lod = model.lods[0];
      std::vector<std::array<float, 3>> pos, nrm;
      std::vector<float> col, uv;
      for (std::size_t i = 0; i < lod.positions.size(); ++i) {
        pos.push_back(gl(lod.positions[i][0], lod.positions[i][1], lod.positions[i][2]));
        nrm.push_back(gl(lod.normals[i][0], lod.normals[i][1], lod.normals[i][2]));
        for (int k = 0; k < 3; ++k)
          col.push_back(float(geo::srgb8ToLinear(lod.colours[i][std::size_t(k)]))); // linear
        uv.insert(uv.end(), {lod.uvs[i][0], lod.uvs[i][1]});
      }
      json attributes = {
          {"POSITION", positionsAccessor(b, pos)},
          {"NORMAL", normalsAccessor(b, nrm)},
          {"COLOR_0", b.accessor(b.attributeView(col.data(), col.size() / 3, 12, kArrayBuffer),
                                 kFloat, pos.size(), "VEC3")}};
      if (plainMat < 0)
        attributes["TEXCOORD_0"] = b.accessor(
            b.attributeView(uv.data(), uv.size() / 2, 8, kArrayBuffer), kFloat, pos.size(), "VEC2");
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
                              {"indices", indicesAccessor(b, solid)},
                              {"material", plainMat >= 0 ? plainMat : barkMat}});
      if (!leaves.empty())
        primitives.push_back({{"attributes", attributes},
                              {"indices", indicesAccessor(b, leaves)},
                              {"material", leafMat}});
      const std::string name =
          sp.def.name + (variant ? " (variant " + std::to_string(variant + 1) + ")" : "");
      meshes.push_back({{"name", name}, {"primitives", primitives}});
      const std::size_t instances = t.size();
      nodes.push_back({{"name", name},
                       {"mesh", int(meshes.size() - 1)},
                       {"extensions", instancing(b, std::move(t), std::move(ang), std::move(sc),
                                                 std::move(wide))},
                       {"extras",
                        {{"species", sp.def.name},
                         {"model", models::archetypeName(archetype)},
                         {"variant", variant + 1},
                         {"instances", instances}}}});
      coverChildren.push_back(int(nodes.size() - 1));
      st.plantInstances += instances;
    }
  }

  // Grass: a documented subset, as crossed textured quads.
  st.grassTotal = cover.grass.total();
  const std::size_t step =
      std::max<std::size_t>(1, (st.grassTotal + maxGrass - 1) / std::max<std::size_t>(1, maxGrass));
  for (std::size_t s = 0; s < scene.scatter.species.size(); ++s) {
    const auto& sp = scene.scatter.species[s];
    if (sp.def.highCover()) continue;
    std::vector<std::array<float, 3>> t;
    std::vector<float> ang, sc;
    std::size_t k = 0;
    for (int r = 0; r < cover.grass.regions.count(); ++r)
      for (const auto& g : cover.grass.perRegion[std::size_t(r)]) {
        if (cover.grass.speciesOf(g) != int(s)) continue;
        if (k++ % step) continue;
        const auto p = cover.grass.position(r, g);
        t.push_back(gl(float(p[0]), float(p[1]), ground(p[0], p[1])));
        ang.push_back(float(g.rotation() * 2.0 * M_PI / 256.0));
        sc.push_back(
            float(sp.def.heightMinM + (sp.def.heightMaxM - sp.def.heightMinM) * g.scale()));
      }
    if (t.empty()) continue;
    // Two unit quads crossed at right angles, 1 m tall.
    const std::vector<std::array<float, 3>> pos{{-0.5f, 0, 0}, {0.5f, 0, 0},  {0.5f, 1, 0},
                                                {-0.5f, 1, 0}, {0, 0, -0.5f}, {0, 0, 0.5f},
                                                {0, 1, 0.5f},  {0, 1, -0.5f}};
    const std::vector<float> uv{0, 1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0};
    const std::vector<std::uint32_t> idx{0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    const std::vector<std::array<float, 3>> nrm(8, {0, 1, 0});
    const int tex =
        addImage(models::makeGrassTexture(sp.def, models::modelSeed(sp.def.name)), sp.def.name);
    materials.push_back({{"name", sp.def.name},
                         {"alphaMode", "MASK"},
                         {"doubleSided", true},
                         {"pbrMetallicRoughness",
                          {{"baseColorTexture", {{"index", tex}}},
                           {"metallicFactor", 0.0},
                           {"roughnessFactor", 1.0}}}});
    meshes.push_back(
        {{"name", sp.def.name},
         {"primitives",
          {{{"attributes",
             {{"POSITION", positionsAccessor(b, pos)},
              {"NORMAL", normalsAccessor(b, nrm)},
              {"TEXCOORD_0", b.accessor(b.attributeView(uv.data(), uv.size() / 2, 8, kArrayBuffer),
                                        kFloat, 8, "VEC2")}}},
            {"indices", indicesAccessor(b, idx)},
            {"material", int(materials.size() - 1)}}}}});
    const std::size_t instances = t.size();
    nodes.push_back(
        {{"name", sp.def.name + " (grass, every " + std::to_string(step) + ". instance)"},
         {"mesh", int(meshes.size() - 1)},
         {"extensions", instancing(b, std::move(t), std::move(ang), std::move(sc))},
         {"extras", {{"species", sp.def.name}, {"instances", instances}, {"subset_every", step}}}});
    coverChildren.push_back(int(nodes.size() - 1));
    st.grassInstances += instances;
  }
  nodes.push_back({{"name", "cover"}, {"children", coverChildren}});
  scene0.push_back(int(nodes.size() - 1));

  // Buildings: a box per building, one node per wall colour, and the tiled
  // roofs, each instanced (translation at the footprint's centre on its base,
  // turned to its heading, scaled to width x height x depth).
  if (!buildings.empty()) {
    json townChildren = json::array();
    std::vector<std::array<float, 3>> boxPos, boxNrm, roofPos, roofNrm;
    std::vector<std::uint32_t> boxIdx, roofIdx;
    inGltfAxes(town::unitBox(), boxPos, boxNrm, boxIdx);
    inGltfAxes(town::unitHipRoof(), roofPos, roofNrm, roofIdx);
    const auto linear = [](const std::array<std::uint8_t, 3>& c) {
      return json::array(
          {geo::srgb8ToLinear(c[0]), geo::srgb8ToLinear(c[1]), geo::srgb8ToLinear(c[2]), 1.0});
    };
    auto addInstanced = [&](const std::string& name, const std::array<std::uint8_t, 3>& colour,
                            const std::vector<std::array<float, 3>>& pos,
                            const std::vector<std::array<float, 3>>& nrm,
                            const std::vector<std::uint32_t>& idx, bool roof, int wall) {
      std::vector<std::array<float, 3>> t;
      std::vector<float> ang, up, across, depth;
      for (const town::Building& bd : buildings) {
        if (roof ? bd.roof != town::Roof::Tiled : bd.wall != wall) continue;
        t.push_back(gl(bd.x, bd.y, roof ? bd.eavesM : bd.baseM));
        ang.push_back(bd.headingRad);
        up.push_back(float(roof ? bd.ridgeM() : bd.eavesM - bd.baseM));
        across.push_back(bd.widthM);
        depth.push_back(bd.depthM);
      }
      if (t.empty()) return std::size_t(0);
      materials.push_back({{"name", name},
                           {"pbrMetallicRoughness",
                            {{"baseColorFactor", linear(colour)},
                             {"metallicFactor", 0.0},
                             {"roughnessFactor", 0.85}}}});
      meshes.push_back(
          {{"name", name},
           {"primitives",
            {{{"attributes",
               {{"POSITION", positionsAccessor(b, pos)}, {"NORMAL", normalsAccessor(b, nrm)}}},
              {"indices", indicesAccessor(b, idx)},
              {"material", int(materials.size() - 1)}}}}});
      const std::size_t n = t.size();
      nodes.push_back({{"name", name},
                       {"mesh", int(meshes.size() - 1)},
                       {"extensions", instancing(b, std::move(t), std::move(ang), std::move(up),
                                                 std::move(across), std::move(depth))},
                       {"extras", {{"town", roof ? "tiled roofs" : "walls"}, {"instances", n}}}});
      townChildren.push_back(int(nodes.size() - 1));
      return n;
    };
    for (int w = 0; w < int(town::kWallColours.size()); ++w)
      st.buildingInstances +=
          addInstanced("walls_" + std::to_string(w), town::kWallColours[std::size_t(w)], boxPos,
                       boxNrm, boxIdx, false, w);
    addInstanced("tiled_roofs", town::kTerracotta, roofPos, roofNrm, roofIdx, true, 0);
    nodes.push_back({{"name", "town"}, {"children", townChildren}});
    scene0.push_back(int(nodes.size() - 1));
  }

  json root = {{"asset",
                {{"version", "2.0"},
                 {"generator", "Macchia"},
                 {"extras",
                  {{"origin_lat", geo.frame.originLat()},
                   {"origin_lon", geo.frame.originLon()},
                   {"crs", geo.frame.crsName()},
                   {"units", "metres"},
                   {"axes", "x east, y up, z south of the frame origin"},
                   {"grass_subset_every", step},
                   {"grass_total", st.grassTotal}}}}}};
  root["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  root["scene"] = 0;
  root["scenes"] = {{{"name", scene.name}, {"nodes", scene0}}};
  root["nodes"] = nodes;
  root["meshes"] = meshes;
  root["materials"] = materials;
  root["images"] = images;
  root["samplers"] = samplers;
  root["textures"] = textures;
  b.write(path, root);
  return st;
}

} // namespace macchia::exporting
