// The town on built land: layout, buildings.bin, and the sample's town.
#include "geo/error.hpp"
#include "geo/gdal_util.hpp"
#include "scatter/cover_files.hpp"
#include "stages/town.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstring>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
// 1.5 x 1.5 km at 30 m: a 900 m square of town in the middle of bare land,
// on a plane rising 4 % to the north-east.
struct Land {
  geo::GridSpec grid{50, 50, 0, 1500, 30};
  geo::Grid<float> dem{grid, 0.0f};
  geo::Grid<std::uint8_t> sea{grid, 0};
  Classification classes;
  Land() {
    classes.classes.classes = {{"town", classify::Cover::Built, {}, {}, false},
                               {"field", classify::Cover::Bare, {}, {}, false}};
    classes.classMap = geo::Grid<std::uint8_t>(grid, 1);
    for (int r = 0; r < 50; ++r)
      for (int c = 0; c < 50; ++c) {
        dem(c, r) = float(0.04 * (grid.centreX(c) + grid.centreY(r)) / std::sqrt(2.0) + 20);
        if (c >= 10 && c < 40 && r >= 10 && r < 40) classes.classMap(c, r) = 0;
      }
  }
};

bool overlap(const town::Building& a, const town::Building& b) {
  // Separating axes of two rectangles: shrunk by a millimetre (shared walls touch).
  const auto ca = a.corners(), cb = b.corners();
  for (const auto* r : {&a, &b}) {
    const double c = std::cos(r->headingRad), s = std::sin(r->headingRad);
    for (const std::array<double, 2> axis : {std::array<double, 2>{c, s}, {-s, c}}) {
      double a0 = 1e30, a1 = -1e30, b0 = 1e30, b1 = -1e30;
      for (const auto& p : ca)
        a0 = std::min(a0, p[0] * axis[0] + p[1] * axis[1]),
        a1 = std::max(a1, p[0] * axis[0] + p[1] * axis[1]);
      for (const auto& p : cb)
        b0 = std::min(b0, p[0] * axis[0] + p[1] * axis[1]),
        b1 = std::max(b1, p[0] * axis[0] + p[1] * axis[1]);
      if (a1 <= b0 + 1e-3 || b1 <= a0 + 1e-3) return false;
    }
  }
  return true;
}
} // namespace

TEST(Town, blocksOfBuildingsCoverAShareOfTheBuiltLandAndStayOnIt) {
  const Land land;
  TownOptions o;
  o.seed = 7;
  const Town t = layOutTown(o, land.dem, land.classes, land.sea);
  EXPECT_NEAR(t.builtAreaM2, 900.0 * 900.0, 1e-6);
  ASSERT_GT(t.buildings.size(), 500u);
  const double share = t.footprintM2 / t.builtAreaM2;
  EXPECT_GT(share, 0.25);
  EXPECT_LT(share, 0.6);
  EXPECT_GE(t.onBuiltM2 / t.footprintM2, 0.9);
  std::size_t total = 0;
  for (std::size_t n : t.storeys)
    total += n;
  EXPECT_EQ(total, t.buildings.size());
  for (const auto& b : t.buildings) {
    // Every footprint's centre on the town, within its own lot's size.
    EXPECT_GE(b.x, 300 - 1);
    EXPECT_LE(b.x, 1200 + 1);
    EXPECT_GE(b.y, 300 - 1);
    EXPECT_LE(b.y, 1200 + 1);
    EXPECT_GE(b.widthM, 5.0f);
    EXPECT_LE(b.widthM, float(o.lotMaxM * 1.5));
    EXPECT_GE(b.depthM, 5.0f);
    EXPECT_LE(b.depthM, float(o.blockDepthM));
    EXPECT_GE(b.storeys, 1);
    EXPECT_LE(b.storeys, 6);
  }
  // No two buildings overlap (pairs near each other).
  std::map<std::pair<int, int>, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < t.buildings.size(); ++i)
    cells[{int(t.buildings[i].x / 50), int(t.buildings[i].y / 50)}].push_back(i);
  std::size_t clashes = 0;
  for (std::size_t i = 0; i < t.buildings.size(); ++i) {
    const int cx = int(t.buildings[i].x / 50), cy = int(t.buildings[i].y / 50);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (std::size_t j : cells[{cx + dx, cy + dy}])
          if (j > i && overlap(t.buildings[i], t.buildings[j])) ++clashes;
  }
  EXPECT_EQ(clashes, 0u);
  // The streets run along the contours: the plane rises to the north-east, so
  // the buildings face north-west or south-east (mod 90 degrees: 45).
  for (const auto& b : t.buildings) {
    const double a = std::fmod(std::fmod(b.headingRad * 180 / M_PI, 90.0) + 90.0, 90.0);
    EXPECT_NEAR(a, 45.0, 6.0);
  }
  // Deterministic for the seed; another seed, another town.
  const Town again = layOutTown(o, land.dem, land.classes, land.sea);
  ASSERT_EQ(again.buildings.size(), t.buildings.size());
  EXPECT_EQ(std::memcmp(again.buildings.data(), t.buildings.data(),
                        t.buildings.size() * sizeof(town::Building)),
            0);
  o.seed = 8;
  const Town other = layOutTown(o, land.dem, land.classes, land.sea);
  ASSERT_GT(other.buildings.size(), 500u);
  EXPECT_TRUE(other.buildings.size() != t.buildings.size() ||
              std::memcmp(other.buildings.data(), t.buildings.data(),
                          t.buildings.size() * sizeof(town::Building)) != 0);
  // A layout past town.max_buildings is refused, naming the key.
  o.maxBuildings = 100;
  try {
    layOutTown(o, land.dem, land.classes, land.sea);
    ADD_FAILURE() << "no error past max_buildings";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("town.max_buildings"), std::string::npos) << e.what();
  }
}

TEST(Town, buildingsFileRoundTripsAndBrokenFilesAreClearErrors) {
  const fs::path dir = test::freshDir("buildings_file");
  std::vector<town::Building> bs(3);
  for (std::size_t i = 0; i < bs.size(); ++i) {
    bs[i].x = float(10 * i), bs[i].y = 5, bs[i].widthM = 8, bs[i].depthM = 6;
    bs[i].baseM = 1, bs[i].eavesM = 10, bs[i].storeys = 3, bs[i].wall = std::uint8_t(i);
  }
  town::writeBuildingsFile((dir / "b.bin").string(), bs);
  const auto back = town::readBuildingsFile((dir / "b.bin").string());
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(std::memcmp(back.data(), bs.data(), 3 * sizeof(town::Building)), 0);
  std::string bytes = test::readFile(dir / "b.bin");
  auto errorOf = [&](const std::string& b) {
    test::writeFile(dir / "x.bin", b);
    try {
      town::readBuildingsFile((dir / "x.bin").string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(errorOf(bytes.substr(0, 10)).find("truncated"), std::string::npos);
  EXPECT_NE(errorOf("XX" + bytes.substr(2)).find("wrong magic"), std::string::npos);
  EXPECT_NE(errorOf(bytes.substr(0, bytes.size() - 1)).find("says 3 buildings"), std::string::npos);
  std::string nan = bytes;
  const float bad = std::nanf("");
  std::memcpy(nan.data() + 24 + 8, &bad, 4); // the first building's width
  EXPECT_NE(errorOf(nan).find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("").find("truncated"), std::string::npos);
  // A building's footprint test.
  town::Building b;
  b.x = 0, b.y = 0, b.widthM = 10, b.depthM = 4, b.headingRad = float(M_PI / 2);
  EXPECT_TRUE(b.near(0, 4.9, 0));  // the width runs north
  EXPECT_FALSE(b.near(2.1, 0, 0)); // the depth east-west: 2 m each side
  EXPECT_TRUE(b.near(2.5, 0, 0.6));
}

// Issue 20: Haifa's built land is a town, and no plant stands in a house.
TEST(SampleTown, buildingsCoverTheBuiltLandAndNoPlantStandsInOne) {
  const auto j = nlohmann::json::parse(test::readFile(test::sampleBundle() / "report.json"));
  const auto& b = j["buildings"];
  EXPECT_GT(b["count"].get<std::size_t>(), 3000u);
  EXPECT_GE(b["footprint_fraction"].get<double>(), 0.25);
  EXPECT_LE(b["footprint_fraction"].get<double>(), 0.6);
  EXPECT_GE(b["on_built_fraction"].get<double>(), 0.9);
  EXPECT_GT(b["plants_removed"].get<std::size_t>(), 0u);
  const auto buildings = town::readBuildingsFile((test::sampleBundle() / "buildings.bin").string());
  ASSERT_EQ(buildings.size(), b["count"].get<std::size_t>());
  std::map<std::pair<int, int>, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < buildings.size(); ++i)
    for (const auto& c : buildings[i].corners())
      cells[{int(std::floor(c[0] / 40)), int(std::floor(c[1] / 40))}].push_back(i);
  const auto rows = scatter::readPlantsCsv((test::sampleBundle() / "plants.csv").string());
  std::size_t inside = 0;
  for (const auto& p : rows) {
    const auto it = cells.find({int(std::floor(p.x / 40)), int(std::floor(p.y / 40))});
    if (it == cells.end()) continue;
    for (std::size_t k : it->second)
      inside += buildings[k].near(p.x, p.y, 0);
  }
  EXPECT_EQ(inside, 0u);
  // The GIS layer: every footprint, in WGS 84.
  geo::initGdal();
  GDALDataset* ds =
      GDALDataset::Open((test::sampleBundle() / "buildings.geojson").c_str(), GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_TRUE(layer->GetSpatialRef());
  EXPECT_EQ(std::size_t(layer->GetFeatureCount()), buildings.size());
  std::unique_ptr<OGRFeature> f(layer->GetNextFeature());
  ASSERT_TRUE(f);
  EXPECT_EQ(wkbFlatten(f->GetGeometryRef()->getGeometryType()), wkbPolygon);
  EXPECT_GE(f->GetFieldAsInteger("storeys"), 1);
  GDALClose(ds);
}

TEST(Town, outOfRangeKeysAreClearErrors) {
  for (const auto& [toml, key] : std::vector<std::pair<std::string, std::string>>{
           {"[town]\nmax_buildings = 0\n", "max_buildings"},
           {"[town]\nstorey_weights = [0, 0, 0, 0, 0, 0]\n", "storey_weights"},
           {"[town]\nblock_m = [5, 40]\n", "block_m"},
           {"[town]\nlot_width_m = [20, 10]\n", "lot_width_m"},
           {"[town]\nstreet_m = nan\n", "street_m"},
           {"[town]\nroofs = 3\n", "roofs"}}) {
    const std::string e = test::sceneErrorOnSampleDem(toml, "town_keys");
    EXPECT_NE(e.find(key), std::string::npos) << toml << " -> " << e;
  }
}

// Breakwaters and piers are built land in a class map, but no block belongs
// there: land narrower than kMinTownLandWidthM (measured to the traced
// shoreline, a DEM cell's uncertainty added) gets no generated building; a
// wide pier and the mainland do.
TEST(Town, noGeneratedBuildingStandsOnABreakwaterOrANarrowPier) {
  const geo::GridSpec grid{300, 150, 0, 1500, 10};
  geo::Grid<float> dem(grid, -1.0f);
  Classification classes;
  classes.classes.classes = {{"town", classify::Cover::Built, {}, {}, false},
                             {"water", classify::Cover::Water, {}, {}, false}};
  classes.classMap = geo::Grid<std::uint8_t>(grid, 1);
  // The mainland south of y = 600 m; two piers 600 m long running north from
  // it: 40 m wide at x 500..540 m, 100 m wide at x 1500..1600 m.
  auto land = [](double x, double y) {
    return y < 600 || (y < 1200 && ((x >= 500 && x < 540) || (x >= 1500 && x < 1600)));
  };
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c)
      if (land(grid.centreX(c), grid.centreY(r))) {
        dem(c, r) = 3.0f;
        classes.classMap(c, r) = 0;
      }
  classify::SeaSettings sea;
  const classify::Coast coast = classify::reconstructCoast(dem, std::nullopt, sea);
  TownOptions o;
  o.seed = 3;
  std::size_t narrow = 0, wide = 0, mainland = 0;
  auto count = [&](const Town& t) {
    narrow = wide = mainland = 0;
    for (const auto& b : t.buildings) {
      if (b.y < 600)
        ++mainland;
      else if (b.x < 1000)
        ++narrow;
      else
        ++wide;
    }
  };
  count(layOutTown(o, dem, classes, coast.sea));
  EXPECT_GT(narrow, 0u) << "without the coast, the narrow pier is built on (the test's premise)";
  count(layOutTown(o, dem, classes, coast.sea, &coast));
  EXPECT_EQ(narrow, 0u);
  EXPECT_GT(wide, 5u);
  EXPECT_GT(mainland, 100u);
}
