// scene.glb and terrain.glb as a user meets them in Blender: a headless import
// with Blender's own glTF importer (tests/support/blender_import.py), checking
// that it shows what docs/report.md says it shows. Skipped, saying so, where
// Blender is not installed (scripts/install-deps installs it).
#include "support/test_support.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

bool haveBlender() {
  return std::system("command -v blender >/dev/null 2>&1") == 0;
}

// The GLB's JSON chunk.
json glbJson(const fs::path& file) {
  const std::string d = test::readFile(file);
  EXPECT_GT(d.size(), 20u);
  std::uint32_t n = 0;
  std::memcpy(&n, d.data() + 12, 4);
  EXPECT_EQ(d.compare(16, 4, "JSON"), 0);
  return json::parse(d.substr(20, n));
}

// What a glTF file holds for an importer that makes an object per node: its
// nodes, those with a mesh, and their triangles (a mesh counted at each use).
struct Expected {
  std::size_t nodes = 0, meshNodes = 0, triangles = 0;
};
Expected expectedOf(const json& j) {
  std::vector<std::size_t> tri;
  for (const auto& m : j["meshes"]) {
    std::size_t t = 0;
    for (const auto& p : m["primitives"])
      t += j["accessors"][p["indices"].get<std::size_t>()]["count"].get<std::size_t>() / 3;
    tri.push_back(t);
  }
  Expected e;
  for (const auto& n : j["nodes"]) {
    ++e.nodes;
    if (!n.contains("mesh")) continue;
    ++e.meshNodes;
    e.triangles += tri[n["mesh"].get<std::size_t>()];
  }
  return e;
}

// Blender's own view of the file: imported with HOME and its config under the
// build tree (tests touch nothing outside it).
json blenderImport(const fs::path& file, const std::string& name) {
  const fs::path home = test::freshDir("blender_home_" + name);
  const std::string env = "env HOME='" + home.string() + "' XDG_CONFIG_HOME='" + home.string() +
                          "/.config' XDG_CACHE_HOME='" + home.string() + "/.cache' ";
  const auto r = test::runProgram("blender",
                                  {"-b", "--factory-startup", "--python",
                                   (test::sourceDir() / "tests/support/blender_import.py").string(),
                                   "--", file.string()},
                                  env);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  const auto at = r.out.find("MACCHIA_BLENDER ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "Blender printed no result for " << file << ":\n" << r.out << r.err;
    return {};
  }
  return json::parse(r.out.substr(at + 16, r.out.find('\n', at) - at - 16));
}

} // namespace

// The sample's files as `macchia build` writes them by default: the terrain's
// 256 tiles, and scene.glb with no required extension. Blender 3.4 has no
// EXT_mesh_gpu_instancing: it shows one plant per species and variant (docs).
TEST(BlenderImport, importsTheSamplesTerrainAndSceneAsTheyAre) {
  if (!haveBlender()) GTEST_SKIP() << "Blender is not installed (scripts/install-deps installs it)";
  for (const char* f : {"terrain.glb", "scene.glb"}) {
    const fs::path file = test::sampleBundle() / f;
    const Expected e = expectedOf(glbJson(file));
    const json b = blenderImport(file, fs::path(f).stem().string());
    ASSERT_FALSE(b.is_null()) << f;
    std::printf("%s in Blender: %d objects (%d meshes), %lld triangles\n", f,
                b["objects"].get<int>(), b["mesh_objects"].get<int>(),
                b["triangles"].get<long long>());
    EXPECT_EQ(b["result"], json::array({"FINISHED"})) << f;
    EXPECT_EQ(b["objects"].get<std::size_t>(), e.nodes) << f;
    EXPECT_EQ(b["mesh_objects"].get<std::size_t>(), e.meshNodes) << f;
    EXPECT_EQ(b["triangles"].get<std::size_t>(), e.triangles) << f;
  }
  EXPECT_GE(expectedOf(glbJson(test::sampleBundle() / "terrain.glb")).meshNodes, 64u);
}

// [output] scene_glb_plants = "nodes": every k-th plant a plain node sharing its
// variant's mesh. Blender shows each as an object, standing where plants.csv
// has a plant of that species, and the town's boxes as plain meshes.
TEST(BlenderImport, plainNodesShowTheirSubsetOfPlantsWherePlantsCsvHasThem) {
  if (!haveBlender()) GTEST_SKIP() << "Blender is not installed (scripts/install-deps installs it)";
  const fs::path dir = test::freshDir("blender_nodes");
  const fs::path scene = test::writeSampleScene(dir, true);
  std::ofstream(scene, std::ios::app)
      << "\n[output]\nscene_glb_plants = \"nodes\"\nscene_glb_plant_nodes = 1500\n";
  const auto built = test::runMacchia({"build", scene.string(), "-o", (dir / "out").string()});
  ASSERT_EQ(built.exitCode, 0) << built.err;
  const fs::path glb = dir / "out/scene.glb";
  const json report = json::parse(test::readFile(dir / "out/report.json"));
  const json& ex = report["export"];
  EXPECT_EQ(ex["plants"], "nodes");
  const std::size_t plants = ex["plant_instances"], grass = ex["grass_instances"];
  EXPECT_LE(plants + grass, 1500u);
  EXPECT_GT(plants, 1000u); // the budget less the grass's fifth, within one step
  EXPECT_GT(ex["plant_subset_every"].get<int>(), 1);
  const json j = glbJson(glb);
  EXPECT_FALSE(j.contains("extensionsUsed")) << j["extensionsUsed"];
  const Expected e = expectedOf(j);

  const json b = blenderImport(glb, "nodes");
  ASSERT_FALSE(b.is_null());
  std::printf("scene.glb (plain nodes) in Blender: %d objects, %lld triangles\n",
              b["objects"].get<int>(), b["triangles"].get<long long>());
  EXPECT_EQ(b["objects"].get<std::size_t>(), e.nodes);
  EXPECT_EQ(b["mesh_objects"].get<std::size_t>(), e.meshNodes);
  EXPECT_EQ(b["triangles"].get<std::size_t>(), e.triangles);

  // plants.csv by species, on a 1 m grid: Blender's x east, y north, z up are
  // the frame's, so each plant object stands on a plant of its species.
  std::map<std::string, std::map<std::pair<long, long>, double>> at;
  {
    std::istringstream csv(test::readFile(dir / "out/plants.csv"));
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');)
        f.push_back(c);
      ASSERT_GE(f.size(), 5u);
      at[f[0]][{std::lround(std::stod(f[2])), std::lround(std::stod(f[3]))}] = std::stod(f[4]);
    }
  }
  std::size_t plantObjects = 0, found = 0, buildingMeshes = 0;
  for (const auto& p : b["placed"]) {
    const std::string mesh = p[0];
    if (mesh.rfind("walls_", 0) == 0 || mesh == "tiled_roofs") ++buildingMeshes;
    // The plants' meshes are named after their species (and variant).
    std::string species;
    for (const auto& [name, _] : at)
      if (mesh.rfind(name, 0) == 0 && mesh.find("grass") == std::string::npos) species = name;
    if (species.empty()) continue;
    ++plantObjects;
    const double x = p[1], y = p[2], z = p[3];
    const auto it = at[species].find({std::lround(x), std::lround(y)});
    found += it != at[species].end() && std::abs(it->second - z) < 0.05;
  }
  std::printf("%zu plant objects, %zu on a plant of plants.csv; %zu building meshes\n",
              plantObjects, found, buildingMeshes);
  EXPECT_EQ(plantObjects, plants);
  EXPECT_GE(double(found), 0.99 * double(plantObjects));
  EXPECT_GE(buildingMeshes, 2u);
}
