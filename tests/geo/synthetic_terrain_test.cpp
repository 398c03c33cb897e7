#include "geo/noise.hpp"
#include "geo/synthetic_terrain.hpp"

#include <gtest/gtest.h>

using namespace macchia::geo;

TEST(SyntheticTerrain, sameSeedGivesTheSameHeightsAndAnotherSeedDiffers) {
  const GridSpec s{64, 48, -320, 240, 10};
  SyntheticTerrainParams p;
  p.seed = 42;
  const Grid<float> a = makeSyntheticTerrain(s, p), b = makeSyntheticTerrain(s, p);
  p.seed = 43;
  const Grid<float> c = makeSyntheticTerrain(s, p);
  EXPECT_TRUE(std::equal(a.values().begin(), a.values().end(), b.values().begin()));
  EXPECT_FALSE(std::equal(a.values().begin(), a.values().end(), c.values().begin()));
}

TEST(SyntheticTerrain, heightsStayInRangeAndIslandEdgesSinkBelowSeaLevel) {
  const GridSpec s{128, 128, -640, 640, 10};
  SyntheticTerrainParams p;
  p.minM = -25;
  p.maxM = 300;
  p.islandFalloff = 0.3;
  p.fbm.scaleM = 600;
  const Grid<float> g = makeSyntheticTerrain(s, p);
  float lo = 1e9f, hi = -1e9f;
  for (float v : g.values())
    lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GE(lo, -25.0f);
  EXPECT_LE(hi, 300.0f);
  EXPECT_GT(hi, 100.0f); // there is an island
  for (int i = 0; i < 128; ++i) {
    EXPECT_LT(g(i, 0), 0.0f);
    EXPECT_LT(g(0, i), 0.0f);
    EXPECT_LT(g(127, i), 0.0f);
  }
}

TEST(Noise, fbmIsBoundedAndVaries) {
  FbmParams p;
  p.scaleM = 100;
  double lo = 1, hi = -1;
  for (int i = 0; i < 2000; ++i) {
    const double v = fbm(7, i * 3.7, i * 1.3, p);
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  EXPECT_GE(lo, -1.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_GT(hi - lo, 0.5);
}
