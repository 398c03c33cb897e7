#include "export/scene_glb.hpp"

#include "export/glb_parts.hpp"
#include "geo/colour_space.hpp"
#include "io/image_file.hpp"
#include "models/plant_models.hpp"
#include "town/building_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace macchia::exporting {

using mesh::kArrayBuffer;
using mesh::kFloat;

SceneGlbStats writeSceneGlb(const std::string& path, const Scene& scene, const Georeferenced& geo,
                            const Meshing& m, const Scattering& cover,
                            const std::optional<Texturing>& texturing,
                            const geo::TerrainSurface& surface,
                            const std::vector<town::Building>& buildings,
                            const std::vector<town::Footprint>& footprints,
                            const std::vector<town::Road>& roads, const SceneGlbOptions& opt) {
  SceneGlbStats st;
  GltfDoc d;
  d.b.meshopt = opt.meshopt;
  // Plain nodes: a fifth of the budget to the grass, the rest to the plants.
  const std::size_t plantBudget = std::max<std::size_t>(1, opt.plainNodes - opt.plainNodes / 5);
  const std::size_t maxGrass =
      opt.plain ? std::max<std::size_t>(1, opt.plainNodes / 5) : opt.maxGrass;
  auto everyKth = [](std::size_t total, std::size_t atMost) {
    return std::max<std::size_t>(1, (total + atMost - 1) / std::max<std::size_t>(1, atMost));
  };
  // An instanced node, or (plain) a parent of plain nodes sharing the mesh.
  auto placeInstances = [&](json node, int mesh, std::vector<std::array<float, 3>>&& t,
                            std::vector<float>&& ang, std::vector<float>&& sc,
                            std::vector<float>&& across = {}, std::vector<float>&& depth = {}) {
    if (opt.plain) {
      node["children"] =
          plainInstanceNodes(d, mesh, node["name"].get<std::string>(), t, ang, sc, across, depth);
    } else {
      node["mesh"] = mesh;
      node["extensions"] = instancing(d.b, std::move(t), std::move(ang), std::move(sc),
                                      std::move(across), std::move(depth));
    }
    d.nodes.push_back(std::move(node));
    return int(d.nodes.size() - 1);
  };
  auto& b = d.b;
  auto& meshes = d.meshes;
  auto& nodes = d.nodes;
  auto& materials = d.materials;
  json scene0 = json::array();
  auto addImage = [&](const io::Image8& img, const std::string& name, int sampler = 0) {
    return d.addImage(img, name, sampler);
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
  for (const auto& p : cover.plants)
    st.plantsTotal += scene.scatter.species[p.species].def.highCover();
  const std::size_t plantStep = opt.plain ? everyKth(st.plantsTotal, plantBudget) : 1;
  st.plantSubsetEvery = plantStep;
  // The k-th plant of every high-cover plant in the list's order, whatever its species.
  std::vector<std::uint8_t> kept(cover.plants.size(), 1);
  if (plantStep > 1) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < cover.plants.size(); ++i)
      if (scene.scatter.species[cover.plants[i].species].def.highCover())
        kept[i] = k++ % plantStep == 0;
  }
  for (std::size_t s = 0; s < scene.scatter.species.size(); ++s) {
    const auto& sp = scene.scatter.species[s];
    if (!sp.def.highCover()) continue;
    const auto archetype = models::archetypeOf(sp.model, sp.def);
    const std::uint64_t seed = models::modelSeed(sp.def.name);
    const auto n = std::size_t(std::count_if(cover.plants.begin(), cover.plants.end(),
                                             [&](const auto& p) { return p.species == s; }));
    if (n == 0) continue;
    const PlantMaterials mats = addPlantMaterials(d, sp.def.name, archetype, seed);
    for (int variant = 0; variant < models::kVariants; ++variant) {
      std::vector<std::array<float, 3>> t;
      std::vector<float> ang, sc, wide;
      const auto model = models::makePlantModel(sp.def, archetype, seed, variant);
      for (std::size_t i = 0; i < cover.plants.size(); ++i) {
        const auto& p = cover.plants[i];
        if (p.species != s || !kept[i] || models::variantOf(p.rotation) != variant) continue;
        t.push_back(gl(p.x, p.y, ground(p.x, p.y)));
        ang.push_back(float(p.rotation * 2.0 * M_PI / 256.0));
        sc.push_back(float(p.heightM * (p.radiusM / sp.def.radiusM) / model.heightM));
        wide.push_back(float(scatter::crownRadiusM(sp.def, p) / model.radiusM));
      }
      if (t.empty()) continue;
      const std::string name =
          sp.def.name + (variant ? " (variant " + std::to_string(variant + 1) + ")" : "");
      addPlantMesh(d, name, model.lods[0], mats);
      const std::size_t instances = t.size();
      coverChildren.push_back(placeInstances({{"name", name},
                                              {"extras",
                                               {{"species", sp.def.name},
                                                {"model", models::archetypeName(archetype)},
                                                {"variant", variant + 1},
                                                {"instances", instances}}}},
                                             int(meshes.size() - 1), std::move(t), std::move(ang),
                                             std::move(sc), std::move(wide)));
      st.plantInstances += instances;
    }
  }

  // Grass: a documented subset, as crossed textured quads.
  st.grassTotal = cover.grass.total();
  const std::size_t step = everyKth(st.grassTotal, maxGrass);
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
    coverChildren.push_back(placeInstances(
        {{"name", sp.def.name + " (grass, every " + std::to_string(step) + ". instance)"},
         {"extras", {{"species", sp.def.name}, {"instances", instances}, {"subset_every", step}}}},
        int(meshes.size() - 1), std::move(t), std::move(ang), std::move(sc)));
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
      const std::size_t n = t.size();
      const int material = addColourMaterial(d, name, colour, 0.85);
      const json extras = {{"town", roof ? "tiled roofs" : "walls"}, {"instances", n}};
      if (opt.plain) { // every box in one plain mesh
        std::vector<std::array<float, 3>> bp, bn;
        std::vector<std::uint32_t> bi;
        bakeInstances(pos, nrm, idx, t, ang, up, across, depth, bp, bn, bi);
        addPlainMesh(d, name, bp, bn, bi, material);
        nodes.push_back({{"name", name}, {"mesh", int(meshes.size() - 1)}, {"extras", extras}});
      } else {
        addPlainMesh(d, name, pos, nrm, idx, material);
        nodes.push_back({{"name", name},
                         {"mesh", int(meshes.size() - 1)},
                         {"extensions", instancing(b, std::move(t), std::move(ang), std::move(up),
                                                   std::move(across), std::move(depth))},
                         {"extras", extras}});
      }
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

  // OpenStreetMap's buildings: their own triangles, in their colours.
  {
    std::vector<const town::Footprint*> all;
    for (const town::Footprint& f : footprints)
      all.push_back(&f);
    const int mesh = addFootprintMesh(d, "osm_buildings", all);
    if (mesh >= 0) {
      std::size_t drawn = 0;
      for (const town::Footprint* f : all)
        drawn += f->drawn && !f->indices.empty() && !f->pool;
      nodes.push_back({{"name", "osm_buildings"},
                       {"mesh", mesh},
                       {"extras", {{"buildings", drawn}, {"source", "OpenStreetMap"}}}});
      scene0.push_back(int(nodes.size() - 1));
      st.footprintBuildings = drawn;
    }
  }

  {
    std::vector<const town::Road*> all;
    for (const town::Road& r : roads)
      all.push_back(&r);
    const int mesh = addRoadMesh(d, "roads", all);
    if (mesh >= 0) {
      nodes.push_back({{"name", "roads"},
                       {"mesh", mesh},
                       {"extras", {{"roads", all.size()}, {"source", "OpenStreetMap"}}}});
      scene0.push_back(int(nodes.size() - 1));
      st.roads = all.size();
    }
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
                   {"grass_total", st.grassTotal},
                   {"plants", opt.plain ? "nodes" : "instanced"},
                   {"plant_subset_every", plantStep},
                   {"plants_total", st.plantsTotal}}}}}};
  if (!opt.plain) root["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  root["scene"] = 0;
  root["scenes"] = {{{"name", scene.name}, {"nodes", scene0}}};
  d.write(path, root);
  return st;
}

} // namespace macchia::exporting
