#include "scatter/collision_scatter.hpp"
#include "scatter/grass_scatter.hpp"
#include "scatter/random.hpp"
#include "scatter/survival.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tuple>

using namespace macchia;
using namespace macchia::scatter;

namespace {
// 400 x 300 m of land (a strip of sea on the west), weights constant per species.
struct Field {
  geo::GridSpec dem{40, 30, 0, 300, 10};
  geo::Grid<std::uint8_t> sea{dem, 0};
  geo::Grid<float> shore{dem, 100.0f};
  geo::Grid<float> elevation{dem, 10.0f};
  geo::DemSurface surface{elevation, 0.5, &shore};
  std::vector<WeightGrid> w;
  CoverField field;
  explicit Field(std::vector<float> weights, bool withSea = true) {
    if (withSea)
      for (int r = 0; r < 30; ++r)
        for (int c = 0; c < 4; ++c)
          sea(c, r) = 1, shore(c, r) = -50;
    for (float v : weights)
      w.push_back(WeightGrid::from(geo::Grid<float>(geo::GridSpec{80, 60, 0, 300, 5}, v)));
    field.extent = dem;
    field.sea = &sea;
    field.surface = &surface;
    for (auto& g : w)
      field.weights.push_back(&g);
  }
};

SpeciesDef shrub(double radius, double density) {
  SpeciesDef s;
  s.kind = SpeciesKind::Shrub;
  s.radiusM = radius;
  s.densityPerHa = density;
  s.seedRadiusM = 4 * radius;
  s.seedsPerIteration = 3;
  s.maturityAge = 1;
  s.maxAge = 60;
  s.growth = 0.2;
  return s;
}

double sameSpeciesNeighbourShare(const std::vector<Plant>& p) {
  std::size_t same = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double best = 1e18;
    std::size_t bj = i;
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const double d = std::hypot(p[i].x - p[j].x, p[i].y - p[j].y);
      if (d < best) best = d, bj = j;
    }
    same += p[bj].species == p[i].species;
  }
  return double(same) / double(p.size());
}

void expectNoOverlap(const std::vector<Plant>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE(std::hypot(p[i].x - p[j].x, p[i].y - p[j].y), p[i].radiusM + p[j].radiusM - 1e-4)
          << i << " and " << j;
}
} // namespace

TEST(GrassGrid, exactlyOneCandidatePerCellAndEachInstanceInsideItsCell) {
  Field f({1.0f}, false);
  const RegionGrid regions = RegionGrid::over(f.dem, 64);
  const GrassField g = scatterGrass(f.field, {0}, regions, {2.0, 1.0}, 42);
  EXPECT_EQ(g.candidates, std::size_t(200 * 150));
  EXPECT_EQ(g.total(), std::size_t(200 * 150)); // weight 1 everywhere: every cell grows grass
  std::vector<int> perCell(200 * 150, 0);
  for (int r = 0; r < regions.count(); ++r)
    for (const auto& gi : g.perRegion[std::size_t(r)]) {
      const auto p = g.position(r, gi);
      const int cx = int(std::floor(p[0] / 2.0)), cy = int(std::floor((300.0 - p[1]) / 2.0));
      ASSERT_TRUE(cx >= 0 && cx < 200 && cy >= 0 && cy < 150);
      ++perCell[std::size_t(cy) * 200 + std::size_t(cx)];
      EXPECT_EQ(regions.indexOf(p[0], p[1]), r); // grouped into its own region
    }
  for (int n : perCell)
    ASSERT_EQ(n, 1);
}

TEST(GrassGrid, rouletteFrequenciesMatchTheWeights) {
  Field f({0.2f, 0.3f, 0.5f}, false);
  const GrassField g = scatterGrass(f.field, {0, 1, 2}, RegionGrid::over(f.dem, 64), {1.0, 1.0}, 7);
  std::array<double, 3> n{};
  for (const auto& r : g.perRegion)
    for (const auto& gi : r)
      ++n[std::size_t(g.speciesOf(gi))];
  const double total = n[0] + n[1] + n[2];
  EXPECT_EQ(total, 400.0 * 300.0); // the weights sum to 1: no "no grass" share
  const double expected[3] = {0.2 * total, 0.3 * total, 0.5 * total};
  double chi2 = 0;
  for (int k = 0; k < 3; ++k)
    chi2 += (n[k] - expected[k]) * (n[k] - expected[k]) / expected[k];
  EXPECT_LT(chi2, 13.8); // chi-square, 2 degrees of freedom, p = 0.001
}

TEST(GrassGrid, lowTotalWeightLeavesTheNoGrassShareAndNothingGrowsInTheSea) {
  Field f({0.1f, 0.3f});
  const GrassField g = scatterGrass(f.field, {0, 1}, RegionGrid::over(f.dem, 64), {1.0, 1.0}, 3);
  const double landCells = 360.0 * 300.0;
  EXPECT_NEAR(double(g.total()) / landCells, 0.4, 0.01); // P(grass) = min(1, W) = 0.4
  for (int r = 0; r < g.regions.count(); ++r)
    for (const auto& gi : g.perRegion[std::size_t(r)])
      ASSERT_GE(g.position(r, gi)[0], 40.0);
}

TEST(HighCover, noTwoPlantsOverlapAndTheTargetDensityIsReached) {
  Field f({1.0f, 1.0f});
  const std::vector<SpeciesDef> species{shrub(1.5, 150), shrub(3.0, 60)};
  CollisionStats stats;
  const auto plants =
      scatterHighCover(f.field, species, {0, 1}, RegionGrid::over(f.dem, 64), {}, 11, &stats);
  expectNoOverlap(plants);
  EXPECT_NEAR(double(stats.target), (150.0 + 60.0) * 10.8, 2.0); // 10.8 ha of land
  EXPECT_GE(plants.size(), stats.target * 95 / 100);
  for (const Plant& p : plants)
    EXPECT_GE(p.x, 40.0f - 1e-3f);
}

TEST(HighCover, collisionsHoldAcrossRegionBorders) {
  Field f({1.0f}, false);
  // Dense enough that plants crowd every border of the 32 m regions.
  const auto plants =
      scatterHighCover(f.field, {shrub(1.0, 1500)}, {0}, RegionGrid::over(f.dem, 32), {}, 5);
  EXPECT_GT(plants.size(), 10000u);
  expectNoOverlap(plants);
}

TEST(HighCover, noPlantWhereItsWeightIsZero) {
  Field f({1.0f, 0.0f});
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 40; ++c)
      f.w[0].steps(c, r) = 0; // species 0 absent from the west half
  const auto plants = scatterHighCover(f.field, {shrub(1.0, 200), shrub(1.0, 200)}, {0, 1},
                                       RegionGrid::over(f.dem, 64), {}, 9);
  EXPECT_GT(plants.size(), 500u);
  for (const Plant& p : plants) {
    EXPECT_EQ(p.species, 0);
    EXPECT_GT(p.x, 195.0f); // the 5 m weight cells ramp over one cell
  }
}

TEST(Survival, growsSameSpeciesGrovesWhereCollisionScatteringMixes) {
  Field f({1.0f, 1.0f}, false);
  const std::vector<SpeciesDef> species{shrub(1.5, 120), shrub(1.5, 120)};
  const RegionGrid regions = RegionGrid::over(f.dem, 64);
  const auto random = scatterHighCover(f.field, species, {0, 1}, regions, {}, 21);
  CollisionSettings sparse;
  sparse.densityScale = 0.1;
  const auto start = scatterHighCover(f.field, species, {0, 1}, regions, sparse, 22);
  const auto capacity = speciesTargets(f.field, species, {0, 1}, regions, {});
  const auto grown = simulateSurvival(f.field, species, start, regions, capacity, {25}, 23);
  expectNoOverlap(grown);
  // At the same density (within 15 %).
  EXPECT_NEAR(double(grown.size()), double(random.size()), 0.15 * double(random.size()));
  const double mixed = sameSpeciesNeighbourShare(random), groves = sameSpeciesNeighbourShare(grown);
  EXPECT_NEAR(mixed, 0.5, 0.06);
  EXPECT_GT(groves, mixed + 0.2) << "random " << mixed << ", survival " << groves;
}

TEST(HighCover, aSparseSpeciesKeepsItsWholeTargetAcrossRegions) {
  // 0.5 plants/ha on 10.8 ha of land: a region of 0.41 ha holds 0.2 of one,
  // which rounding region by region would make none.
  Field f({1.0f});
  const RegionGrid regions = RegionGrid::over(f.dem, 64);
  const SpeciesTargets t = speciesTargets(f.field, {shrub(1.0, 0.5)}, {0}, regions, {});
  ASSERT_EQ(t.speciesTotals().size(), 1u);
  EXPECT_NEAR(double(t.speciesTotals()[0]), 0.5 * 10.8, 1.0);
  std::size_t regionsWithOne = 0;
  for (std::size_t n : t.regionTotals())
    regionsWithOne += n > 0;
  EXPECT_EQ(regionsWithOne, t.speciesTotals()[0]); // one here, one there: never two in a region
}

TEST(Survival, endsAtEachSpeciesDensityFromASparseStart) {
  // density_per_ha is the density at the end: each species within 10 % of
  // what its weights ask for, from 30 % of it (rocks, which never seed, from
  // all of it).
  Field f({1.0f, 0.8f, 1.0f}, false);
  SpeciesDef rock = shrub(0.8, 25);
  rock.kind = SpeciesKind::Rock;
  const std::vector<SpeciesDef> species{shrub(0.8, 300), shrub(1.5, 60), rock};
  const RegionGrid regions = RegionGrid::over(f.dem, 64);
  CollisionSettings sparse;
  sparse.densityScale = 0.3;
  auto start = scatterHighCover(f.field, species, {2}, regions, {}, 4);
  const auto living = scatterHighCover(f.field, species, {0, 1}, regions, sparse, 5);
  start.insert(start.end(), living.begin(), living.end());
  const SpeciesTargets want = speciesTargets(f.field, species, {0, 1, 2}, regions, {});
  const auto grown = simulateSurvival(f.field, species, start, regions, want, {12}, 6);
  expectNoOverlap(grown);
  std::vector<std::size_t> n(3, 0);
  for (const auto& p : grown)
    ++n[p.species];
  const auto expected = want.speciesTotals();
  EXPECT_NEAR(double(expected[0]), 300 * 12.0, 12.0);
  EXPECT_NEAR(double(expected[1]), 0.8 * 60 * 12.0, 12.0);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_NEAR(double(n[k]), double(expected[k]), 0.1 * double(expected[k])) << "species " << k;
}

TEST(Survival, theOldDieAndRocksStay) {
  Field f({1.0f, 1.0f}, false);
  SpeciesDef annual = shrub(1.0, 100);
  annual.maxAge = 2;
  annual.seedsPerIteration = 0;
  SpeciesDef rock = shrub(1.0, 20);
  rock.kind = SpeciesKind::Rock;
  const RegionGrid regions = RegionGrid::over(f.dem, 64);
  // As the stage does: the rocks first, alone, then the rest.
  auto start = scatterHighCover(f.field, {annual, rock}, {1}, regions, {}, 1);
  const std::size_t rocks = start.size();
  const auto annuals = scatterHighCover(f.field, {annual, rock}, {0}, regions, {}, 2);
  start.insert(start.end(), annuals.begin(), annuals.end());
  const auto after =
      simulateSurvival(f.field, {annual, rock}, start, regions,
                       speciesTargets(f.field, {annual, rock}, {0, 1}, regions, {}), {4}, 2);
  EXPECT_EQ(after.size(), rocks);
  for (const auto& p : after)
    EXPECT_EQ(p.species, 1);
}

TEST(Scatter, sameSeedSamePlantsWithOneAndTwoThreads) {
  Field f({0.7f, 0.5f, 1.0f});
  const std::vector<SpeciesDef> species{shrub(1.2, 200), shrub(2.0, 80), SpeciesDef{}};
  const RegionGrid regions = RegionGrid::over(f.dem, 64);
  auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    auto plants = scatterHighCover(f.field, species, {0, 1}, regions, {}, 77);
    plants = simulateSurvival(f.field, species, plants, regions,
                              speciesTargets(f.field, species, {0, 1}, regions, {}), {6}, 78);
    const GrassField g = scatterGrass(f.field, {2}, regions, {1.5, 1.0}, 79);
    std::string bytes(reinterpret_cast<const char*>(plants.data()), plants.size() * sizeof(Plant));
    for (const auto& r : g.perRegion)
      bytes.append(reinterpret_cast<const char*>(r.data()), r.size() * sizeof(GrassInstance));
    return bytes;
  };
  const std::string one = run(1), two = run(2);
  EXPECT_GT(one.size(), 1000u);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, run(2));
}

// A tiled build (issue 38): the island scattered whole, and scattered again as
// 2 x 2 and 3 x 3 tiles, each over its core and a halo of regions on the
// island's region grid, keeping what lies in its core, gives the same grass and
// the same high cover to the last bit. The halo the collision passes need is 3
// regions east and west and 1 north and south (docs/tiling.md); with none the
// seams differ.
namespace {
struct Island {
  geo::GridSpec dem{150, 112, 0, 896, 8}; // 1200 x 896 m
  geo::Grid<std::uint8_t> sea{dem, 0};
  geo::Grid<float> shore{dem, 100.0f};
  geo::Grid<float> elevation{dem, 10.0f};
  geo::DemSurface surface{elevation, 0.5, &shore};
  std::vector<WeightGrid> w;
  Island() {
    for (int r = 0; r < dem.height; ++r)
      for (int c = 0; c < dem.width; ++c)
        if (std::hypot(c - 20.0, r - 90.0) < 25) sea(c, r) = 1, shore(c, r) = -20; // a cove
    const geo::GridSpec wg{300, 224, 0, 896, 4};
    geo::Grid<float> a(wg, 0.0f), b(wg, 0.0f), g(wg, 0.0f);
    for (int r = 0; r < wg.height; ++r)
      for (int c = 0; c < wg.width; ++c) {
        const double x = wg.centreX(c), y = wg.centreY(r);
        a(c, r) = float(0.5 + 0.5 * std::sin(x / 97.0) * std::cos(y / 61.0));
        b(c, r) = 1.0f - a(c, r);
        g(c, r) = float(0.5 + 0.5 * std::cos(x / 41.0 + y / 73.0));
      }
    w.push_back(WeightGrid::from(a));
    w.push_back(WeightGrid::from(b));
    w.push_back(WeightGrid::from(g));
  }
  // The field over `extent` (the island's, or a tile's window of it).
  CoverField field(const geo::GridSpec& extent) const {
    CoverField f;
    f.extent = extent;
    f.sea = &sea;
    f.surface = &surface;
    for (const auto& g : w)
      f.weights.push_back(&g);
    return f;
  }
};

using PlantKey = std::tuple<float, float, std::uint16_t, float, float, std::uint8_t>;
std::vector<PlantKey> keys(const std::vector<Plant>& plants) {
  std::vector<PlantKey> k;
  for (const Plant& p : plants)
    k.emplace_back(p.x, p.y, p.species, p.radiusM, p.heightM, p.rotation);
  std::sort(k.begin(), k.end());
  return k;
}

struct Tiled {
  std::vector<PlantKey> plants;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> grass; // island region, instance bits
};

// `n` x `n` tiles of the island's regions, each scattered over its core and a
// halo of `haloCols` x `haloRows` regions.
Tiled scatterTiled(const Island& is, int n, int haloCols, int haloRows, bool survival = false) {
  const std::vector<SpeciesDef> species{shrub(1.0, 900), shrub(2.5, 140), shrub(0.1, 0)};
  const RegionGrid island = RegionGrid::over(is.dem, 32);
  Tiled out;
  std::vector<Plant> all;
  for (int tr = 0; tr < n; ++tr)
    for (int tc = 0; tc < n; ++tc) {
      const int c0 = island.cols * tc / n, c1 = island.cols * (tc + 1) / n;
      const int r0 = island.rows * tr / n, r1 = island.rows * (tr + 1) / n;
      const RegionGrid core = island.window(c0, r0, c1 - c0, r1 - r0);
      const RegionGrid halo = island.window(c0 - haloCols, r0 - haloRows, c1 - c0 + 2 * haloCols,
                                            r1 - r0 + 2 * haloRows);
      // The tile's DEM window: its regions' cells (8 m cells, 32 m regions).
      const int dc0 = halo.col0 * 4, dr0 = halo.row0 * 4;
      const geo::GridSpec ext{std::min(is.dem.width, (halo.col0 + halo.cols) * 4) - dc0,
                              std::min(is.dem.height, (halo.row0 + halo.rows) * 4) - dr0,
                              is.dem.xMinM + dc0 * is.dem.cellM, is.dem.yMaxM - dr0 * is.dem.cellM,
                              is.dem.cellM};
      const CoverField f = is.field(ext);
      CollisionSettings cs;
      cs.targetSeed = 99;
      std::vector<Plant> placed;
      if (survival) { // as the pipeline runs it (stages/scattering.cpp)
        CollisionSettings start = cs;
        start.densityScale = 0.3;
        std::vector<Plant> pool = scatterHighCover(f, species, {0, 1}, halo, start, 19);
        for (Plant& p : pool)
          p.age = std::uint8_t(geo::mix64(5 ^ placeKey(p)) % 30);
        placed = simulateSurvival(f, species, std::move(pool), halo,
                                  speciesTargets(f, species, {0, 1}, halo, cs), {12}, 29);
      } else {
        placed = scatterHighCover(f, species, {0, 1}, halo, cs, 17);
      }
      for (const Plant& p : placed)
        if (core.windowIndexOf(p.x, p.y) >= 0) all.push_back(p);
      // Grass needs no halo: each region is its own.
      const GrassField g = scatterGrass(f, {2}, core, {1.5, 1.0}, 23);
      for (int r = 0; r < core.count(); ++r)
        for (const GrassInstance& gi : g.perRegion[std::size_t(r)])
          out.grass.emplace_back(core.islandIndex(r), gi.bits);
    }
  out.plants = keys(all);
  std::sort(out.grass.begin(), out.grass.end());
  return out;
}
} // namespace

TEST(TiledScatter, tilesWithTheirHaloGiveTheIslandsPlantsAndGrass) {
  const Island is;
  const Tiled whole = scatterTiled(is, 1, 0, 0);
  ASSERT_GT(whole.plants.size(), 50000u);
  ASSERT_GT(whole.grass.size(), 100000u);
  for (const int n : {2, 3}) {
    const Tiled t = scatterTiled(is, n, 3, 1);
    EXPECT_EQ(t.plants.size(), whole.plants.size()) << n;
    EXPECT_TRUE(t.plants == whole.plants) << n << " x " << n << " tiles";
    EXPECT_TRUE(t.grass == whole.grass) << n << " x " << n << " tiles";
  }
  // The halo is needed: without it the plants along the seams differ.
  const Tiled bare = scatterTiled(is, 2, 0, 0);
  EXPECT_FALSE(bare.plants == whole.plants);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < std::min(bare.plants.size(), whole.plants.size()); ++i)
    differ += bare.plants[i] != whole.plants[i];
  EXPECT_GT(differ, 0u);
  std::printf("island: %zu plants, %zu grass; 2 x 2 tiles with no halo: %zu plants (%zu of the "
              "sorted list differ)\n",
              whole.plants.size(), whole.grass.size(), bare.plants.size(), differ);
}

// Survival (the pipeline's default) with its seeds and starting ages keyed to
// each plant's place, not its index in the pool: the competition is still one
// greedy pass in viability order, whose reach is not bounded in principle, but
// it is local in practice. On this island 3 regions east-west and 2 north-south
// already give the island's plants to the bit; the plan's halo is 6 and 3
// (docs/tiling.md). The collision scatter's 3 and 1 are not enough here.
TEST(TiledScatter, survivalWithSeedsKeyedToPlaceGivesTheIslandsPlantsInTiles) {
  const Island is;
  const Tiled whole = scatterTiled(is, 1, 0, 0, true);
  ASSERT_GT(whole.plants.size(), 40000u);
  for (const auto& [n, hc, hr] : {std::tuple{2, 3, 2}, std::tuple{2, 6, 3}, std::tuple{3, 6, 3}}) {
    const Tiled t = scatterTiled(is, n, hc, hr, true);
    EXPECT_TRUE(t.plants == whole.plants) << n << " x " << n << ", halo " << hc << ", " << hr;
  }
  const Tiled thin = scatterTiled(is, 3, 3, 1, true);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < std::min(thin.plants.size(), whole.plants.size()); ++i)
    differ += thin.plants[i] != whole.plants[i];
  std::printf("survival: %zu plants; 3 x 3 tiles with the collision halo (3, 1): %zu of the "
              "sorted list differ\n",
              whole.plants.size(), differ);
  EXPECT_GT(differ, 0u);
}
