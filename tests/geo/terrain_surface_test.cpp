#include "geo/colour_space.hpp"
#include "geo/terrain_surface.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace macchia::geo;

namespace {
// A tilted plane z = 2 + 0.1 x - 0.05 y sampled on a 10 m grid.
Grid<float> plane() {
  Grid<float> g(GridSpec{20, 20, 0, 200, 10});
  for (int r = 0; r < 20; ++r)
    for (int c = 0; c < 20; ++c)
      g(c, r) = float(2 + 0.1 * g.spec().centreX(c) - 0.05 * g.spec().centreY(r));
  return g;
}
} // namespace

TEST(TerrainSurface, aMeshSurfaceIsLinearOverItsTrianglesAndTheDemElsewhere) {
  const Grid<float> dem = plane();
  MeshSurface s(dem, 0.5);
  // Two triangles over [50, 150] x [50, 150], 7 m above the plane's corners.
  auto z = [](double x, double y) { return float(9 + 0.1 * x - 0.05 * y); };
  const std::vector<float> v{50,  50,  z(50, 50),   150, 50,  z(150, 50),
                             150, 150, z(150, 150), 50,  150, z(50, 150)};
  const std::vector<std::uint32_t> idx{0, 1, 2, 0, 2, 3};
  s.addTriangles(v.data(), 3, 4, idx.data(), idx.size());
  s.finish();
  EXPECT_EQ(s.triangleCount(), 2u);
  for (double x = 50; x <= 150; x += 12.5)
    for (double y = 50; y <= 150; y += 12.5)
      ASSERT_NEAR(s.terrainM(x, y), z(x, y), 1e-4) << x << " " << y;
  // Outside the triangles: the DEM, bilinear.
  EXPECT_NEAR(s.terrainM(20, 20), sampleBilinear(dem, 20, 20), 1e-9);
  EXPECT_NEAR(s.terrainM(180, 120), sampleBilinear(dem, 180, 120), 1e-9);
  // The normal of the plane: (-0.1, 0.05, 1) normalised.
  const auto n = s.normal(100, 100);
  const double len = std::sqrt(0.1 * 0.1 + 0.05 * 0.05 + 1);
  EXPECT_NEAR(n[0], -0.1 / len, 1e-6);
  EXPECT_NEAR(n[1], 0.05 / len, 1e-6);
  EXPECT_NEAR(n[2], 1 / len, 1e-6);
}

TEST(TerrainSurface, groundIsTheSeaSurfaceOverWaterAndTheShoreDecidesTheSea) {
  Grid<float> dem(GridSpec{10, 10, 0, 100, 10}, -3.0f);
  Grid<float> shore(dem.spec(), 25.0f);
  const DemSurface noShore(dem, 0.5);
  EXPECT_DOUBLE_EQ(noShore.groundM(50, 50), 0.5);
  EXPECT_TRUE(noShore.inSea(50, 50)); // below sea level, no shoreline to say otherwise
  const DemSurface withShore(dem, 0.5, &shore);
  EXPECT_FALSE(withShore.inSea(50, 50)); // a polder: land by the shoreline, under sea level
  EXPECT_DOUBLE_EQ(withShore.terrainM(50, 50), -3.0);
}

TEST(ColourSpace, srgbRoundTripsAndMatchesTheStandardsKnots) {
  for (int v = 0; v < 256; ++v)
    ASSERT_EQ(linearToSrgb8(srgb8ToLinear(v)), v) << v;
  EXPECT_NEAR(srgbToLinear(0.5), 0.21404114, 1e-8);
  EXPECT_NEAR(linearToSrgb(0.0031308), 0.04044994, 1e-7); // the knot: both pieces meet
  EXPECT_NEAR(srgbToLinear(0.04045), 0.04045 / 12.92, 1e-12);
  const Srgb8Encoder table;
  for (double l = 0; l <= 1.0; l += 1.0 / 4096)
    ASSERT_LE(std::abs(int(table(l)) - int(linearToSrgb8(l))), 1) << l;
}
