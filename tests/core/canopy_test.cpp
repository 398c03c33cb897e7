// Canopy cover: the crowns as drawn, rasterised, over each cover's land pixels.
#include "models/plant_models.hpp"
#include "pipeline/canopy_check.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;

namespace {
// 3 x 3 pixels of 30 m: shrub but the middle of the bottom row (trees) and its
// east corner (sea).
struct Scene3 {
  geo::GridSpec grid{3, 3, 0, 90, 30};
  geo::Grid<std::uint8_t> classes{grid, 0};
  geo::Grid<std::uint8_t> sea{grid, 0};
  std::vector<int> pixelCover{int(classify::Cover::Shrub), int(classify::Cover::Trees)};
  std::vector<scatter::SpeciesDef> species;
  std::vector<std::vector<std::array<float, 2>>> outlines;
  Scene3() {
    classes(1, 2) = 1;
    sea(2, 2) = 1;
    scatter::SpeciesDef bush;
    bush.kind = scatter::SpeciesKind::Shrub;
    bush.radiusM = 1.0;
    bush.crownMinM = bush.crownMaxM = 3.0;
    scatter::SpeciesDef rock = bush;
    rock.kind = scatter::SpeciesKind::Rock;
    species = {bush, rock};
    std::vector<std::array<float, 2>> circle;
    for (int k = 0; k < 64; ++k)
      circle.push_back({float(std::cos(k * M_PI / 32)), float(std::sin(k * M_PI / 32))});
    outlines = {circle, circle};
  }
  auto canopy(const std::vector<scatter::Plant>& plants) const {
    return canopyByCover(plants, species, outlines, classes, pixelCover, sea);
  }
};
scatter::Plant at(double x, double y, int species = 0) {
  scatter::Plant p;
  p.x = float(x), p.y = float(y);
  p.radiusM = 1.0f; // full-grown: the crown is its full 3 m
  p.species = std::uint16_t(species);
  return p;
}
constexpr auto kShrub = std::size_t(classify::Cover::Shrub);
constexpr auto kTrees = std::size_t(classify::Cover::Trees);
} // namespace

TEST(Canopy, aCrownCoversItsOwnAreaOnceAndOnlyOnLand) {
  const Scene3 s;
  const double disc = M_PI * 9.0;
  // Centred in the north-west pixel; the same crown twice is one crown.
  auto one = s.canopy({at(15, 75)});
  EXPECT_EQ(one[kShrub].pixels, 7u); // 9 less the trees pixel and the sea
  EXPECT_NEAR(one[kShrub].areaM2, 7 * 900.0, 1e-9);
  EXPECT_NEAR(one[kShrub].coveredM2, disc, 0.04 * disc); // the 64-gon's cells at 0.5 m
  EXPECT_NEAR(s.canopy({at(15, 75), at(15, 75)})[kShrub].coveredM2, one[kShrub].coveredM2, 1e-9);
  // Across the corner of four pixels, three shrub and the trees one: a quarter each.
  auto corner = s.canopy({at(30, 30)});
  EXPECT_NEAR(corner[kShrub].coveredM2 + corner[kTrees].coveredM2, disc, 0.04 * disc);
  EXPECT_NEAR(corner[kTrees].coveredM2, disc / 4, 0.08 * disc / 4);
  EXPECT_NEAR(corner[kTrees].fraction(), corner[kTrees].coveredM2 / 900.0, 1e-12);
  // Over the sea pixel: nothing counted; a rock is not canopy.
  EXPECT_EQ(s.canopy({at(75, 15)})[kShrub].coveredM2, 0.0);
  EXPECT_EQ(s.canopy({at(15, 75, 1)})[kShrub].coveredM2, 0.0);
  // Seedlings: a crown grows with its plant (half grown, a quarter of the
  // area). Twenty at odd offsets: one small crown's sampling error averages out.
  std::vector<scatter::Plant> young;
  for (int k = 0; k < 20; ++k) {
    young.push_back(at(3 + 5 * (k % 5) + 0.137 * k, 63 + 5 * (k / 5) + 0.291 * k));
    young.back().radiusM = 0.5f;
  }
  EXPECT_NEAR(s.canopy(young)[kShrub].coveredM2, 20 * disc / 4, 0.04 * 20 * disc / 4);
}

TEST(Canopy, outlinesFromTheModelsSpanTheirCrown) {
  for (const char* name : {"Pistacia lentiscus", "Pinus halepensis", "Quercus ilex"}) {
    scatter::SpeciesDef d;
    d.name = name;
    d.kind = scatter::SpeciesKind::Shrub;
    d.radiusM = 1.0;
    d.crownMinM = 1.5, d.crownMaxM = 3.0;
    const auto model = models::makePlantModel(d, models::archetypeOf("", d), 7);
    EXPECT_DOUBLE_EQ(model.radiusM, 2.25); // made at the mean crown
    const auto hull = models::crownOutline(model);
    ASSERT_GE(hull.size(), 8u) << name;
    double area = 0, far = 0;
    for (std::size_t k = 0; k < hull.size(); ++k) {
      const auto& a = hull[k];
      const auto& b = hull[(k + 1) % hull.size()];
      area += 0.5 * (a[0] * b[1] - b[0] * a[1]); // counter-clockwise: positive
      far = std::max(far, double(std::hypot(a[0], a[1])));
    }
    // The area of a unit disc from above (the models are fitted to it: the
    // crown radius is what is drawn); a branching crown is not round, but no
    // limb reaches past 1.7 radii.
    EXPECT_NEAR(area, M_PI, 0.02 * M_PI) << name;
    EXPECT_LT(far, 1.7) << name;
  }
}

// Issue 20: the sample's maquis reads as a thicket and its woodland as a wood.
TEST(SampleCanopy, maquisAndWoodlandAreCoveredAndEachSpeciesStandsAtItsDensity) {
  const auto j = nlohmann::json::parse(test::readFile(test::sampleBundle() / "report.json"));
  EXPECT_GE(j["cover"]["canopy"]["shrub"].get<double>(), 0.6);
  EXPECT_GE(j["cover"]["canopy"]["trees"].get<double>(), 0.4);
  // Bare ground and grass stay open.
  EXPECT_LT(j["cover"]["canopy"]["grass"].get<double>(), 0.3);
  EXPECT_LT(j["cover"]["canopy"]["built"].get<double>(), 0.15);
  for (const auto& [name, d] : j["scatter"]["density"].items()) {
    EXPECT_GT(d["expected"].get<std::size_t>(), 1000u) << name;
    EXPECT_NEAR(d["placed_over_expected"].get<double>(), 1.0, 0.1) << name;
  }
}

// The same on a block alone: the Carmel's south-eastern slopes and wadis (a
// third of the sample, no sea), so the figures above are not one part's good
// average over another's shortfall.
TEST(SampleCanopy, theSouthEasternBlockAloneHoldsTheSameTargets) {
  const auto dir = test::freshDir("canopy_block");
  std::string s = test::sampleSceneText(false);
  const auto at = s.find("[frame]\n");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 8, "[frame]\nextent_lonlat = [34.985, 32.779, 35.023, 32.812]\n");
  test::writeFile(dir / "scene.toml", s);
  const auto r =
      test::runMacchia({"build", (dir / "scene.toml").string(), "-o", (dir / "out").string(), "-q",
                        "--inventory", "none", "--cache-dir", (dir / "cache").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out" / "report.json"));
  EXPECT_GT(j["cover"]["canopy_land_ha"]["shrub"].get<double>(), 100.0);
  EXPECT_GE(j["cover"]["canopy"]["shrub"].get<double>(), 0.6);
  EXPECT_GE(j["cover"]["canopy"]["trees"].get<double>(), 0.4);
  for (const auto& [name, d] : j["scatter"]["density"].items()) {
    if (d["expected"].get<std::size_t>() > 1000) {
      EXPECT_NEAR(d["placed_over_expected"].get<double>(), 1.0, 0.1) << name;
    }
  }
}
