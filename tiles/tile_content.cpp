#include "tiles/tile_content.hpp"

#include "geo/colour_space.hpp"
#include "geo/files.hpp"
#include "io/image_file.hpp"
#include "models/plant_models.hpp"
#include "town/building_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace macchia::tiles {

using exporting::GltfDoc;
using exporting::json;

namespace {
double dot(const geo::Ecef& a, const geo::Ecef& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

std::array<double, 12> Box::json() const {
  return {centre[0],      centre[1],      centre[2],      halfAxes[0][0],
          halfAxes[0][1], halfAxes[0][2], halfAxes[1][0], halfAxes[1][1],
          halfAxes[1][2], halfAxes[2][0], halfAxes[2][1], halfAxes[2][2]};
}

EnuFrame::EnuFrame(const geo::GlobePlacement& globe, double xM, double yM, double zM)
    : c_(globe.toEcef(xM, yM, zM))
    , axes_(globe.enuAt(xM, yM)) {}

std::array<float, 3> EnuFrame::gltf(const geo::Ecef& p) const {
  return gltfDir({p[0] - c_[0], p[1] - c_[1], p[2] - c_[2]});
}

std::array<float, 3> EnuFrame::gltfDir(const geo::Ecef& d) const {
  return {float(dot(d, axes_.east)), float(dot(d, axes_.up)), float(-dot(d, axes_.north))};
}

std::array<double, 16> EnuFrame::matrix() const {
  // glTF (e, u, -n) -> ECEF (centre + e E + n N + u U), seen from glTF's
  // y-up side: 3D Tiles turns a content's +y into +z, i.e. applies
  // (x, y, z) -> (x, -z, y); the node's matrix is that map's inverse before it.
  auto yUp = [](const geo::Ecef& v) { return std::array<double, 3>{v[0], v[2], -v[1]}; };
  const auto e = yUp(axes_.east), u = yUp(axes_.up),
             s = yUp({-axes_.north[0], -axes_.north[1], -axes_.north[2]});
  const auto t = yUp(c_);
  return {e[0], e[1], e[2], 0, u[0], u[1], u[2], 0, s[0], s[1], s[2], 0, t[0], t[1], t[2], 1};
}

void EnuFrame::include(const geo::Ecef& p) {
  const geo::Ecef d{p[0] - c_[0], p[1] - c_[1], p[2] - c_[2]};
  const std::array<double, 3> q{dot(d, axes_.east), dot(d, axes_.north), dot(d, axes_.up)};
  for (std::size_t k = 0; k < 3; ++k)
    lo_[k] = std::min(lo_[k], q[k]), hi_[k] = std::max(hi_[k], q[k]);
}

Box EnuFrame::box() const {
  Box b;
  const std::array<const geo::Ecef*, 3> ax{&axes_.east, &axes_.north, &axes_.up};
  b.centre = c_;
  for (std::size_t k = 0; k < 3; ++k) {
    const double mid = 0.5 * (lo_[k] + hi_[k]), half = std::max(0.5 * (hi_[k] - lo_[k]), 0.01);
    for (std::size_t j = 0; j < 3; ++j) {
      b.centre[j] += mid * (*ax[k])[j];
      b.halfAxes[k][j] = half * (*ax[k])[j];
    }
  }
  return b;
}

NodeWater nodeWater(const bundle::SceneBundle& scene, double x0, double y0, double x1, double y1,
                    int blockCells) {
  NodeWater out;
  const geo::GridSpec& g = scene.waterMask.spec();
  if (scene.waterMask.empty()) return out;
  const int b = std::max(1, blockCells);
  const int c0 = std::max(0, int(std::floor((x0 - g.xMinM) / g.cellM))),
            c1 = std::min(g.width, int(std::ceil((x1 - g.xMinM) / g.cellM)));
  const int r0 = std::max(0, int(std::floor((g.yMaxM - y1) / g.cellM))),
            r1 = std::min(g.height, int(std::ceil((g.yMaxM - y0) / g.cellM)));
  if (c1 <= c0 || r1 <= r0) return out;
  const int bw = (c1 - c0 + b - 1) / b, bh = (r1 - r0 + b - 1) / b;
  // Per block: the water it holds (-1 none, 0 sea, k + 1 lake k), the sea
  // first; then grown by a block where there is none.
  std::vector<int> block(std::size_t(bw) * std::size_t(bh), -1);
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) {
      const int v = scene.waterMask(c, r);
      if (v == 0) continue;
      int& k = block[std::size_t((r - r0) / b) * std::size_t(bw) + std::size_t((c - c0) / b)];
      const int w = v == 1 ? 0 : v - 1;
      if (k < 0 || w < k) k = w;
    }
  std::vector<int> grown = block;
  for (int j = 0; j < bh; ++j)
    for (int i = 0; i < bw; ++i) {
      int& k = grown[std::size_t(j) * std::size_t(bw) + std::size_t(i)];
      if (k >= 0) continue;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= bw || jj >= bh) continue;
          const int n = block[std::size_t(jj) * std::size_t(bw) + std::size_t(ii)];
          if (n >= 0 && (k < 0 || n < k)) k = n;
        }
    }
  // A quad per run of blocks of one water along a row, clipped to the node.
  for (int j = 0; j < bh; ++j)
    for (int i = 0; i < bw;) {
      const int k = grown[std::size_t(j) * std::size_t(bw) + std::size_t(i)];
      int e = i + 1;
      while (e < bw && grown[std::size_t(j) * std::size_t(bw) + std::size_t(e)] == k)
        ++e;
      if (k >= 0 && (k == 0 || std::size_t(k - 1) < scene.lakeLevelsM.size())) {
        const float z = float(k == 0 ? scene.seaLevelM : scene.lakeLevelsM[std::size_t(k - 1)]);
        const float qx0 = float(std::max(x0, g.xMinM + (c0 + i * b) * g.cellM));
        const float qx1 = float(std::min(x1, g.xMinM + std::min(c1, c0 + e * b) * g.cellM));
        const float qy1 = float(std::min(y1, g.yMaxM - (r0 + j * b) * g.cellM));
        const float qy0 = float(std::max(y0, g.yMaxM - std::min(r1, r0 + (j + 1) * b) * g.cellM));
        auto& t = k == 0 ? out.sea : out.lakes;
        t.insert(t.end(), {{qx0, qy0, z},
                           {qx1, qy0, z},
                           {qx1, qy1, z},
                           {qx0, qy0, z},
                           {qx1, qy1, z},
                           {qx0, qy1, z}});
      }
      i = e;
    }
  return out;
}

WaterLevel waterLevelOf(const bundle::SceneBundle& scene) {
  return [&scene](float x, float y) {
    const geo::GridSpec& wg = scene.waterMask.spec();
    const int c = int(std::floor(wg.colOf(x) + 0.5)), r = int(std::floor(wg.rowOf(y) + 0.5));
    WaterAt at;
    if (scene.waterMask.empty() || c < 0 || r < 0 || c >= wg.width || r >= wg.height) return at;
    const int v = scene.waterMask(c, r);
    if (v == 0 || (v >= 2 && std::size_t(v - 2) >= scene.lakeLevelsM.size())) return at;
    if (v == 1) {
      at.levelM = scene.seaLevelM;
      const double t = std::clamp(
          (-geo::sampleBilinear(scene.shoreDistanceM, x, y) - wg.cellM) / (2 * wg.cellM), 0.0, 1.0);
      at.sinkM = kTileWaterDepthM * t * t * (3 - 2 * t);
    } else {
      at.levelM = scene.lakeLevelsM[std::size_t(v - 2)];
      bool inside = true;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc)
          inside = inside && scene.waterMask.clamped(c + dc, r + dr) == v;
      at.sinkM = inside ? kTileWaterDepthM : 0.0;
    }
    return at;
  };
}

Box writeTerrainContent(const std::string& path, const NodeMesh& m, const io::Image8& colourMap,
                        const geo::GlobePlacement& globe, int maxTexturePx,
                        const NodeWater& water) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300, z0 = 1e300;
  float u0 = 1, v0 = 1, u1 = 0, v1 = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    x0 = std::min(x0, double(m.positions[i][0])), x1 = std::max(x1, double(m.positions[i][0]));
    y0 = std::min(y0, double(m.positions[i][1])), y1 = std::max(y1, double(m.positions[i][1]));
    z0 = std::min(z0, double(m.positions[i][2]));
    u0 = std::min(u0, m.uvs[i][0]), u1 = std::max(u1, m.uvs[i][0]);
    v0 = std::min(v0, m.uvs[i][1]), v1 = std::max(v1, m.uvs[i][1]);
  }
  EnuFrame f(globe, 0.5 * (x0 + x1), 0.5 * (y0 + y1), z0);
  std::vector<std::array<float, 3>> pos, nrm;
  std::vector<float> uv;
  pos.reserve(m.positions.size());
  // The colour map's window over the node, whole pixels, at most maxTexturePx a side.
  const int W = colourMap.width, H = colourMap.height;
  const int px0 = std::clamp(int(std::floor(u0 * W)), 0, W - 1),
            py0 = std::clamp(int(std::floor(v0 * H)), 0, H - 1);
  const int px1 = std::clamp(int(std::ceil(u1 * W)), px0 + 1, W),
            py1 = std::clamp(int(std::ceil(v1 * H)), py0 + 1, H);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const auto& p = m.positions[i];
    const geo::Ecef e = globe.toEcef(p[0], p[1], p[2]);
    f.include(e);
    pos.push_back(f.gltf(e));
    // The normal: local east/north/up at the vertex, on the globe.
    const auto a = globe.enuAt(p[0], p[1]);
    const auto& n = m.normals[i];
    geo::Ecef d;
    for (std::size_t k = 0; k < 3; ++k)
      d[k] = n[0] * a.east[k] + n[1] * a.north[k] + n[2] * a.up[k];
    nrm.push_back(f.gltfDir(d));
    uv.push_back((m.uvs[i][0] * W - px0) / float(px1 - px0));
    uv.push_back((m.uvs[i][1] * H - py0) / float(py1 - py0));
  }
  cv::Mat full(H, W, CV_8UC3, const_cast<std::uint8_t*>(colourMap.pixels.data()));
  cv::Mat crop = full(cv::Rect(px0, py0, px1 - px0, py1 - py0)), sized;
  const double shrink = double(maxTexturePx) / std::max(crop.cols, crop.rows);
  if (shrink < 1)
    cv::resize(crop, sized,
               cv::Size(std::max(1, int(std::lround(crop.cols * shrink))),
                        std::max(1, int(std::lround(crop.rows * shrink)))),
               0, 0, cv::INTER_AREA);
  else
    sized = crop.clone();
  io::Image8 img{sized.cols, sized.rows, 3, {}};
  img.pixels.assign(sized.data, sized.data + sized.total() * 3);

  GltfDoc d;
  const int tex = d.addImage(img, "colour map");
  d.materials.push_back({{"name", "terrain"},
                         {"pbrMetallicRoughness",
                          {{"baseColorTexture", {{"index", tex}}},
                           {"metallicFactor", 0.0},
                           {"roughnessFactor", 0.95}}}});
  d.meshes.push_back({{"name", "terrain"},
                      {"primitives",
                       {{{"attributes",
                          {{"POSITION", exporting::positionsAccessor(d.b, pos)},
                           {"NORMAL", exporting::normalsAccessor(d.b, nrm)},
                           {"TEXCOORD_0", exporting::vec2Accessor(d.b, uv)}}},
                         {"indices", exporting::indicesAccessor(d.b, m.indices)},
                         {"material", 0}}}}});
  // The water, in the node's frame: plain materials any client draws (the
  // tileset's page shades them itself, tiles/web/viewer.js).
  auto addWater = [&](const std::vector<std::array<float, 3>>& tri, const char* name,
                      std::array<double, 4> colour, double roughness) {
    if (tri.empty()) return;
    std::vector<std::array<float, 3>> wp, wn;
    std::vector<std::uint32_t> wi;
    for (const auto& p : tri) {
      const geo::Ecef e = globe.toEcef(p[0], p[1], p[2]);
      f.include(e);
      wp.push_back(f.gltf(e));
      wn.push_back(f.gltfDir(globe.enuAt(p[0], p[1]).up));
      wi.push_back(std::uint32_t(wi.size()));
    }
    const int material = int(d.materials.size());
    d.materials.push_back(
        {{"name", name},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", colour}, {"metallicFactor", 0.0}, {"roughnessFactor", roughness}}}});
    d.meshes[0]["primitives"].push_back({{"attributes",
                                          {{"POSITION", exporting::positionsAccessor(d.b, wp)},
                                           {"NORMAL", exporting::normalsAccessor(d.b, wn)}}},
                                         {"indices", exporting::indicesAccessor(d.b, wi)},
                                         {"material", material}});
  };
  addWater(water.sea, "sea", {0.02, 0.16, 0.32, 1.0}, 0.25);
  addWater(water.lakes, "lake", {0.03, 0.2, 0.26, 1.0}, 0.15);
  const auto mat = f.matrix();
  d.nodes.push_back({{"name", "terrain"}, {"mesh", 0}, {"matrix", mat}});
  json root = {{"asset", {{"version", "2.0"}, {"generator", "Macchia export-tiles"}}},
               {"scene", 0},
               {"scenes", {{{"nodes", {0}}}}}};
  d.write(path, root);
  return f.box();
}

ModelLibrary writeModelLibrary(const bundle::SceneBundle& scene,
                               const std::function<std::string(const std::string&)>& pathFor,
                               int lod) {
  ModelLibrary lib;
  GltfDoc d;
  // Images as files beside the buffer, shared by every content.
  std::vector<std::pair<std::string, io::Image8>> pngs;
  d.imageUri = [&](const io::Image8& img) {
    const std::string file = "img" + std::to_string(pngs.size()) + ".png";
    pngs.emplace_back(file, img);
    return "../models/" + file;
  };
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    const auto& sp = scene.species[s];
    std::array<int, 4> ids{-1, -1, -1, -1};
    float h = 1, r = 1;
    if (sp.def.highCover()) {
      const auto archetype = models::archetypeOf(sp.model, sp.def);
      const std::uint64_t seed = models::modelSeed(sp.def.name);
      const exporting::PlantMaterials mats =
          exporting::addPlantMaterials(d, sp.def.name, archetype, seed);
      for (int v = 0; v < models::kVariants; ++v) {
        const auto model = models::makePlantModel(sp.def, archetype, seed, v);
        ids[std::size_t(v)] = exporting::addPlantMesh(
            d, sp.def.name + " " + std::to_string(v + 1),
            model.lods[std::size_t(std::min<int>(lod, int(model.lods.size()) - 1))], mats);
        h = float(model.heightM), r = float(model.radiusM);
      }
    }
    lib.plantMesh.push_back(ids);
    lib.modelHeightM.push_back(h);
    lib.modelCrownM.push_back(r);
  }
  std::vector<std::array<float, 3>> pos, nrm;
  std::vector<std::uint32_t> idx;
  exporting::inGltfAxes(town::unitBox(), pos, nrm, idx);
  for (std::size_t w = 0; w < town::kWallColours.size(); ++w)
    lib.wallMesh.push_back(
        exporting::addPlainMesh(d, "walls_" + std::to_string(w), pos, nrm, idx,
                                exporting::addColourMaterial(d, "walls_" + std::to_string(w),
                                                             town::kWallColours[w], 0.85)));
  pos.clear(), nrm.clear(), idx.clear();
  exporting::inGltfAxes(town::unitHipRoof(), pos, nrm, idx);
  lib.roofMesh = exporting::addPlainMesh(
      d, "tiled_roofs", pos, nrm, idx,
      exporting::addColourMaterial(d, "tiled_roofs", town::kTerracotta, 0.85));
  // The buffer: GlbBuilder's binary chunk, on its own.
  auto& bin = d.b.bin();
  while (bin.size() % 4)
    bin.push_back(0);
  geo::writeWholeFile(pathFor("models/models.bin"), bin.data(), bin.size());
  for (const auto& [file, img] : pngs)
    io::writeImage(pathFor("models/" + file), img);
  lib.bufferBytes = bin.size();
  lib.bufferUri = "../models/models.bin";
  lib.views = d.b.views();
  for (auto& v : lib.views)
    v["buffer"] = 1;
  lib.accessors = d.b.accessors();
  lib.meshes = d.meshes;
  lib.materials = d.materials;
  lib.images = d.images;
  lib.textures = d.textures;
  lib.samplers = d.samplers;
  return lib;
}

Box writeCoverContent(const std::string& path, const CoverBlock& block, const ModelLibrary& lib,
                      const bundle::SceneBundle& scene, const geo::GlobePlacement& globe, double cx,
                      double cy, CoverCounts& counts) {
  double z0 = 1e300;
  for (const auto& p : block.plants)
    z0 = std::min(z0, p.z);
  for (const auto& g : block.grass)
    z0 = std::min(z0, double(g[2]));
  for (const auto* b : block.buildings)
    z0 = std::min(z0, double(b->baseM));
  for (const auto* b : block.footprints)
    z0 = std::min(z0, double(b->baseM));
  for (const auto* r : block.roads)
    for (const auto& v : r->vertices)
      z0 = std::min(z0, double(v.z));
  EnuFrame f(globe, cx, cy, z0 < 1e299 ? z0 : 0);
  GltfDoc d;
  d.b.views() = lib.views;
  d.b.accessors() = lib.accessors;
  d.b.externalBuffers = {{{"uri", lib.bufferUri}, {"byteLength", lib.bufferBytes}}};
  d.meshes = lib.meshes;
  d.materials = lib.materials;
  d.images = lib.images;
  d.textures = lib.textures;
  d.samplers = lib.samplers;
  json children = json::array();
  auto place = [&](double x, double y, double z) {
    const geo::Ecef e = globe.toEcef(x, y, z);
    f.include(e);
    return f.gltf(e);
  };
  // Plants: a node per species and variant, instanced.
  for (std::size_t s = 0; s < scene.species.size(); ++s)
    for (int v = 0; v < models::kVariants; ++v) {
      const int meshId = lib.plantMesh[s][std::size_t(v)];
      if (meshId < 0) continue;
      std::vector<std::array<float, 3>> t;
      std::vector<float> ang, up, across;
      for (const auto& p : block.plants) {
        if (p.species != int(s) || models::variantOfDeg(p.rotationDeg) != v) continue;
        t.push_back(place(p.x, p.y, p.z));
        place(p.x, p.y, p.z + p.heightM); // the box holds the crown
        ang.push_back(float(p.rotationDeg * M_PI / 180.0));
        const auto sc =
            models::instanceScale(p.heightM, p.radiusM, lib.modelHeightM[s], lib.modelCrownM[s]);
        up.push_back(sc[0]);
        across.push_back(sc[0] * sc[1]);
      }
      if (t.empty()) continue;
      counts.plants += t.size();
      d.nodes.push_back({{"name", scene.species[s].def.name},
                         {"mesh", meshId},
                         {"extensions", exporting::instancing(d.b, std::move(t), std::move(ang),
                                                              std::move(up), std::move(across))}});
      children.push_back(int(d.nodes.size() - 1));
    }
  // Buildings: walls per colour, tiled roofs.
  for (int w = -1; w < int(lib.wallMesh.size()); ++w) {
    const bool roof = w < 0;
    std::vector<std::array<float, 3>> t;
    std::vector<float> ang, up, across, depth;
    for (const town::Building* b : block.buildings) {
      if (roof ? b->roof != town::Roof::Tiled : b->wall != w) continue;
      t.push_back(place(b->x, b->y, roof ? b->eavesM : b->baseM));
      place(b->x, b->y, b->eavesM + (roof ? b->ridgeM() : 0.0));
      ang.push_back(b->headingRad);
      up.push_back(float(roof ? b->ridgeM() : b->eavesM - b->baseM));
      across.push_back(b->widthM);
      depth.push_back(b->depthM);
    }
    if (t.empty()) continue;
    if (!roof) counts.buildings += t.size();
    d.nodes.push_back(
        {{"name", roof ? "tiled roofs" : "walls"},
         {"mesh", roof ? lib.roofMesh : lib.wallMesh[std::size_t(w)]},
         {"extensions", exporting::instancing(d.b, std::move(t), std::move(ang), std::move(up),
                                              std::move(across), std::move(depth))}});
    children.push_back(int(d.nodes.size() - 1));
  }
  // OSM's buildings and roads: their own triangles, placed on the globe vertex
  // by vertex; normals turned by the block centre's east, north and up (a
  // block is a few hundred metres: the globe curves a hundredth of a degree).
  const geo::GlobePlacement::Enu enu = globe.enuAt(cx, cy);
  const exporting::PlaceFn placeLocal = [&](double x, double y, double z) {
    return place(x, y, z);
  };
  const exporting::PlaceFn turnLocal = [&](double x, double y, double z) {
    geo::Ecef e{};
    for (std::size_t k = 0; k < 3; ++k)
      e[k] = x * enu.east[k] + y * enu.north[k] + z * enu.up[k];
    return f.gltfDir(e);
  };
  if (!block.roads.empty()) {
    const int mesh = exporting::addRoadMesh(d, "roads", block.roads, placeLocal, turnLocal);
    if (mesh >= 0) {
      counts.roads += block.roads.size();
      d.nodes.push_back({{"name", "roads"}, {"mesh", mesh}});
      children.push_back(int(d.nodes.size() - 1));
    }
  }
  if (!block.footprints.empty()) {
    const int mesh =
        exporting::addFootprintMesh(d, "osm_buildings", block.footprints, placeLocal, turnLocal);
    if (mesh >= 0) {
      for (const town::Footprint* fp : block.footprints)
        counts.buildings += !fp->pool;
      d.nodes.push_back({{"name", "osm_buildings"}, {"mesh", mesh}});
      children.push_back(int(d.nodes.size() - 1));
    }
  }
  // Grass: points with their species' colour.
  if (!block.grass.empty()) {
    std::vector<std::array<float, 3>> pos;
    std::vector<float> col;
    for (std::size_t i = 0; i < block.grass.size(); ++i) {
      pos.push_back(place(block.grass[i][0], block.grass[i][1], block.grass[i][2]));
      for (std::size_t k = 0; k < 3; ++k)
        col.push_back(float(geo::srgb8ToLinear(block.grassColour[i][k])));
    }
    counts.grass += pos.size();
    d.materials.push_back(
        {{"name", "grass"},
         {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}});
    d.meshes.push_back({{"name", "grass"},
                        {"primitives",
                         {{{"attributes",
                            {{"POSITION", exporting::positionsAccessor(d.b, pos)},
                             {"COLOR_0", d.b.accessor(d.b.attributeView(col.data(), pos.size(), 12,
                                                                        mesh::kArrayBuffer),
                                                      mesh::kFloat, pos.size(), "VEC3")}}},
                           {"mode", 0},
                           {"material", int(d.materials.size() - 1)}}}}});
    d.nodes.push_back({{"name", "grass"}, {"mesh", int(d.meshes.size() - 1)}});
    children.push_back(int(d.nodes.size() - 1));
  }
  d.nodes.push_back({{"name", "cover"}, {"children", children}, {"matrix", f.matrix()}});
  json root = {{"asset", {{"version", "2.0"}, {"generator", "Macchia export-tiles"}}},
               {"extensionsUsed", {"EXT_mesh_gpu_instancing"}},
               {"scene", 0},
               {"scenes", {{{"nodes", {int(d.nodes.size() - 1)}}}}}};
  d.write(path, root);
  return f.box();
}

} // namespace macchia::tiles
