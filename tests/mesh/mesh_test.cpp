#include <gtest/gtest.h>

// tinygltf as a strict reader (its implementation is in macchia_bundle).
#include "bundle/tiny_gltf.hpp"
#include "geo/error.hpp"
#include "geo/synthetic_terrain.hpp"
#include "io/image_file.hpp"
#include "io/png_heightmap.hpp"
#include "mesh/glb_builder.hpp"
#include "mesh/gltf_writer.hpp"
#include "mesh/mesher.hpp"
#include "mesh/meshopt_glb.hpp"
#include "scene/scene.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/meshing.hpp"
#include "support/gltf_check.hpp"
#include "support/test_support.hpp"

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <csetjmp>
#include <cstring>
#include <fstream>
#include <gdal_priv.h>
#include <map>
#include <nlohmann/json.hpp>
#include <png.h>
#include <set>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

geo::Grid<float> fbmTerrain(int w, int h, double cell) {
  geo::SyntheticTerrainParams p;
  p.fbm.scaleM = 40 * cell;
  p.minM = -20;
  p.maxM = 180;
  p.islandFalloff = 0.3;
  return geo::makeSyntheticTerrain(geo::GridSpec{w, h, -0.5 * w * cell, 0.5 * h * cell, cell}, p);
}

// The true error: every DEM sample is located in the triangles of LOD `lod`
// (barycentric, in double, independent of the mesher's scanlines); it must be
// covered and within the bound in every triangle that covers it.
double trueMaxError(const geo::Grid<float>& z, const mesh::TerrainMesh& m, int lod,
                    std::size_t* uncovered) {
  const geo::GridSpec& g = z.spec();
  std::vector<double> worst(g.cells(), -1.0);
  for (const auto& tile : m.tiles) {
    const auto& l = tile.lods[std::size_t(lod)];
    for (std::size_t t = 0; t < l.indices.size(); t += 3) {
      const auto& a = l.positions[l.indices[t]];
      const auto& b = l.positions[l.indices[t + 1]];
      const auto& c = l.positions[l.indices[t + 2]];
      const double minx = std::min({a[0], b[0], c[0]}), maxx = std::max({a[0], b[0], c[0]});
      const double miny = std::min({a[1], b[1], c[1]}), maxy = std::max({a[1], b[1], c[1]});
      const int c0 = std::max(0, int(std::floor(g.colOf(minx)))),
                c1 = std::min(g.width - 1, int(std::ceil(g.colOf(maxx))));
      const int r0 = std::max(0, int(std::floor(g.rowOf(maxy)))),
                r1 = std::min(g.height - 1, int(std::ceil(g.rowOf(miny))));
      const double det = (double(b[0]) - a[0]) * (double(c[1]) - a[1]) -
                         (double(c[0]) - a[0]) * (double(b[1]) - a[1]);
      if (std::abs(det) < 1e-12) continue;
      for (int r = r0; r <= r1; ++r)
        for (int cc = c0; cc <= c1; ++cc) {
          const double x = g.centreX(cc), y = g.centreY(r);
          const double l1 =
              ((double(b[0]) - x) * (double(c[1]) - y) - (double(c[0]) - x) * (double(b[1]) - y)) /
              det;
          const double l2 =
              ((double(c[0]) - x) * (double(a[1]) - y) - (double(a[0]) - x) * (double(c[1]) - y)) /
              det;
          const double l3 = 1.0 - l1 - l2;
          const double tol = -1e-6;
          if (l1 < tol || l2 < tol || l3 < tol) continue;
          const double zz = l1 * a[2] + l2 * b[2] + l3 * c[2];
          auto& wv = worst[std::size_t(r) * g.width + cc];
          wv = std::max(wv, std::abs(zz - z(cc, r)));
        }
    }
  }
  double maxErr = 0;
  std::size_t missing = 0;
  for (double v : worst) {
    if (v < 0) ++missing;
    maxErr = std::max(maxErr, v);
  }
  if (uncovered) *uncovered = missing;
  return maxErr;
}

mesh::TerrainMesh meshOf(const geo::Grid<float>& z, double bound, int lods, double tileM) {
  mesh::MeshSettings s;
  s.errorBoundM = bound;
  s.lods = lods;
  s.tileM = tileM;
  return mesh::buildTerrainMesh(z, s);
}

// Border vertices of a tile LOD on a line (x = c or y = c), sorted along it.
std::vector<std::array<float, 3>> onLine(const mesh::TileLod& l, bool vertical, double c) {
  std::vector<std::array<float, 3>> out;
  for (const auto& p : l.positions)
    if (std::abs((vertical ? p[0] : p[1]) - c) < 1e-3) out.push_back(p);
  std::sort(out.begin(), out.end(),
            [&](const auto& a, const auto& b) { return vertical ? a[1] < b[1] : a[0] < b[0]; });
  return out;
}

} // namespace

TEST(Mesher, trueMaxErrorStaysWithinTheBoundAtEveryLodOnSyntheticTerrain) {
  const auto z = fbmTerrain(181, 137, 10.0);
  const auto m = meshOf(z, 1.0, 3, 640.0);
  for (int lod = 0; lod < 3; ++lod) {
    std::size_t uncovered = 0;
    const double e = trueMaxError(z, m, lod, &uncovered);
    EXPECT_EQ(uncovered, 0u) << "lod " << lod;
    EXPECT_LE(e, m.boundsM[std::size_t(lod)] + 1e-4) << "lod " << lod;
    EXPECT_GT(e, 0.5 * m.boundsM[std::size_t(lod)]) << "lod " << lod; // a bound, not a far cry
  }
  EXPECT_LE(m.maxErrorM, 1.0);
  EXPECT_GT(m.rmsErrorM, 0.05);
  EXPECT_LT(m.rmsErrorM, m.maxErrorM);
  EXPECT_LT(m.triangles(0),
            std::size_t(180 * 136 * 2) / 2); // it simplifies (rugged: 200 m in 1.8 km)
  EXPECT_LT(m.triangles(2), m.triangles(0));
}

TEST(Mesher, tileBordersMatchAtEveryMixOfNeighbourLods) {
  const auto z = fbmTerrain(161, 121, 10.0);
  const auto m = meshOf(z, 0.5, 4, 400.0);
  ASSERT_GE(m.cols, 3);
  ASSERT_GE(m.rows, 2);
  std::map<std::pair<int, int>, const mesh::Tile*> at;
  for (const auto& t : m.tiles)
    at[{t.col, t.row}] = &t;
  int checked = 0;
  for (const auto& t : m.tiles) {
    for (const auto& [dc, dr] : {std::pair{1, 0}, std::pair{0, 1}}) {
      auto it = at.find({t.col + dc, t.row + dr});
      if (it == at.end()) continue;
      const bool vertical = dc == 1;
      const double line = vertical ? t.x1 : t.y0;
      for (std::size_t i = 0; i < t.lods.size(); ++i)
        for (std::size_t j = 0; j < it->second->lods.size(); ++j) {
          const auto a = onLine(t.lods[i], vertical, line),
                     b = onLine(it->second->lods[j], vertical, line);
          ASSERT_GE(a.size(), 2u);
          ASSERT_EQ(a, b) << "tiles " << t.col << "," << t.row << " lod " << i << " / lod " << j;
          ++checked;
        }
      // And the border is made of edges between consecutive border vertices, on both sides.
      for (const auto* side : {&t, it->second}) {
        const auto& l = side->lods.back();
        std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
        for (std::size_t k = 0; k < l.indices.size(); k += 3)
          for (int e = 0; e < 3; ++e) {
            const auto u = l.indices[k + std::size_t(e)],
                       v = l.indices[k + std::size_t((e + 1) % 3)];
            edges.insert({std::min(u, v), std::max(u, v)});
          }
        std::vector<std::uint32_t> border;
        for (std::uint32_t k = 0; k < l.positions.size(); ++k)
          if (std::abs((vertical ? l.positions[k][0] : l.positions[k][1]) - line) < 1e-3)
            border.push_back(k);
        std::sort(border.begin(), border.end(), [&](auto p, auto q) {
          return vertical ? l.positions[p][1] < l.positions[q][1]
                          : l.positions[p][0] < l.positions[q][0];
        });
        for (std::size_t k = 1; k < border.size(); ++k)
          EXPECT_TRUE(edges.count(
              {std::min(border[k - 1], border[k]), std::max(border[k - 1], border[k])}));
      }
    }
  }
  EXPECT_GT(checked, 7 * 16);
}

TEST(Mesher, flatGroundIsTwoTrianglesPerTileAndASpikeIsKeptExactly) {
  geo::Grid<float> flat(geo::GridSpec{65, 65, 0, 650, 10}, 12.0f);
  const auto m = meshOf(flat, 0.5, 2, 320.0);
  for (const auto& t : m.tiles) {
    EXPECT_EQ(t.lods[0].triangles(), 2u);
    EXPECT_EQ(t.lods[1].triangles(), 2u);
  }
  geo::Grid<float> spike = flat;
  spike(20, 30) = 80.0f;
  const auto s = meshOf(spike, 0.5, 1, 320.0);
  bool found = false;
  for (const auto& t : s.tiles)
    for (const auto& p : t.lods[0].positions)
      found = found || (std::abs(p[0] - spike.spec().centreX(20)) < 1e-3 &&
                        std::abs(p[1] - spike.spec().centreY(30)) < 1e-3 && p[2] == 80.0f);
  EXPECT_TRUE(found);
  EXPECT_LE(trueMaxError(spike, s, 0, nullptr), 0.5 + 1e-6);
}

TEST(Mesher, sameInputGivesTheSameMesh) {
  const auto z = fbmTerrain(120, 90, 10.0);
  const auto a = meshOf(z, 1.0, 2, 400.0), b = meshOf(z, 1.0, 2, 400.0);
  ASSERT_EQ(a.tiles.size(), b.tiles.size());
  for (std::size_t t = 0; t < a.tiles.size(); ++t)
    for (std::size_t l = 0; l < 2; ++l) {
      EXPECT_EQ(a.tiles[t].lods[l].positions, b.tiles[t].lods[l].positions);
      EXPECT_EQ(a.tiles[t].lods[l].indices, b.tiles[t].lods[l].indices);
    }
}

TEST(SampleMesh, keepsTheShorelineAndTheBoundOnTheRealDem) {
  const Scene scene = loadScene(test::sampleScene());
  Georeferenced geo = Georeferencer(scene.georeference).run();
  const auto classes = classifyImage(scene.classify, geo);
  resolveDem(scene.dem, geo, classes);
  const auto coast = reconstructCoastline(scene.sea, geo, classes);
  const Meshing m = meshTerrain(scene.mesh, geo, coast);
  std::size_t uncovered = 0;
  // Against the heights as meshed: the DEM, water cells under their water.
  const geo::Grid<float> meshed = meshedHeights(geo, coast, scene.sea.seaLevelM);
  EXPECT_LE(trueMaxError(meshed, m.mesh, 0, &uncovered), scene.mesh.errorM + 1e-4);
  EXPECT_EQ(uncovered, 0u);
  // Every coast point is a vertex at sea level (float positions: within a centimetre).
  std::vector<std::array<float, 3>> seaLevel;
  for (const auto& t : m.mesh.tiles)
    for (const auto& p : t.lods[0].positions)
      if (std::abs(p[2] - scene.sea.seaLevelM) < 1e-4) seaLevel.push_back(p);
  std::sort(seaLevel.begin(), seaLevel.end());
  std::size_t coastPoints = 0, kept = 0;
  for (const auto& poly : coast.land)
    for (const auto& part : classify::coastParts(poly.outer, geo.elevationM.spec()))
      for (const auto& q : part) {
        ++coastPoints;
        auto it = std::lower_bound(seaLevel.begin(), seaLevel.end(),
                                   std::array<float, 3>{float(q.x) - 0.01f, -1e9f, -1e9f});
        bool found = false;
        for (; it != seaLevel.end() && (*it)[0] <= q.x + 0.01; ++it)
          found = found || std::hypot((*it)[0] - q.x, (*it)[1] - q.y) < 0.01;
        kept += found;
      }
  EXPECT_GT(coastPoints, 500u);
  EXPECT_EQ(kept, coastPoints);
  // The mesh covers the whole grid, to its outer edge.
  double x0 = 1e9, x1 = -1e9;
  for (const auto& t : m.mesh.tiles)
    x0 = std::min(x0, t.x0), x1 = std::max(x1, t.x1);
  EXPECT_NEAR(x0, geo.elevationM.spec().xMinM, 1e-6);
  EXPECT_NEAR(x1, geo.elevationM.spec().xMaxM(), 1e-6);
}

TEST(Gltf, terrainGlbPassesTheKhronosValidatorAndParsesBack) {
  const fs::path out = test::sampleBundle();
  const auto report = test::validateGltf(out / "terrain.glb");
  EXPECT_EQ(report["errors"], 0) << report.dump();
  EXPECT_EQ(report["warnings"], 0) << report.dump();

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(
      [](tinygltf::Image* image, const int, std::string*, std::string*, int, int,
         const unsigned char* bytes, int size, void*) {
        image->image.assign(bytes, bytes + size); // the PNG, undecoded
        return size > 8;
      },
      nullptr);
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (out / "terrain.glb").string()))
      << err;
  const auto j = nlohmann::json::parse(test::readFile(out / "report.json"));
  const std::size_t tiles = j["mesh"]["tiles"], lods = j["mesh"]["lods"];
  EXPECT_EQ(model.nodes.size(), tiles * lods);
  EXPECT_EQ(model.scenes.at(0).nodes.size(), tiles); // LOD 0 in the scene, the rest via MSFT_lod
  EXPECT_NE(std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), "MSFT_lod"),
            model.extensionsUsed.end());
  EXPECT_TRUE(model.extensionsRequired.empty());
  std::size_t triangles = 0;
  double topY = -1e9;
  for (int n : model.scenes[0].nodes) {
    const auto& prim =
        model.meshes.at(std::size_t(model.nodes[std::size_t(n)].mesh)).primitives.at(0);
    const auto& pos = model.accessors.at(std::size_t(prim.attributes.at("POSITION")));
    const auto& idx = model.accessors.at(std::size_t(prim.indices));
    triangles += idx.count / 3;
    // Indices within the vertices; positions within the accessor bounds; +Y up.
    const auto& iv = model.bufferViews[std::size_t(idx.bufferView)];
    const auto* ind =
        reinterpret_cast<const std::uint32_t*>(model.buffers[0].data.data() + iv.byteOffset);
    for (std::size_t k = 0; k < idx.count; ++k)
      ASSERT_LT(ind[k], pos.count);
    const auto& pv = model.bufferViews[std::size_t(pos.bufferView)];
    const auto* p = reinterpret_cast<const float*>(model.buffers[0].data.data() + pv.byteOffset);
    for (std::size_t k = 0; k < pos.count; ++k)
      for (int c = 0; c < 3; ++c) {
        ASSERT_GE(p[k * 3 + std::size_t(c)], pos.minValues[std::size_t(c)]);
        ASSERT_LE(p[k * 3 + std::size_t(c)], pos.maxValues[std::size_t(c)]);
      }
    topY = std::max(topY, pos.maxValues[1]);
  }
  EXPECT_NEAR(topY, j["dem"]["max_m"].get<double>(), 5.0); // +Y is up: the top of the Carmel
  EXPECT_EQ(triangles, j["mesh"]["triangles"].get<std::size_t>());
  EXPECT_NEAR(model.asset.extras.Get("origin_lat").GetNumberAsDouble(),
              j["frame"]["origin_lat"].get<double>(), 1e-9);
  EXPECT_EQ(model.images.size(), 1u); // the colour map
}

TEST(MeshCommand, printsTheFiguresAndWritesValidGltf) {
  const fs::path dir = test::freshDir("mesh_cmd");
  // A 16-bit heightmap as the benchmarks use: value x zmax / 65535 = metres.
  const auto z = fbmTerrain(129, 97, 10.0);
  io::Image16 img{129, 97, 1, {}};
  std::vector<std::uint16_t> px;
  for (float v : z.values())
    px.push_back(std::uint16_t(std::clamp((v + 20.0f) / 500.0f * 65535.0f, 0.0f, 65535.0f)));
  {
    OIIO::ImageSpec spec(129, 97, 1, OIIO::TypeDesc::UINT16);
    auto out = OIIO::ImageOutput::create((dir / "h.png").string());
    ASSERT_TRUE(out->open((dir / "h.png").string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, px.data()));
    out->close();
  }
  const auto r =
      test::runMacchia({"mesh", (dir / "h.png").string(), "--cell", "10", "--zmax", "500",
                        "--error", "1", "--lods", "3", "-o", (dir / "h.glb").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"triangles", "vertices", "max_error_m", "rms_error_m", "seconds"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_LE(j["max_error_m"].get<double>(), 1.0);
  EXPECT_GT(j["triangles"].get<int>(), 100);
  EXPECT_EQ(test::validateGltf(dir / "h.glb")["errors"], 0);
  const auto bad =
      test::runMacchia({"mesh", (dir / "missing.png").string(), "-o", (dir / "x.glb").string()});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("file not found"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

TEST(Gltf, sceneGlbHoldsEveryPlantAsAnInstanceOfItsSpecies) {
  const fs::path out = test::sampleBundle();
  const auto report = test::validateGltf(out / "scene.glb");
  EXPECT_EQ(report["errors"], 0) << report.dump();
  EXPECT_EQ(report["warnings"], 0) << report.dump();
  // No required extension by default (issue 39): Blender's, assimp's and
  // Unity's importers refuse EXT_meshopt_compression ([output]
  // scene_glb_meshopt turns it on; the codec's own test is below).
  const std::string glbText = test::readFile(out / "scene.glb");
  EXPECT_EQ(glbText.find("extensionsRequired"), std::string::npos);
  EXPECT_EQ(glbText.find("EXT_meshopt_compression"), std::string::npos);
  const fs::path twin = test::freshDir("scene_glb_twin") / "scene_plain.glb";
  test::writeFile(twin, glbText);
  const auto twinReport = test::validateGltf(twin);
  EXPECT_EQ(twinReport["errors"], 0) << twinReport.dump();
  EXPECT_EQ(twinReport["warnings"], 0) << twinReport.dump();

  // plants.csv: count per species and the first plant of each.
  std::map<std::string, std::size_t> csvCount;
  std::map<std::string, std::array<double, 3>> csvFirst;
  {
    std::istringstream csv(test::readFile(out / "plants.csv"));
    std::string line;
    std::getline(csv, line); // header
    while (std::getline(csv, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');)
        f.push_back(c);
      ASSERT_GE(f.size(), 5u) << line;
      if (!csvCount[f[0]]++) csvFirst[f[0]] = {std::stod(f[2]), std::stod(f[3]), std::stod(f[4])};
    }
  }
  ASSERT_GT(csvCount.size(), 2u);

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(
      [](tinygltf::Image* image, const int, std::string*, std::string*, int, int,
         const unsigned char* bytes, int size, void*) {
        image->image.assign(bytes, bytes + size);
        return size > 8;
      },
      nullptr);
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, twin.string())) << err;
  EXPECT_NE(std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(),
                      "EXT_mesh_gpu_instancing"),
            model.extensionsUsed.end());
  // Viewers without instancing still open the (decoded) file.
  EXPECT_TRUE(model.extensionsRequired.empty());

  const auto j = nlohmann::json::parse(test::readFile(out / "report.json"));
  std::map<std::string, std::size_t> glbCount;
  std::map<std::string, bool> firstFound;
  std::size_t grass = 0, buildings = 0;
  for (const auto& n : model.nodes) {
    const auto ext = n.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == n.extensions.end()) continue;
    const auto& attrs = ext->second.Get("attributes");
    const int ti = attrs.Get("TRANSLATION").GetNumberAsInt();
    const auto& acc = model.accessors.at(std::size_t(ti));
    EXPECT_EQ(model.accessors.at(std::size_t(attrs.Get("ROTATION").GetNumberAsInt())).count,
              acc.count);
    EXPECT_EQ(model.accessors.at(std::size_t(attrs.Get("SCALE").GetNumberAsInt())).count,
              acc.count);
    if (n.extras.Has("town")) { // the buildings: boxes by wall colour, tiled roofs
      if (n.extras.Get("town").Get<std::string>() == "walls") buildings += acc.count;
      continue;
    }
    const std::string species = n.extras.Get("species").Get<std::string>();
    if (n.extras.Has("subset_every")) {
      grass += acc.count;
      continue;
    }
    glbCount[species] += acc.count;
    // The first plant of the species is an instance (glTF: x east, y up, z south).
    const auto& v = model.bufferViews[std::size_t(acc.bufferView)];
    const auto* t = reinterpret_cast<const float*>(model.buffers[0].data.data() + v.byteOffset +
                                                   acc.byteOffset);
    const auto want = csvFirst.at(species);
    // (in one of the species' variant nodes)
    for (std::size_t k = 0; k < acc.count && !firstFound[species]; ++k)
      firstFound[species] = std::abs(t[3 * k] - want[0]) < 0.01 &&
                            std::abs(-t[3 * k + 2] - want[1]) < 0.01 &&
                            std::abs(t[3 * k + 1] - want[2]) < 0.05;
  }
  for (const auto& [species, n] : csvCount)
    EXPECT_TRUE(firstFound[species]) << species;
  EXPECT_EQ(glbCount, csvCount);
  // Every building of the town, once.
  EXPECT_EQ(buildings, j["buildings"]["count"].get<std::size_t>());
  EXPECT_EQ(buildings, j["export"]["building_instances"].get<std::size_t>());
  EXPECT_GT(buildings, 100u);
  std::size_t plants = 0;
  for (const auto& [name, n] : csvCount)
    plants += n;
  EXPECT_EQ(j["export"]["plant_instances"].get<std::size_t>(), plants);
  EXPECT_EQ(j["scatter"]["survival"]["plants"].get<std::size_t>(), plants);
  EXPECT_EQ(grass, j["export"]["grass_instances"].get<std::size_t>());
  EXPECT_GT(grass, 10000u);
  EXPECT_LE(grass, j["export"]["grass_total"].get<std::size_t>());
}

// The compression is lossless: a GLB built with meshopt on decodes to the very
// bytes of the one built with it off (vertex and instance attributes; the
// triangles in their order and winding, each maybe starting at another of its
// corners, as meshopt's index codec does), and all pass the validator.
TEST(Gltf, meshoptCompressedViewsDecodeToTheUncompressedBytes) {
  std::vector<float> pos, rot;
  std::vector<std::uint32_t> idx;
  std::uint32_t h = 1;
  auto rnd = [&] { return float((h = h * 1664525u + 1013904223u) >> 8) / 16777216.0f; };
  for (int i = 0; i < 3000; ++i)
    pos.insert(pos.end(), {rnd() * 100, rnd() * 10, rnd() * 100});
  for (int i = 0; i + 2 < 3000; ++i)
    idx.insert(idx.end(), {std::uint32_t(i), std::uint32_t(i + 1), std::uint32_t(i + 2)});
  for (int i = 0; i < 500; ++i) {
    const float a = rnd() * 6.28f;
    rot.insert(rot.end(), {0.0f, std::sin(a / 2), 0.0f, std::cos(a / 2)});
  }
  auto build = [&](bool meshopt, const fs::path& path) {
    mesh::GlbBuilder b;
    b.meshopt = meshopt;
    nlohmann::ordered_json root = {{"asset", {{"version", "2.0"}}}};
    std::array<float, 3> lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
    for (std::size_t i = 0; i < pos.size(); ++i)
      lo[i % 3] = std::min(lo[i % 3], pos[i]), hi[i % 3] = std::max(hi[i % 3], pos[i]);
    const int ap =
        b.accessor(b.attributeView(pos.data(), 3000, 12, mesh::kArrayBuffer), mesh::kFloat, 3000,
                   "VEC3", {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]});
    const int ai = b.accessor(b.indexView(idx.data(), idx.size(), 3000), mesh::kUint32, idx.size(),
                              "SCALAR", {0}, {2999});
    const int at = b.accessor(b.attributeView(pos.data(), 500, 12, 0), mesh::kFloat, 500, "VEC3");
    const int ar = b.accessor(b.attributeView(rot.data(), 500, 16, 0), mesh::kFloat, 500, "VEC4");
    root["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    root["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", ap}}}, {"indices", ai}}}}}};
    root["nodes"] = {{{"mesh", 0},
                      {"extensions",
                       {{"EXT_mesh_gpu_instancing",
                         {{"attributes", {{"TRANSLATION", at}, {"ROTATION", ar}}}}}}}}};
    root["scenes"] = {{{"nodes", {0}}}};
    root["scene"] = 0;
    b.write(path.string(), root);
    const std::string t = test::readFile(path);
    return std::vector<char>(t.begin(), t.end());
  };
  const fs::path dir = test::freshDir("meshopt_views");
  const auto plain = build(false, dir / "plain.glb");
  const auto packed = build(true, dir / "packed.glb");
  EXPECT_LT(packed.size(), plain.size());
  EXPECT_NE(std::string(packed.begin(), packed.end()).find("EXT_meshopt_compression"),
            std::string::npos);
  const auto twin = mesh::decodeMeshoptGlb(packed, "packed.glb");
  test::writeFile(dir / "twin.glb", std::string(twin.begin(), twin.end()));
  // The same binary chunk: every view decodes to its uncompressed bytes.
  auto binOf = [](const std::vector<char>& g) {
    std::uint32_t jl;
    std::memcpy(&jl, g.data() + 12, 4);
    return std::string(g.begin() + 20 + jl + 8, g.end());
  };
  const std::string a = binOf(twin), b = binOf(plain);
  ASSERT_EQ(a.size(), b.size());
  const std::size_t idxAt = pos.size() * 4, idxEnd = idxAt + idx.size() * 4;
  EXPECT_TRUE(a.compare(0, idxAt, b, 0, idxAt) == 0); // positions
  EXPECT_TRUE(a.compare(idxEnd, std::string::npos, b, idxEnd, std::string::npos) == 0);
  std::vector<std::uint32_t> decoded(idx.size());
  std::memcpy(decoded.data(), a.data() + idxAt, idx.size() * 4);
  std::size_t sameTriangles = 0;
  for (std::size_t t = 0; t < idx.size(); t += 3)
    for (int r = 0; r < 3; ++r)
      if (decoded[t] == idx[t + std::size_t(r)] && decoded[t + 1] == idx[t + (r + 1) % 3] &&
          decoded[t + 2] == idx[t + (r + 2) % 3]) {
        ++sameTriangles;
        break;
      }
  EXPECT_EQ(sameTriangles, idx.size() / 3);
  for (const char* f : {"plain.glb", "packed.glb", "twin.glb"}) {
    const auto r = test::validateGltf(dir / f);
    EXPECT_EQ(r["errors"], 0) << f << ": " << r.dump();
  }
  EXPECT_THROW(mesh::decodeMeshoptGlb(std::vector<char>(10, 'x'), "junk.glb"), InputError);
}

namespace {
// A PNG written with libpng itself, for the kinds OpenImageIO does not write:
// palette, 4-bit grey, Adam7 interlacing, a gAMA chunk.
void writeRawPng(const fs::path& path, int w, int h, int colourType, int depth, bool interlaced,
                 const std::vector<std::uint8_t>& rowsBytes, std::size_t rowBytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_FALSE(setjmp(png_jmpbuf(png)));
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, depth, colourType,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (colourType == PNG_COLOR_TYPE_PALETTE) {
    png_color pal[256];
    for (int i = 0; i < 256; ++i)
      pal[i] = {png_byte(255 - i), png_byte(i / 2), png_byte(i)};
    png_set_PLTE(png, info, pal, 256);
  }
  png_set_gAMA(png, info, 1.0 / 2.2);
  png_write_info(png, info);
  std::vector<png_bytep> rows(h);
  for (int y = 0; y < h; ++y)
    rows[y] = const_cast<png_bytep>(rowsBytes.data() + std::size_t(y) * rowBytes);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

} // namespace

// macchia-mesh reads PNGs with libpng alone: the values must be OpenImageIO's
// channel 0 for every kind of PNG, and hostile files a clear error.
TEST(PngHeightmap, readsEveryKindOfPngAsOpenImageIoDoes) {
  const fs::path dir = test::freshDir("png_heightmap");
  const int w = 67, h = 41;
  auto byteAt = [](int x, int y, int c) { return std::uint8_t((x * 7 + y * 13 + c * 61) & 255); };
  std::vector<fs::path> files;
  // Written with OpenImageIO: 8/16-bit, 1/3/4 channels.
  for (auto [channels, type] : {std::pair{1, OIIO::TypeDesc(OIIO::TypeDesc::UINT16)},
                                {1, OIIO::TypeDesc::UINT8},
                                {3, OIIO::TypeDesc::UINT8},
                                {4, OIIO::TypeDesc::UINT16}}) {
    const fs::path p = dir / ("oiio_" + std::to_string(channels) + "_" + type.c_str() + ".png");
    std::vector<std::uint16_t> px;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < channels; ++c)
          px.push_back(std::uint16_t(byteAt(x, y, c) * 251 + x));
    OIIO::ImageSpec spec(w, h, channels, type);
    auto out = OIIO::ImageOutput::create(p.string());
    ASSERT_TRUE(out->open(p.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, px.data()));
    out->close();
    files.push_back(p);
  }
  // Written with libpng: palette, 4-bit grey, interlaced 16-bit grey.
  {
    std::vector<std::uint8_t> pal, grey4, grey16;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        pal.push_back(byteAt(x, y, 0)), grey16.push_back(byteAt(x, y, 1)),
            grey16.push_back(byteAt(x, y, 2));
      for (int x = 0; x < (w + 1) / 2; ++x)
        grey4.push_back(byteAt(x, y, 3));
    }
    writeRawPng(dir / "palette.png", w, h, PNG_COLOR_TYPE_PALETTE, 8, false, pal, w);
    writeRawPng(dir / "grey4.png", w, h, PNG_COLOR_TYPE_GRAY, 4, false, grey4, (w + 1) / 2);
    writeRawPng(dir / "grey16_adam7.png", w, h, PNG_COLOR_TYPE_GRAY, 16, true, grey16, w * 2);
    for (const char* n : {"palette.png", "grey4.png", "grey16_adam7.png"})
      files.push_back(dir / n);
  }
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.filename().string());
    const io::Image16 ref = io::readImage16(p.string());
    const io::PngHeightmap got = io::readPngHeightmap(p.string(), 1e9);
    ASSERT_EQ(got.width, ref.width);
    ASSERT_EQ(got.height, ref.height);
    std::size_t differ = 0, distinct = 0;
    std::set<std::uint16_t> seen;
    for (std::size_t i = 0; i < got.values.size(); ++i) {
      differ += got.values[i] != ref.pixels[i * std::size_t(ref.channels)];
      seen.insert(got.values[i]);
    }
    distinct = seen.size();
    EXPECT_EQ(differ, 0u);
    EXPECT_GT(distinct, 10u); // a real picture, not a constant
  }
  // Hostile files: a clear error naming the file, never a crash.
  const std::string good = test::readFile(files[0]);
  {
    std::ofstream(dir / "truncated.png", std::ios::binary) << good.substr(0, good.size() / 2);
    std::string flipped = good;
    flipped[flipped.size() / 2] ^= 0x55;
    std::ofstream(dir / "corrupt.png", std::ios::binary) << flipped;
    std::ofstream(dir / "text.png") << "not a picture";
  }
  for (const char* n : {"truncated.png", "corrupt.png", "text.png"}) {
    try {
      io::readPngHeightmap((dir / n).string(), 1e9);
      ADD_FAILURE() << n << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(io::readPngHeightmap(files[0].string(), 100.0), InputError); // over the limit
  EXPECT_THROW(io::readPngHeightmap(dir.string(), 1e9), InputError);        // a folder
}

// `macchia mesh` runs in macchia-mesh, which must load none of the big
// libraries, and writes what macchia-app writes; other rasters go to macchia-app.
TEST(MeshCommand, leanProgramWritesWhatTheFullProgramWrites) {
  const fs::path dir = test::freshDir("mesh_lean");
  const fs::path bin = test::macchiaExe().parent_path();
  const std::string dynamic = test::neededLibraries(bin / "macchia-mesh");
  EXPECT_NE(dynamic.find("libpng16"), std::string::npos) << dynamic;
  for (const char* heavy : {"libgdal", "libOpenImageIO", "libopencv", "libGL", "libglfw"})
    EXPECT_EQ(dynamic.find(heavy), std::string::npos) << heavy << " in " << dynamic;
  const auto z = fbmTerrain(161, 129, 10.0);
  std::vector<std::uint16_t> px;
  for (float v : z.values())
    px.push_back(std::uint16_t(std::clamp((v + 20.0f) / 500.0f * 65535.0f, 0.0f, 65535.0f)));
  OIIO::ImageSpec spec(161, 129, 1, OIIO::TypeDesc::UINT16);
  auto out = OIIO::ImageOutput::create((dir / "h.png").string());
  ASSERT_TRUE(out->open((dir / "h.png").string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, px.data()));
  out->close();
  const std::vector<std::string> args = {"--cell",  "10",  "--zmax", "500",
                                         "--error", "0.5", "--lods", "2"};
  auto run = [&](const std::string& exe, const std::string& in, const std::string& glb) {
    std::string cmd = "'" + (bin / exe).string() + "' mesh '" + in + "'";
    for (const auto& a : args)
      cmd += " " + a;
    cmd += " -o '" + glb + "' > /dev/null 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run("macchia", (dir / "h.png").string(), (dir / "lean.glb").string()), 0);
  ASSERT_EQ(run("macchia-app", (dir / "h.png").string(), (dir / "full.glb").string()), 0);
  EXPECT_EQ(test::readFile(dir / "lean.glb"), test::readFile(dir / "full.glb"));
  // The same heights as a GeoTIFF in metres: handed to macchia-app, same mesh.
  {
    GDALAllRegister();
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    ASSERT_NE(drv, nullptr);
    GDALDataset* ds = drv->Create((dir / "h.tif").c_str(), 161, 129, 1, GDT_Float32, nullptr);
    std::vector<float> metres;
    for (std::uint16_t v : px)
      metres.push_back(float(v * 500.0 / 65535.0));
    ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, 161, 129, metres.data(), 161, 129,
                                             GDT_Float32, 0, 0),
              CE_None);
    GDALClose(ds);
  }
  ASSERT_EQ(run("macchia", (dir / "h.tif").string(), (dir / "tif.glb").string()), 0);
  EXPECT_EQ(test::readFile(dir / "tif.glb"), test::readFile(dir / "lean.glb"));
  // Bad input through the lean program: exit 2, nothing written.
  std::ofstream(dir / "bad.png") << "not a picture";
  EXPECT_EQ(run("macchia", (dir / "bad.png").string(), (dir / "bad.glb").string()) >> 8, 2);
  EXPECT_FALSE(fs::exists(dir / "bad.glb"));
}
