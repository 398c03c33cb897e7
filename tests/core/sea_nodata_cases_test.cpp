// The nodata rule on real island DEMs whose sea is nodata (issue 35): each
// case is a real DEM edited here, its truth the land it started from.
#include "pipeline/test_island.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"
#include "support/dem_edit.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

struct Built {
  Georeferenced geo;
  std::vector<std::string> warnings;
  classify::Coast coast;
};

Built build(const fs::path& dem, const fs::path& dir, const std::string& demExtra = "") {
  fs::create_directories(dir);
  test::writeFile(dir / "scene.toml", "[scene]\npreset = \"none\"\n[dem]\npath = \"" +
                                          dem.string() + "\"\n" + demExtra + "\n[mesh]\n");
  const Scene scene = loadScene(dir / "scene.toml");
  Built b;
  b.geo = Georeferencer(scene.georeference).run();
  b.warnings = resolveDem(scene.dem, b.geo, std::nullopt);
  b.coast = reconstructCoastline(scene.sea, b.geo, std::nullopt);
  return b;
}

fs::path monacoDem() {
  return test::sourceDir() / "data_samples/monaco_osm/dem_srtm3_monaco.tif";
}
fs::path haifaDem() {
  return test::sampleDir() / "dem_srtm3_wgs84.tif";
}

// One line per case in the test's log, and each hole the rule saw.
void print(const std::string& name, const Built& b, double truthM2) {
  std::printf("%s: land %.2f km2, truth %.2f km2 (%+.1f %%), %zu rings\n", name.c_str(),
              b.coast.landAreaM2 / 1e6, truthM2 / 1e6, 100.0 * (b.coast.landAreaM2 / truthM2 - 1),
              b.coast.rings);
  for (const HoleVerdict& h : b.geo.dem.holes)
    if (!h.edges.empty())
      std::printf("  hole %zu cells [%s] grid %.3f frame %.3f rim %zu at<=h_c %.2f low %.1f m "
                  "below %.3f rises %.2f: %s%s (%s)\n",
                  h.cells, h.edges.c_str(), h.gridShare, h.frameShare, h.rimCells, h.lowRimShare,
                  h.rimLowM, h.belowRimShare, h.risesShare, h.sea ? "sea" : "filled",
                  h.sure ? "" : ", unsure", h.reason.c_str());
}

// The truth of a case: the same DEM uncut (its sea at 0 m), built the same way.
double landOf(const test::EditableDem& d, const fs::path& dir) {
  return build(test::writeDem(d, dir / "uncut.tif"), dir / "uncut").coast.landAreaM2;
}

// The share of the local grid's cells inside DEM pixels [c0, c0+n) x [r0, r0+n) that are sea.
double seaShareIn(const Built& b, const test::EditableDem& d, int c0, int r0, int n) {
  const auto& z = b.geo.elevationM;
  std::size_t in = 0, sea = 0;
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      const geo::LonLat ll = b.geo.frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      const double pc = (ll.lon - d.gt[0]) / d.gt[1], pr = (ll.lat - d.gt[3]) / d.gt[5];
      if (pc >= c0 && pc < c0 + n && pr >= r0 && pr < r0 + n) ++in, sea += b.coast.sea(c, r);
    }
  EXPECT_GT(in, 0u);
  return in ? double(sea) / double(in) : 1.0;
}

// Nodata in the square (what lies beyond the DEM does not count).
bool anyNodata(const test::EditableDem& d, int c0, int r0, int n) {
  for (int r = r0; r < r0 + n; ++r)
    for (int c = c0; c < c0 + n; ++c)
      if (d.inside(c, r) && d.at(c, r) == test::kEditNodata) return true;
  return false;
}

} // namespace

// Real SRTM of a steep coast (Monaco) and a low one (Haifa), their sea (<= 0 m)
// cut to nodata; and the same with the land within two cells of the sea raised
// by 5..15 m first, as SRTM v4.1's water mask leaves the shore pixels.
TEST(SeaAsNodata, steepAndLowRealCoastsKeepTheirLandWithOrWithoutRaisedShorePixels) {
  const fs::path dir = test::freshDir("sea_nodata_coasts");
  for (const auto& [name, file] : {std::pair{"monaco", monacoDem()}, {"haifa", haifaDem()}})
    for (const bool raised : {false, true}) {
      test::EditableDem d = test::readDem(file);
      if (raised) test::raiseShore(d, 2, 0.0f, 7);
      const std::string n = std::string(name) + (raised ? "_raised" : "");
      const double truth = landOf(d, dir / n);
      test::cutSea(d);
      const Built b = build(test::writeDem(d, dir / (n + ".tif")), dir / n);
      print(n, b, truth);
      ASSERT_GT(truth, 5e7) << n;
      EXPECT_NEAR(b.coast.landAreaM2, truth, 0.03 * truth) << n;
      ASSERT_FALSE(b.geo.dem.holes.empty()) << n;
      const HoleVerdict& sea = b.geo.dem.holes.front(); // the largest
      EXPECT_TRUE(sea.sea) << n << ": " << sea.reason;
      EXPECT_TRUE(sea.sure) << n;
      EXPECT_TRUE(b.warnings.empty()) << n << ": " << b.warnings.front();
    }
}

// A test island with cliffs of 50..250 m on its south side, the frame cutting
// it on the west and east so that its sea falls into two holes: the cliff
// side's rim lies nowhere near h_c.
TEST(SeaAsNodata, anIslandCutByTheFrameOnTwoSidesWithCliffsOnOneKeepsItsLand) {
  const fs::path dir = test::freshDir("sea_nodata_island");
  TestIslandOptions o;
  o.landKm2 = 40.0;
  o.cellM = 40.0;
  o.seed = 3;
  makeTestIsland(test::sampleScene(), dir / "island", o);
  test::EditableDem d = test::readDem(dir / "island" / "dem.tif");
  for (int r = d.h / 2; r < d.h; ++r)
    for (int c = 0; c < d.w; ++c) {
      float& v = d.at(c, r);
      if (v <= 0.5f) continue;
      const double t = std::clamp((r - d.h / 2) / (0.15 * d.h), 0.0, 1.0);
      v += float(t * t * (3 - 2 * t) * (150.0 + 100.0 * std::sin(c * 0.07)));
    }
  int c0 = d.w, c1 = 0;
  for (int r = 0; r < d.h; ++r)
    for (int c = 0; c < d.w; ++c)
      if (d.at(c, r) > 0.5f) c0 = std::min(c0, c), c1 = std::max(c1, c);
  const int cut = (c1 - c0) / 5;
  d = d.crop(c0 + cut, 0, c1 - cut, d.h);
  const double truth = landOf(d, dir / "cliffs");
  // The cliffs are there: the south coast's land stands 50 m and more above the sea.
  float southShore = 1e9f;
  for (int c = 0; c < d.w; ++c)
    for (int r = d.h - 1; r > d.h / 2; --r)
      if (d.at(c, r) > 0.5f) {
        southShore = std::min(southShore, d.at(c, r));
        break;
      }
  EXPECT_GT(southShore, 40.0f);
  test::cutSea(d, 0.5f);
  const Built b = build(test::writeDem(d, dir / "cliffs.tif"), dir / "cliffs");
  print("island_cliffs", b, truth);
  EXPECT_NEAR(b.coast.landAreaM2, truth, 0.03 * truth);
  ASSERT_GE(b.geo.dem.holes.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const HoleVerdict& h = b.geo.dem.holes[std::size_t(i)];
    EXPECT_TRUE(h.sea) << i << ": " << h.reason;
    EXPECT_GT(h.gridShare, 0.05) << i;
  }
  EXPECT_GT(std::max(b.geo.dem.holes[0].rimLowM, b.geo.dem.holes[1].rimLowM), 40.0);
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
}

// Voids on land in the same cut DEMs: on the highest ground, on the highest
// stretches of two scene edges (one of them large), in a valley, and a
// reprojected raster's collar wedge in the highest corner. All are filled.
TEST(SeaAsNodata, voidsOnHighGroundAtTheEdgeAndInAValleyAreFilled) {
  const fs::path dir = test::freshDir("sea_nodata_voids");
  for (const auto& [name, file] : {std::pair{"monaco", monacoDem()}, {"haifa", haifaDem()}}) {
    test::EditableDem d = test::readDem(file);
    const double truth = landOf(d, dir / name);
    test::cutSea(d);
    const test::EditableDem cut = d;
    struct Void {
      const char* what;
      int c0, r0, n;
    };
    std::vector<Void> voids;
    // The highest interior cell.
    int bc = 10, br = 10;
    for (int r = 10; r < d.h - 10; ++r)
      for (int c = 10; c < d.w - 10; ++c)
        if (d.at(c, r) > d.at(bc, br)) bc = c, br = r;
    voids.push_back({"summit", bc - 3, br - 3, 7});
    // The highest stretch of each edge whose square lies on land (with a
    // margin: a void beside the sea's hole would join it).
    for (const auto& [edge, n] : {std::pair{'N', 5}, {'S', 5}, {'E', 12}, {'W', 12}}) {
      float best = 20.0f;
      int bestK = -1;
      const int len = edge == 'N' || edge == 'S' ? d.w : d.h;
      for (int k = 3; k + n + 3 < len; ++k) {
        const int c0 = edge == 'N' || edge == 'S' ? k : (edge == 'E' ? d.w - n : 0);
        const int r0 = edge == 'E' || edge == 'W' ? k : (edge == 'S' ? d.h - n : 0);
        const float v = d.at(c0 + n / 2, r0 + n / 2);
        if (v > best && !anyNodata(d, c0 - 3, r0 - 3, n + 6)) best = v, bestK = k;
      }
      if (bestK < 0) continue;
      const int c0 = edge == 'N' || edge == 'S' ? bestK : (edge == 'E' ? d.w - n : 0);
      const int r0 = edge == 'E' || edge == 'W' ? bestK : (edge == 'S' ? d.h - n : 0);
      voids.push_back({"edge", c0, r0, n});
    }
    // A valley: the land cell lying deepest below the ring five cells around it.
    int vc = -1, vr = -1;
    double deepest = 0;
    for (int r = 12; r < d.h - 12; ++r)
      for (int c = 12; c < d.w - 12; ++c) {
        if (anyNodata(d, c - 6, r - 6, 13)) continue;
        double ring = 0;
        for (int k = 0; k < 16; ++k)
          ring += d.at(c + int(std::lround(5 * std::cos(k * M_PI / 8))),
                       r + int(std::lround(5 * std::sin(k * M_PI / 8))));
        if (ring / 16 - d.at(c, r) > deepest) deepest = ring / 16 - d.at(c, r), vc = c, vr = r;
      }
    ASSERT_GT(deepest, 30.0) << name;
    voids.push_back({"valley", vc - 2, vr - 2, 5});
    for (const Void& v : voids)
      test::punch(d, v.c0, v.r0, v.n);
    ASSERT_GE(voids.size(), 4u) << name; // the summit, the valley, two edges at least
    // The collar: a wedge of 15 cells in the highest corner on land.
    const int k = 15;
    int corner = -1;
    float cornerZ = 20.0f;
    for (int i = 0; i < 4; ++i) {
      const int c0 = i % 2 ? d.w - k : 0, r0 = i / 2 ? d.h - k : 0;
      if (!anyNodata(d, c0, r0, k) && d.at(c0 + k / 2, r0 + k / 2) > cornerZ)
        corner = i, cornerZ = d.at(c0 + k / 2, r0 + k / 2);
    }
    if (corner >= 0)
      for (int r = 0; r < k; ++r)
        for (int c = 0; c < k - r; ++c)
          d.at(corner % 2 ? d.w - 1 - c : c, corner / 2 ? d.h - 1 - r : r) = test::kEditNodata;

    const Built b = build(test::writeDem(d, dir / (std::string(name) + ".tif")), dir / name);
    print(std::string(name) + "_voids", b, truth);
    EXPECT_NEAR(b.coast.landAreaM2, truth, 0.03 * truth) << name;
    for (const Void& v : voids)
      EXPECT_EQ(seaShareIn(b, cut, v.c0, v.r0, v.n), 0.0) << name << " " << v.what;
    if (corner >= 0)
      EXPECT_EQ(seaShareIn(b, cut, corner % 2 ? d.w - 5 : 0, corner / 2 ? d.h - 5 : 0, 5), 0.0);
    EXPECT_TRUE(b.warnings.empty()) << name << ": " << b.warnings.front();
  }
}

// A hole the rule cannot be sure of is named in the warnings: where, how
// large, what it became and what nodata_is would do. Here a large void on the
// Carmel's east edge in a bowl the test digs for it: the ground rises away
// from it as from a shore, but its rim stands far above the sea and the
// lowest land.
TEST(SeaAsNodata, aHoleTheRuleCannotDecideIsNamedInTheWarnings) {
  const fs::path dir = test::freshDir("sea_nodata_unsure");
  test::EditableDem d = test::readDem(haifaDem());
  const int radius = 17, cr = d.h - 18;
  ASSERT_GT(d.at(d.w - 1, cr), 60.0f); // the Carmel
  for (int r = cr - radius - 12; r <= cr + radius + 12; ++r)
    for (int c = d.w - radius - 12; c < d.w; ++c) {
      if (!d.inside(c, r)) continue;
      const double dist = std::hypot(c - (d.w - 1), r - cr);
      if (dist < radius)
        d.at(c, r) = test::kEditNodata;
      else if (dist < radius + 12)
        d.at(c, r) = float(120.0 + 8.0 * (dist - radius));
    }
  const Built b = build(test::writeDem(d, dir / "void.tif"), dir / "b");
  print("haifa_bowl_void", b, 1);
  ASSERT_FALSE(b.geo.dem.holes.empty());
  const HoleVerdict& h = b.geo.dem.holes.front();
  EXPECT_FALSE(h.sea) << h.reason;
  EXPECT_FALSE(h.sure);
  EXPECT_GT(h.risesShare, 0.8);
  ASSERT_EQ(b.warnings.size(), 1u);
  const std::string& w = b.warnings[0];
  for (const char* part : {"km²", "°N", "°E", "east edge", "filled as land", "nodata_is = \"sea\""})
    EXPECT_NE(w.find(part), std::string::npos) << part << " in: " << w;
  // And in report.json, with its evidence; on stderr too.
  const auto r = test::runMacchia({"build", (dir / "b" / "scene.toml").string(), "-o",
                                   (dir / "out").string(), "--no-cache", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out" / "report.json"));
  const auto& jh = j["dem"]["holes"][0];
  EXPECT_EQ(jh["verdict"], "filled");
  EXPECT_EQ(jh["sure"], false);
  EXPECT_EQ(jh["edges"], "east");
  EXPECT_NEAR(jh["cells"].get<double>(), double(h.cells), 0.5);
  EXPECT_NE(j["warnings"].dump().find("hole of"), std::string::npos) << j["warnings"];
  EXPECT_NE(r.err.find("hole of"), std::string::npos) << r.err;
}
