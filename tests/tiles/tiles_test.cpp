// macchia export-tiles: the globe placement against PROJ, the tileset's
// structure and glTF validity, and the page in a real browser against
// `macchia render` from the same camera.
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "bundle/tiny_gltf.hpp"
#include "geo/globe.hpp"
#include "support/test_support.hpp"
#include "tiles/terrain_tree.hpp"
#include "tiles/tile_content.hpp"
#include "tiles/tiles_support.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ogr_spatialref.h>

using namespace macchia;
namespace fs = std::filesystem;
using json = nlohmann::json;
using test::run;
using test::sampleTiles;

namespace {

// The true ECEF place of a local point, through PROJ alone: the frame's CRS
// to WGS 84, then WGS 84 + EGM96 heights to geocentric.
geo::Ecef projEcef(const geo::LocalFrame& frame, double x, double y, double z) {
  OGRSpatialReference local, wgs, compound, ecef;
  local.importFromWkt(frame.crsWkt().c_str());
  wgs.importFromEPSG(4326);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  compound.SetFromUserInput("EPSG:4326+5773");
  compound.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  ecef.importFromEPSG(4978);
  std::unique_ptr<OGRCoordinateTransformation> toLonLat(
      OGRCreateCoordinateTransformation(&local, &wgs));
  std::unique_ptr<OGRCoordinateTransformation> toEcef(
      OGRCreateCoordinateTransformation(&compound, &ecef));
  EXPECT_TRUE(toLonLat && toEcef);
  double px = x + frame.crsOffsetX(), py = y + frame.crsOffsetY();
  EXPECT_TRUE(toLonLat->Transform(1, &px, &py));
  double pz = z;
  EXPECT_TRUE(toEcef->Transform(1, &px, &py, &pz));
  return {px, py, pz};
}

double dist(const geo::Ecef& a, const geo::Ecef& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// A content's vertices in ECEF: its nodes' matrices, then 3D Tiles' y-up turn.
std::vector<geo::Ecef> contentVertices(const fs::path& glb) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  // Positions only: the images stay undecoded.
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },
                        nullptr);
  EXPECT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, glb.string())) << err;
  std::vector<geo::Ecef> out;
  for (const auto& node : m.nodes) {
    if (node.mesh < 0 || node.matrix.size() != 16) continue;
    const auto& M = node.matrix;
    for (const auto& prim : m.meshes[std::size_t(node.mesh)].primitives) {
      const auto& acc = m.accessors[std::size_t(prim.attributes.at("POSITION"))];
      const auto& view = m.bufferViews[std::size_t(acc.bufferView)];
      const float* p = reinterpret_cast<const float*>(
          m.buffers[std::size_t(view.buffer)].data.data() + view.byteOffset + acc.byteOffset);
      for (std::size_t i = 0; i < acc.count; ++i) {
        const double x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        const double gx = M[0] * x + M[4] * y + M[8] * z + M[12],
                     gy = M[1] * x + M[5] * y + M[9] * z + M[13],
                     gz = M[2] * x + M[6] * y + M[10] * z + M[14];
        out.push_back({gx, -gz, gy}); // glTF y up -> 3D Tiles z up
      }
    }
  }
  return out;
}

void walkTiles(const json& t, const json* parent, const fs::path& dir, int& contents,
               std::vector<std::string>& problems) {
  const double e = t.at("geometricError").get<double>();
  if (!(std::isfinite(e) && e >= 0)) problems.push_back("geometricError not finite, >= 0");
  if (parent && e > parent->at("geometricError").get<double>())
    problems.push_back("a child's geometricError exceeds its parent's");
  const auto& box = t.at("boundingVolume").at("box");
  if (box.size() != 12) problems.push_back("a box of other than 12 numbers");
  for (const auto& v : box)
    if (!std::isfinite(v.get<double>())) problems.push_back("a box number not finite");
  if (t.contains("refine") && t["refine"] != "ADD" && t["refine"] != "REPLACE")
    problems.push_back("refine neither ADD nor REPLACE");
  if (t.contains("content")) {
    ++contents;
    if (!fs::is_regular_file(dir / t["content"]["uri"].get<std::string>()))
      problems.push_back("missing content " + t["content"]["uri"].get<std::string>());
  }
  for (const auto& c : t.value("children", json::array()))
    walkTiles(c, &t, dir, contents, problems);
}

} // namespace

TEST(TilesGlobe, FrameCornersLandWithinHalfAMetreOfTheirTrueEcef) {
  const bundle::SceneBundle scene = bundle::openBundle(test::sampleBundle());
  const geo::GridSpec& g = scene.grid;
  geo::LonLatBox box{34.9, 32.7, 35.1, 32.9};
  const geo::Geoid geoid(box);
  const geo::GlobePlacement globe(scene.frame, geoid);
  // The geoid matters here (~20 m): a placement without it would fail.
  EXPECT_GT(std::abs(globe.geoidM(0, 0)), 10.0);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{g.xMinM, g.yMaxM},
                                                                   {g.xMaxM(), g.yMaxM},
                                                                   {g.xMinM, g.yMinM()},
                                                                   {g.xMaxM(), g.yMinM()}}) {
    const double z = 123.0;
    EXPECT_LT(dist(globe.toEcef(x, y, z), projEcef(scene.frame, x, y, z)), 0.5) << x << " " << y;
  }
  // And in the exported tiles: the leaf vertex nearest each corner of the
  // terrain, decoded from its content, where PROJ puts that vertex.
  const fs::path tiles = sampleTiles();
  int checked = 0;
  for (const auto& t : scene.tiles) {
    const auto& l = t.lods[0];
    for (const auto& [cx, cy] : std::vector<std::pair<double, double>>{{g.xMinM, g.yMaxM},
                                                                       {g.xMaxM(), g.yMaxM},
                                                                       {g.xMinM, g.yMinM()},
                                                                       {g.xMaxM(), g.yMinM()}}) {
      if (!(cx >= t.boxMin[0] - 1 && cx <= t.boxMax[0] + 1 && cy >= t.boxMin[1] - 1 &&
            cy <= t.boxMax[1] + 1))
        continue;
      std::size_t best = 0;
      double bestD = 1e300;
      for (std::size_t v = 0; v + 8 <= l.vertices.size(); v += 8) {
        const double d = std::hypot(l.vertices[v] - cx, l.vertices[v + 1] - cy);
        if (d < bestD) bestD = d, best = v;
      }
      const geo::Ecef truth =
          projEcef(scene.frame, l.vertices[best], l.vertices[best + 1], l.vertices[best + 2]);
      // The leaf's file: the deepest level's t<level>_<col>_<row>.glb.
      fs::path file;
      for (const auto& e : fs::directory_iterator(tiles / "tiles")) {
        const std::string name = e.path().filename().string();
        if (name.size() > 1 && name[0] == 't' &&
            name.find("_" + std::to_string(t.col) + "_" + std::to_string(t.row) + ".glb") !=
                std::string::npos &&
            (file.empty() || name > file.filename().string()))
          file = e.path();
      }
      ASSERT_FALSE(file.empty());
      // Under water the bed may sink (tiles/terrain_tree.hpp kTileWaterDepthM):
      // the vertex's place along the plumb line is then free down to that.
      const geo::Ecef up =
          projEcef(scene.frame, l.vertices[best], l.vertices[best + 1], l.vertices[best + 2] + 1.0);
      const double ux = up[0] - truth[0], uy = up[1] - truth[1], uz = up[2] - truth[2];
      const geo::GridSpec& wg = scene.waterMask.spec();
      const bool wet =
          scene.waterMask.clamped(int(std::floor(wg.colOf(l.vertices[best]) + 0.5)),
                                  int(std::floor(wg.rowOf(l.vertices[best + 1]) + 0.5))) != 0;
      double nearest = 1e300;
      for (const auto& p : contentVertices(file)) {
        const double dx = p[0] - truth[0], dy = p[1] - truth[1], dz = p[2] - truth[2];
        const double along = dx * ux + dy * uy + dz * uz;
        const double across = std::sqrt(std::max(0.0, dx * dx + dy * dy + dz * dz - along * along));
        const double sunk = wet ? std::clamp(along, -tiles::kTileWaterDepthM, 0.0) : 0.0;
        nearest = std::min(nearest, std::hypot(across, along - sunk));
      }
      EXPECT_LT(nearest, 0.5) << file;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);
}

TEST(TilesExport, TilesetIsWellFormedAndEveryContentValidates) {
  const fs::path dir = sampleTiles();
  const json ts = json::parse(test::readFile(dir / "tileset.json"));
  EXPECT_EQ(ts.at("asset").at("version"), "1.1");
  int contents = 0;
  std::vector<std::string> problems;
  walkTiles(ts.at("root"), nullptr, dir, contents, problems);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_GT(contents, 100);
  EXPECT_GE(ts["geometricError"].get<double>(), ts["root"]["geometricError"].get<double>());
  const std::string out =
      run("node '" + (test::sourceDir() / "tools/gltf-validator/validate_tree.mjs").string() +
          "' '" + dir.string() + "'");
  ASSERT_EQ(out.rfind("FAILED", 0), std::string::npos) << out.substr(0, 2000);
  const json r = json::parse(out);
  EXPECT_EQ(r["errors"], 0);
  EXPECT_EQ(r["files"].get<int>(), contents);
  // The page and its renderer are there, and nothing names an outside server.
  for (const char* f : {"index.html", "viewer.js", "lib/three/build/three.module.js",
                        "lib/3d-tiles-renderer/build/index.three.js", "macchia.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  const std::string page = test::readFile(dir / "index.html") + test::readFile(dir / "viewer.js");
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
}

TEST(TilesExport, BakesWalkPathsForThePagesPlayer) {
  const fs::path d = test::freshDir("tiles-path");
  const auto r = test::runMacchia(
      {"export-tiles", test::sampleBundle().string(), "-o", (d / "t").string(), "--path",
       (test::sampleDir() / "walk_ridge.toml").string(), "--grass-per-block", "0"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json meta = json::parse(test::readFile(d / "t/macchia.json"));
  ASSERT_EQ(meta["paths"].size(), 1u);
  const auto& p = meta["paths"][0];
  EXPECT_EQ(p["name"], "walk_ridge");
  ASSERT_GT(p["poses"].size(), 10u);
  // Poses are local metres over the terrain, inside the scene.
  const auto& g = meta["frame"]["grid"];
  for (const auto& pose : p["poses"]) {
    EXPECT_GE(pose[0].get<double>(), g["x_min_m"].get<double>());
    EXPECT_LE(pose[1].get<double>(), g["y_max_m"].get<double>());
    EXPECT_GT(pose[2].get<double>(), 0.0);
  }
  EXPECT_EQ(json::parse(r.out)["grass_points"], 0);
}

TEST(TilesExport, BadOptionsAndInputsAreNamedAndLeaveNoOutput) {
  const fs::path d = test::freshDir("tiles-bad");
  struct Case {
    std::vector<std::string> args;
    const char* says;
  };
  const std::string bundle = test::sampleBundle().string(), out = (d / "t").string();
  for (const Case& c : std::vector<Case>{
           {{"export-tiles", bundle, "-o", out, "--texture-px", "10"}, "--texture-px"},
           {{"export-tiles", bundle, "-o", out, "--cover-block-m", "nan"}, "--cover-block-m"},
           {{"export-tiles", bundle, "-o", out, "--model-lod", "7"}, "--model-lod"},
           {{"export-tiles", bundle, "-o", out, "--path", "/dev/null"}, "--path"},
           {{"export-tiles", (d / "nothing").string(), "-o", out}, "nothing"}}) {
    const auto r = test::runMacchia(c.args);
    EXPECT_EQ(r.exitCode, 2) << c.says << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.says;
  }
}

TEST(TilesExport, TheSameBundleGivesTheSameBytes) {
  // Contents are made in parallel; the tileset must not depend on their order.
  const fs::path d = test::freshDir("tiles-again");
  const auto r =
      test::runMacchia({"export-tiles", test::sampleBundle().string(), "-o", (d / "t").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const fs::path first = sampleTiles();
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(first)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), first);
    ASSERT_TRUE(fs::is_regular_file(d / "t" / rel)) << rel;
    EXPECT_TRUE(test::readFile(e.path()) == test::readFile(d / "t" / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 600u);
}

// Every node of the tree keeps thin land or drops it under the water, never
// covers water: at each sea cell with sea all round (the shore's own cells
// aside), the node's surface lies under the sea. On the light sample (the
// port's breakwaters) meshed with one LOD, so that every node above the
// leaves is simplified by meshoptimizer.
TEST(TilesTree, NoNodeCoversWater) {
  const fs::path dir = test::freshDir("tiles-tree-water");
  const fs::path sceneFile = test::writeSampleScene(dir, true);
  test::writeFile(sceneFile, test::readFile(sceneFile) + "\n[mesh]\nlods = 1\ntile_m = 512\n");
  const auto r = test::runMacchia(
      {"build", sceneFile.string(), "-o", (dir / "out").string(), "--no-cache", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const bundle::SceneBundle scene = bundle::openBundle(dir / "out");
  const tiles::TerrainTree tree = tiles::terrainTree(scene.tiles);
  const tiles::WaterLevel water = tiles::waterLevelOf(scene);
  const geo::GridSpec& g = scene.waterMask.spec();
  std::size_t checked = 0, covered = 0, simplifiedNodes = 0;
  for (std::size_t n = 0; n < tree.nodes.size(); ++n) {
    double e = 0;
    const tiles::NodeMesh m = tiles::nodeMesh(scene.tiles, tree, int(n), e, water);
    simplifiedNodes += tree.nodes[n].simplified;
    // Each triangle's cell centres, the height there by barycentric weights.
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const auto& a = m.positions[m.indices[t]];
      const auto& b = m.positions[m.indices[t + 1]];
      const auto& c = m.positions[m.indices[t + 2]];
      const double d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
      if (std::abs(d) < 1e-6) continue; // a skirt's wall
      const int c0 = std::max(0, int(std::floor(g.colOf(std::min({a[0], b[0], c[0]}))))),
                c1 = std::min(g.width - 1, int(std::ceil(g.colOf(std::max({a[0], b[0], c[0]})))));
      const int r0 = std::max(0, int(std::floor(g.rowOf(std::max({a[1], b[1], c[1]}))))),
                r1 = std::min(g.height - 1, int(std::ceil(g.rowOf(std::min({a[1], b[1], c[1]})))));
      for (int r = std::max(1, r0); r <= std::min(g.height - 2, r1); ++r)
        for (int col = std::max(1, c0); col <= std::min(g.width - 2, c1); ++col) {
          bool sea = true;
          for (int dr = -1; dr <= 1; ++dr)
            for (int dc = -1; dc <= 1; ++dc)
              sea = sea && scene.waterMask(col + dc, r + dr) == 1;
          if (!sea) continue;
          const double x = g.centreX(col), y = g.centreY(r);
          const double wa = ((b[0] - x) * (c[1] - y) - (c[0] - x) * (b[1] - y)) / d,
                       wb = ((c[0] - x) * (a[1] - y) - (a[0] - x) * (c[1] - y)) / d;
          const double wc = 1 - wa - wb;
          if (wa < -1e-6 || wb < -1e-6 || wc < -1e-6) continue;
          ++checked;
          covered += wa * a[2] + wb * b[2] + wc * c[2] >= scene.seaLevelM;
        }
    }
  }
  EXPECT_GT(simplifiedNodes, 0u);
  EXPECT_GT(checked, 10000u);
  EXPECT_EQ(covered, 0u) << "of " << checked << " sea cell centres under the nodes' triangles";
}

// Monaco's OpenStreetMap buildings and roads are in the 3D Tiles, every one
// (their own triangles, in their colours), and every content validates.
TEST(TilesExport, MonacosOsmBuildingsAreInTheTilesAndValidate) {
  const fs::path d = test::freshDir("tiles-monaco");
  const auto r = test::runMacchia({"export-tiles", test::monacoBundle().string(), "-o",
                                   (d / "t").string(), "--grass-per-block", "0"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json summary = json::parse(r.out);
  const json report = json::parse(test::readFile(test::monacoBundle() / "report.json"));
  EXPECT_EQ(summary["buildings"], report["buildings"]["count"]);
  EXPECT_GT(summary["buildings"].get<int>(), 20000);
  EXPECT_EQ(summary["roads"], report["roads"]["count"]);
  const std::string out =
      run("node '" + (test::sourceDir() / "tools/gltf-validator/validate_tree.mjs").string() +
          "' '" + (d / "t").string() + "'");
  ASSERT_EQ(out.rfind("FAILED", 0), std::string::npos) << out.substr(0, 2000);
  EXPECT_EQ(json::parse(out)["errors"], 0);
}
