// A merged island read as one bundle (`macchia merge`, bundle.json, issue 38):
// its grids, cover and terrain are the whole island's; it renders as the
// whole island does; a broken index is named.
#include "bundle/bundle.hpp"
#include "io/image_file.hpp"
#include "support/test_support.hpp"
#include "town/buildings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

std::uint64_t bitsOf(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  return b;
}

using PlantKey = std::tuple<std::uint64_t, std::uint64_t, int, double, double, double, int>;
std::vector<PlantKey> plantKeys(const std::vector<scatter::PlacedPlant>& ps) {
  std::vector<PlantKey> k;
  for (const auto& p : ps)
    k.emplace_back(bitsOf(p.x), bitsOf(p.y), p.species, p.radiusM, p.heightM, p.rotationDeg, p.age);
  std::sort(k.begin(), k.end());
  return k;
}

// Cells whose values differ (NaN equals NaN).
template <class A, class B> std::size_t cellsDiffer(const A& a, const B& b) {
  const auto va = a.values(), vb = b.values();
  if (va.size() != vb.size()) return std::max(va.size(), vb.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < va.size(); ++i)
    n += !(va[i] == vb[i] || (va[i] != va[i] && vb[i] != vb[i]));
  return n;
}

double meanAbsDifference(const io::Image8& a, const io::Image8& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    d += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return d / double(a.pixels.size());
}

} // namespace

// The light sample in 2 x 2 tiles, run and merged, against its whole build.
TEST(MergedBundle, aMergedIslandIsTheWholeIslandsGridsCoverAndTerrain) {
  const fs::path dir = test::freshDir("merged_bundle");
  const fs::path job = test::fourTileSampleJob(dir, true), scene = dir / "scene.toml";
  const fs::path island = job / "island"; // run merges here
  ASSERT_TRUE(fs::is_regular_file(island / bundle::kMergedIndexFile));
  const auto whole =
      test::runMacchia({"build", scene.string(), "-o", (dir / "whole").string(), "-q"});
  ASSERT_EQ(whole.exitCode, 0) << whole.err;

  const bundle::SceneBundle m = bundle::openBundle(island);
  const bundle::SceneBundle w = bundle::openBundle(dir / "whole");
  // The grids, cell for cell.
  ASSERT_EQ(m.grid.width, w.grid.width);
  ASSERT_EQ(m.grid.height, w.grid.height);
  EXPECT_NEAR(m.grid.xMinM, w.grid.xMinM, 0.01);
  EXPECT_NEAR(m.grid.yMaxM, w.grid.yMaxM, 0.01);
  EXPECT_EQ(cellsDiffer(m.elevationM, w.elevationM), 0u) << "elevationM";
  EXPECT_EQ(cellsDiffer(m.shoreDistanceM, w.shoreDistanceM), 0u) << "shoreDistanceM";
  EXPECT_EQ(cellsDiffer(m.waterMask, w.waterMask), 0u) << "waterMask";
  EXPECT_EQ(cellsDiffer(m.skyView, w.skyView), 0u) << "skyView";
  EXPECT_EQ(m.seaLevelM, w.seaLevelM);
  ASSERT_TRUE(m.sun && w.sun);
  EXPECT_NEAR(m.sun->azimuthDeg, w.sun->azimuthDeg, 1e-3); // the island's, not a tile's
  EXPECT_NEAR(m.sun->elevationDeg, w.sun->elevationDeg, 1e-3);
  ASSERT_EQ(m.species.size(), w.species.size());
  EXPECT_EQ(m.textures.size(), w.textures.size());

  // The cover, region by region, to the bit.
  const auto& mr = m.cover->regions();
  const auto& wr = w.cover->regions();
  ASSERT_EQ(mr.cols, wr.cols);
  ASSERT_EQ(mr.rows, wr.rows);
  EXPECT_EQ(m.cover->grassSpecies(), w.cover->grassSpecies());
  std::size_t plants = 0, grass = 0, plantsDiffer = 0, grassDiffer = 0;
  for (int r = 0; r < mr.count(); ++r) {
    const auto a = plantKeys(m.cover->plants(r)), b = plantKeys(w.cover->plants(r));
    plantsDiffer += a != b;
    plants += b.size();
    std::vector<std::uint32_t> ga, gb;
    for (const auto& g : m.cover->grass(r))
      ga.push_back(g.bits);
    for (const auto& g : w.cover->grass(r))
      gb.push_back(g.bits);
    std::sort(ga.begin(), ga.end());
    std::sort(gb.begin(), gb.end());
    grassDiffer += ga != gb;
    grass += gb.size();
  }
  EXPECT_GT(plants, 10000u);
  EXPECT_GT(grass, 10000u);
  EXPECT_EQ(plantsDiffer, 0u) << "regions whose plants differ";
  EXPECT_EQ(grassDiffer, 0u) << "regions whose grass differs";
  // A region out of the island: none (as in a bundle).
  EXPECT_TRUE(m.cover->plants(mr.count() + 5).empty());

  // The town: the island's buildings, each in one tile, to the bit. They
  // stand on the drawn ground, which a tile holds over its core: a building
  // across a seam finds the DEM beyond it (docs/tiling.md).
  ASSERT_EQ(m.buildings.size(), w.buildings.size());
  EXPECT_GT(m.buildings.size(), 500u);
  auto shapes = [](std::vector<town::Building> v) {
    for (auto& b : v)
      b.baseM = b.eavesM = 0;
    std::sort(v.begin(), v.end(),
              [](const auto& a, const auto& b) { return std::memcmp(&a, &b, sizeof a) < 0; });
    return v;
  };
  const auto ms = shapes(m.buildings), ws = shapes(w.buildings);
  EXPECT_EQ(std::memcmp(ms.data(), ws.data(), ms.size() * sizeof(town::Building)), 0);
  std::map<std::pair<float, float>, const town::Building*> at;
  for (const auto& b : w.buildings)
    at[{b.x, b.y}] = &b;
  // The 2 x 2 tiles meet 16 regions from the island's north-west corner.
  const double seamX = mr.x0(16), seamY = mr.y1(16);
  double seamError = 0;
  std::size_t nearSeam = 0;
  for (const auto& b : m.buildings) {
    const town::Building& o = *at.at({b.x, b.y});
    double reach = 0; // how far its corners lie from its centre
    for (const auto& k : b.corners())
      reach = std::max(reach, std::hypot(k[0] - b.x, k[1] - b.y));
    if (std::abs(b.x - seamX) > reach && std::abs(b.y - seamY) > reach) {
      EXPECT_EQ(b.baseM, o.baseM) << b.x << "," << b.y;
      EXPECT_EQ(b.eavesM, o.eavesM) << b.x << "," << b.y;
    } else {
      ++nearSeam;
      seamError = std::max(
          {seamError, double(std::abs(b.baseM - o.baseM)), double(std::abs(b.eavesM - o.eavesM))});
    }
  }
  EXPECT_LT(nearSeam, m.buildings.size() / 10);
  EXPECT_LE(seamError, 3.0) << "across a seam, metres";
  std::fprintf(stderr, "buildings: %zu, %zu across a seam, within %.2f m there\n",
               m.buildings.size(), nearSeam, seamError);

  // The terrain: the island's mesh tiles, vertex for vertex; UVs over the
  // island's maps.
  ASSERT_EQ(m.tiles.size(), w.tiles.size());
  std::map<std::pair<int, int>, const bundle::TileData*> byPos;
  for (const auto& t : w.tiles)
    byPos[{t.col, t.row}] = &t;
  double uvError = 0;
  for (const auto& t : m.tiles) {
    ASSERT_TRUE(byPos.count({t.col, t.row}));
    const auto& a = t.lods[0].vertices;
    const auto& b = byPos[{t.col, t.row}]->lods[0].vertices;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); i += 8) {
      for (std::size_t k = 0; k < 6; ++k)
        ASSERT_EQ(a[i + k], b[i + k]) << t.col << "," << t.row << " vertex " << i / 8;
      uvError = std::max(
          {uvError, std::abs(double(a[i + 6]) - b[i + 6]), std::abs(double(a[i + 7]) - b[i + 7])});
    }
  }
  EXPECT_LT(uvError, 1e-6);
  // The maps: the island's, texel for texel (each tile textures its core's
  // texels from rasters cut wider, with the island's de-lit image).
  ASSERT_EQ(m.colourMap.width, w.colourMap.width);
  ASSERT_EQ(m.colourMap.height, w.colourMap.height);
  EXPECT_TRUE(m.colourMap.pixels == w.colourMap.pixels)
      << "colour map: mean difference " << meanAbsDifference(m.colourMap, w.colourMap);
  ASSERT_EQ(m.splatMaps.size(), w.splatMaps.size());
  for (std::size_t k = 0; k < m.splatMaps.size(); ++k)
    EXPECT_TRUE(m.splatMaps[k].pixels == w.splatMaps[k].pixels) << "splat map " << k;

  // Rendered from the same camera across the seams (the tiles meet 2,048 m
  // from the island's north-west corner): the same picture.
  for (const char* which : {"island", "whole"}) {
    const auto r = test::runMacchia(
        {"render", (std::string(which) == "island" ? island : dir / "whole").string(), "--lat",
         "32.8153", "--lon", "34.9545", "--agl", "150", "--heading", "135", "--pitch", "-35",
         "--size", "480x270", "-o", (dir / (std::string(which) + ".png")).string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const io::Image8 a = io::readImage8((dir / "island.png").string());
  const io::Image8 b = io::readImage8((dir / "whole.png").string());
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_LT(meanAbsDifference(a, b), 3.0);

  // The 3D Tiles of the merged island: one quadtree over the island's tiles.
  const auto t =
      test::runMacchia({"export-tiles", island.string(), "-o", (dir / "tiles").string()});
  ASSERT_EQ(t.exitCode, 0) << t.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "tiles" / "tileset.json"));
}

// A merged island's index edited by hand, or its tiles moved away: exit 2,
// naming the file and what is wrong.
TEST(MergedBundle, aBrokenIndexIsNamed) {
  const fs::path dir = test::freshDir("merged_bad");
  const fs::path job = test::fourTileSampleJob(dir, true);
  const fs::path index = job / "island" / bundle::kMergedIndexFile;
  const auto good = nlohmann::json::parse(test::readFile(index));
  auto failsWith = [&](const nlohmann::json& edited, const std::string& words) {
    test::writeFile(index, edited.dump());
    const auto r = test::runMacchia(
        {"render", (job / "island").string(), "--size", "64x36", "-o", (dir / "bad.png").string()});
    EXPECT_EQ(r.exitCode, 2) << words << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad.png"));
  };
  auto e = good;
  e["version"] = 2;
  failsWith(e, "version 1 expected");
  e = good;
  e["tiles"][1]["core_regions"] = good["tiles"][0]["core_regions"];
  failsWith(e, "both hold region");
  e = good;
  e["tiles"][0]["dir"] = "/etc";
  failsWith(e, "a path relative to the index");
  e = good;
  e["tiles"][0]["dir"] = "../job/tiles/nothing";
  failsWith(e, "no bundle at");
  e = good;
  e["tiles"][2]["core_regions"] = {20, 0, 16, 16};
  failsWith(e, "a window of the island's");
  e = good;
  e["regions_corner_m"] = {0, "x"};
  failsWith(e, "another type");
  failsWith(nlohmann::json::array({1, 2}), "format \"macchia-merged-bundle\" expected");
  // Not a regular file: named, never read.
  fs::remove(index);
  fs::create_directory(index);
  const auto folder = test::runMacchia(
      {"render", (job / "island").string(), "--size", "64x36", "-o", (dir / "bad.png").string()});
  EXPECT_EQ(folder.exitCode, 2);
  EXPECT_NE(folder.err.find("is not a regular file"), std::string::npos) << folder.err;
  fs::remove(index);
  test::writeFile(index, good.dump());
  EXPECT_EQ(test::runMacchia({"render", (job / "island").string(), "--size", "64x36", "-o",
                              (dir / "good.png").string()})
                .exitCode,
            0);
}
