// One tile of a planned island (`build --tile`, issue 38, docs/tiling.md):
// the tiles' cover is the island's, and a tile is a bundle of its core.
#include "bundle/bundle.hpp"
#include "cache/stage_cache.hpp"
#include "geo/error.hpp"
#include "pipeline/build.hpp"
#include "pipeline/tile_build.hpp"
#include "pipeline/tile_plan.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cstring>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

struct Island {
  Georeferenced geo;
  std::optional<Classification> classes;
  classify::Coast coast;
};

// The whole island's stages to the coast, as plan runs them.
Island globalPass(const Scene& scene, const fs::path& dir) {
  Island out;
  BuildOptions o;
  o.until = BuildUntil::Coast;
  o.atCoast = [&](const Georeferenced& g, const std::optional<Classification>& c,
                  const classify::Coast& k) {
    out.geo = g;
    out.classes = c;
    out.coast = k;
  };
  buildScene(scene, dir, o);
  return out;
}

using PlantKey = std::tuple<std::uint32_t, std::uint32_t, int, float, float, int, int>;
PlantKey keyOf(const scatter::Plant& p) {
  std::uint32_t x, y;
  std::memcpy(&x, &p.x, 4);
  std::memcpy(&y, &p.y, 4);
  return {x, y, p.species, p.radiusM, p.heightM, p.age, p.rotation};
}
std::vector<PlantKey> keys(const std::vector<scatter::Plant>& ps) {
  std::vector<PlantKey> k;
  for (const auto& p : ps)
    k.push_back(keyOf(p));
  std::sort(k.begin(), k.end());
  return k;
}
using GrassKey = std::tuple<double, double, std::uint32_t>;
std::vector<GrassKey> grassKeys(const scatter::GrassField& g) {
  std::vector<GrassKey> k;
  for (int r = 0; r < g.regions.count(); ++r)
    for (const auto& i : g.perRegion[std::size_t(r)]) {
      const auto p = g.position(r, i);
      k.emplace_back(p[0], p[1], i.bits);
    }
  std::sort(k.begin(), k.end());
  return k;
}

// The terrain: each tile meshes the island's mesh tiles in its core, whose
// vertices are the island's to the bit (so neighbours share their border
// vertices: no crack at a seam), every LOD.
void expectTheIslandsTerrain(const fs::path& whole, const fs::path& job,
                             const nlohmann::json& plan) {
  const bundle::BundleReader islandMesh(whole);
  std::map<std::pair<int, int>, const bundle::TileData*> wholeTiles;
  for (const auto& t : islandMesh.terrainTiles())
    wholeTiles[{t.col, t.row}] = &t;
  std::size_t seen = 0;
  for (const auto& t : plan["tiles"]) {
    const bundle::BundleReader tileMesh(job / t["dir"].get<std::string>());
    for (const auto& mt : tileMesh.terrainTiles()) {
      ASSERT_TRUE(wholeTiles.count({mt.col, mt.row})) << t["id"] << " " << mt.col << "," << mt.row;
      const auto& w = *wholeTiles[{mt.col, mt.row}];
      ASSERT_EQ(mt.lods.size(), w.lods.size());
      for (std::size_t l = 0; l < w.lods.size(); ++l) {
        const auto &a = mt.lods[l], &b = w.lods[l];
        ASSERT_EQ(a.indices, b.indices) << t["id"] << " lod " << l;
        ASSERT_EQ(a.vertices.size(), b.vertices.size());
        for (std::size_t i = 0; i < a.vertices.size(); i += 8)
          for (std::size_t k = 0; k < 6; ++k) // positions and normals (UVs span the tile's maps)
            ASSERT_EQ(a.vertices[i + k], b.vertices[i + k])
                << t["id"] << " tile " << mt.col << "," << mt.row << " lod " << l << " vertex "
                << i / 8;
      }
      ++seen;
    }
  }
  EXPECT_EQ(seen, wholeTiles.size()); // every mesh tile in one tile, once
}

} // namespace

// The light sample scattered whole, and in 2 x 2, 3 x 3 and 4 x 4 tiles from
// their inputs (cut from the island's results, written and read back): the
// plants (survival, the default) and the grass are the island's to the bit.
// Also with weight cells of 7 m, which the DEM's 30 m do not hold a whole
// number of times (as Monaco's 67.1 m and 10 m): a tile's corner is then off
// the island's weight cells, and it must sample the island's all the same.
TEST(TileBuild, tilesFromTheirInputsScatterTheIslandsPlantsAndGrass) {
  const fs::path dir = test::freshDir("tile_build_scatter");
  Scene scene = loadScene(test::writeSampleScene(dir, true));
  const Island island = globalPass(scene, dir / "global");
  const geo::GridSpec& g = island.geo.elevationM.spec();
  const double regionM = scene.scatter.regionM;
  struct Case {
    int side;
    TileHalo halo;
    std::optional<double> splatCellM;
  };
  // Tile sides of 16, 9 and 7 regions over the light sample's; and with no
  // halo, which must differ (or the test could not fail).
  std::optional<double> wholeOf = -1.0;
  std::optional<Scattering> whole;
  std::vector<PlantKey> wholePlants;
  std::vector<GrassKey> wholeGrass;
  for (const Case& c : {Case{16, {}, {}}, Case{9, {}, {}}, Case{7, {}, {}}, Case{9, {0, 0}, {}},
                        Case{9, {}, 7.0}}) {
    const auto [side, halo, splat] = c;
    if (wholeOf != splat) {
      scene.scatter.splatCellM = splat;
      whole = scatterCover(scene.scatter, island.geo, island.classes, island.coast);
      ASSERT_TRUE(whole);
      ASSERT_GT(whole->plants.size(), 10000u);
      wholePlants = keys(whole->plants);
      wholeGrass = grassKeys(whole->grass);
      wholeOf = splat;
    }
    const bool exact = halo.cols > 0;
    const TileGrid grid = planTileGrid(g, regionM, side * regionM, side * regionM / 1000.0, halo);
    ASSERT_GE(grid.cols, 2);
    ASSERT_GE(grid.rows, 2);
    std::vector<scatter::Plant> plants;
    std::vector<GrassKey> grass;
    std::size_t expected = 0;
    // The scatter reads no sky view; its cut comes back on the DEM's cells.
    const geo::Grid<std::uint8_t> sky(island.geo.elevationM.spec(), 200);
    for (const PlannedTile& t : grid.tiles) {
      const fs::path file = dir / ("input_" + t.id + ".bin");
      writeTileInput(file, cutTileInput(t.id, g, regionM, t.core, t.halo, island.geo,
                                        island.classes, island.coast, sky, nullptr, std::nullopt));
      const TileInput in = readTileInput(file, scene.classify);
      EXPECT_EQ(in.id, t.id);
      EXPECT_TRUE(in.skyView.spec() == in.geo.elevationM.spec());
      const auto s = scatterTile(scene, in);
      ASSERT_TRUE(s);
      EXPECT_EQ(s->grass.regions.count(), t.core.cols * t.core.rows);
      plants.insert(plants.end(), s->plants.begin(), s->plants.end());
      const auto gk = grassKeys(s->grass);
      grass.insert(grass.end(), gk.begin(), gk.end());
      for (const auto n : s->expectedPerSpecies)
        expected += n;
    }
    std::sort(grass.begin(), grass.end());
    const auto tiled = keys(plants);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < std::min(tiled.size(), wholePlants.size()); ++i)
      differ += tiled[i] != wholePlants[i];
    // The grass needs no halo: exact either way.
    EXPECT_TRUE(grass == wholeGrass)
        << grid.cols << " x " << grid.rows << ", splat " << splat.value_or(0) << ": "
        << grass.size() << " against " << wholeGrass.size();
    if (!exact) {
      EXPECT_GT(differ + (tiled.size() != wholePlants.size()), 0u);
      continue;
    }
    EXPECT_EQ(tiled.size(), wholePlants.size()) << grid.cols << " x " << grid.rows;
    EXPECT_EQ(differ, 0u) << grid.cols << " x " << grid.rows << ", splat " << splat.value_or(0);
    std::size_t wholeExpected = 0;
    for (const auto n : whole->expectedPerSpecies)
      wholeExpected += n;
    EXPECT_EQ(expected, wholeExpected) << grid.cols << " x " << grid.rows;
  }
}

// `plan` then `build --tile` for every tile: each a bundle of its core with
// report.json "tile"; their plants as scattered add up to the whole build's;
// a tile built again from the same inputs is skipped; bad ids, a plan that is
// not one and a damaged input are exit 2, naming what is wrong.
TEST(TileBuild, buildTileMakesABundleOfTheCoreAndSkipsATileAlreadyBuilt) {
  const fs::path dir = test::freshDir("tile_build_cli");
  const fs::path scene = test::writeSampleScene(dir, true);
  const fs::path job = dir / "job";
  const auto p =
      test::runMacchia({"plan", scene.string(), "-o", job.string(), "--tile-km", "2", "-q"});
  ASSERT_EQ(p.exitCode, 0) << p.err;
  const auto plan = nlohmann::json::parse(test::readFile(job / "plan.json"));
  EXPECT_EQ(plan["version"], 2);
  ASSERT_EQ(plan["tiles"].size(), 4u);
  const auto whole =
      test::runMacchia({"build", scene.string(), "-o", (dir / "whole").string(), "-q"});
  ASSERT_EQ(whole.exitCode, 0) << whole.err;
  const auto wr = nlohmann::json::parse(test::readFile(dir / "whole" / "report.json"));
  std::map<std::string, long> placed;
  for (const auto& t : plan["tiles"]) {
    const auto& cmd = t["command"];
    std::vector<std::string> args(cmd.begin(), cmd.end());
    const auto r = test::runMacchia(args);
    ASSERT_EQ(r.exitCode, 0) << t["id"] << r.err;
    const fs::path out = job / t["dir"].get<std::string>();
    const auto report = nlohmann::json::parse(test::readFile(out / "report.json"));
    EXPECT_EQ(report["tile"]["id"], t["id"]);
    EXPECT_EQ(report["tile"]["core_regions"], t["core"]["regions"]);
    for (const char* f : {"terrain.glb", "plants.bin", "grass.bin", "dem_local.tif", "tile.json"})
      EXPECT_TRUE(fs::is_regular_file(out / f)) << t["id"] << " " << f;
    for (const auto& [name, d] : report["scatter"]["density"].items())
      placed[name] += d["placed"].get<long>();
  }
  for (const auto& [name, d] : wr["scatter"]["density"].items())
    EXPECT_EQ(placed[name], d["placed"].get<long>()) << name;
  expectTheIslandsTerrain(dir / "whole", job, plan);

  const auto& first = plan["tiles"][0];
  std::vector<std::string> again(first["command"].begin(), first["command"].end());
  const auto skip = test::runMacchia(again);
  EXPECT_EQ(skip.exitCode, 0) << skip.err;
  EXPECT_NE(skip.out.find("skipped"), std::string::npos) << skip.out;

  auto failsWith = [&](std::vector<std::string> args, const std::string& words) {
    const auto r = test::runMacchia(args);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  };
  const std::string s = scene.string(), j = job.string(), o = (dir / "bad").string();
  failsWith({"build", s, "--tile", "t9_9", "--plan", j, "-o", o}, "holds no tile t9_9");
  failsWith({"build", s, "--tile", "t00_00", "-o", o}, "--tile and --plan go together");
  failsWith({"build", s, "--tile", "t00_00", "--plan", (dir / "whole").string(), "-o", o},
            "plan.json");
  const fs::path input = job / first["input"].get<std::string>();
  std::string bytes = test::readFile(input);
  test::writeFile(input, bytes.substr(0, bytes.size() / 2));
  fs::remove(job / first["dir"].get<std::string>() / "tile.json");
  failsWith(again, "damaged");
  EXPECT_FALSE(fs::exists(o));
  // A plan edited by hand: exit 2, naming what is wrong.
  auto edited = plan;
  edited["tiles"][0]["input"] = "../../elsewhere.bin";
  test::writeFile(job / "plan.json", edited.dump());
  failsWith(again, "a path inside the job folder");
  edited["tiles"][0]["input"] = first["input"];
  edited["tiles"][0]["input_key"] = "not hex";
  test::writeFile(job / "plan.json", edited.dump());
  failsWith(again, "input_key");
  test::writeFile(job / "plan.json", "[1, 2]");
  failsWith(again, "not a plan");
  failsWith({"run", j, "--dry-run"}, "not a plan");
}

// 3 x 3 tiles of three 512 m mesh tiles a side (the 2 x 2 above hold two
// 1,024 m mesh tiles a side): the terrain is the island's vertex for vertex.
TEST(TileBuild, tilesOfAThreeByThreePlanMeshTheIslandsTerrain) {
  const fs::path dir = test::freshDir("tile_mesh_3x3");
  const fs::path scene = test::writeSampleScene(dir, true);
  test::writeFile(scene, test::readFile(scene) + "\n[mesh]\ntile_m = 512\n");
  const fs::path job = dir / "job";
  const auto p =
      test::runMacchia({"plan", scene.string(), "-o", job.string(), "--tile-km", "1.5", "-q"});
  ASSERT_EQ(p.exitCode, 0) << p.err;
  const auto plan = nlohmann::json::parse(test::readFile(job / "plan.json"));
  ASSERT_EQ(plan["tiles"].size(), 9u);
  const auto whole =
      test::runMacchia({"build", scene.string(), "-o", (dir / "whole").string(), "-q"});
  ASSERT_EQ(whole.exitCode, 0) << whole.err;
  for (const auto& t : plan["tiles"]) {
    std::vector<std::string> args(t["command"].begin(), t["command"].end());
    const auto r = test::runMacchia(args);
    ASSERT_EQ(r.exitCode, 0) << t["id"] << r.err;
  }
  expectTheIslandsTerrain(dir / "whole", job, plan);
}

// A tile input whose windows are not the island's (written by hand): refused
// by name before anything reads it.
TEST(TileBuild, anInputWhoseWindowIsNotTheIslandsIsRefused) {
  const fs::path dir = test::freshDir("tile_input_forged");
  TileInput in;
  in.id = "t00_00";
  in.island = geo::GridSpec{40, 30, 0.0, 900.0, 30.0}; // 10 x 8 regions of 128 m
  in.regionM = 128;
  in.core = {0, 0, 10, 8};
  in.halo = {0, 0, 10, 8};
  writeTileInput(dir / "ok.bin", in);
  EXPECT_NO_THROW(readTileInput(dir / "ok.bin", {}));
  for (const RegionWindow bad : {RegionWindow{0, 0, 11, 8}, RegionWindow{-1, 0, 2, 2},
                                 RegionWindow{9, 7, 2, 1}, RegionWindow{0, 0, 0, 1}}) {
    in.halo = bad;
    writeTileInput(dir / "bad.bin", in);
    try {
      readTileInput(dir / "bad.bin", {});
      ADD_FAILURE() << bad.col0 << " " << bad.row0 << " " << bad.cols << " " << bad.rows;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not a window of the island's regions"),
                std::string::npos)
          << e.what();
    }
  }
  in.halo = in.core;
  in.regionM = 0;
  writeTileInput(dir / "bad.bin", in);
  EXPECT_THROW(readTileInput(dir / "bad.bin", {}), InputError);
}
