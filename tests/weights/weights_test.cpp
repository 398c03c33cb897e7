#include "texturing/splat.hpp"
#include "weights/curve.hpp"
#include "weights/factor.hpp"
#include "weights/parameters.hpp"
#include "weights/weighting.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace macchia;
using namespace macchia::weights;

namespace {
Factor factor(ParamRef::Kind k, double lo, double hi, Curve c = {}) {
  Factor f;
  f.param.kind = k;
  f.min = lo;
  f.max = hi;
  f.curve = c;
  return f;
}
Curve trapezoid(double a, double b) {
  Curve c;
  c.kind = Curve::Kind::Trapezoid;
  c.rampLow = a;
  c.rampHigh = b;
  return c;
}

// Slope rises 1° per column, elevation 10 m per row; 20 x 10 cells of 10 m.
struct Fixture {
  geo::GridSpec spec{20, 10, 0, 100, 10};
  geo::Grid<float> elev{spec}, slope{spec}, aspect{spec, 90.0f}, shore{spec, 500.0f},
      infl{spec, 1.0f};
  std::vector<geo::Grid<float>> classW;
  geo::Grid<float> coverage{spec, 1.0f};
  Fixture() {
    for (int r = 0; r < 10; ++r)
      for (int c = 0; c < 20; ++c) {
        slope(c, r) = float(c) * 2.0f;
        elev(c, r) = float(r) * 10.0f;
      }
    classW.assign(2, geo::Grid<float>(spec, 0.0f));
    for (int r = 0; r < 10; ++r)
      for (int c = 0; c < 20; ++c)
        classW[c < 10 ? 0 : 1](c, r) = 1.0f;
  }
  ParameterInputs inputs() {
    ParameterInputs in;
    in.elevationM = &elev;
    in.slopeDeg = &slope;
    in.aspectDeg = &aspect;
    in.shoreDistanceM = &shore;
    in.classInfluence = &infl;
    in.classWeights = &classW;
    in.imageCoverage = &coverage;
    return in;
  }
};
} // namespace

TEST(Curves, eachCurveAtAndBetweenItsKnots) {
  const Curve box;
  EXPECT_EQ(box(0.0), 1.0);
  EXPECT_EQ(box(0.7), 1.0);
  const Curve t = trapezoid(0.2, 0.4);
  EXPECT_DOUBLE_EQ(t(0.0), 0.0);
  EXPECT_DOUBLE_EQ(t(0.1), 0.5);
  EXPECT_DOUBLE_EQ(t(0.2), 1.0);
  EXPECT_DOUBLE_EQ(t(0.6), 1.0);
  EXPECT_DOUBLE_EQ(t(0.8), 0.5);
  EXPECT_DOUBLE_EQ(t(1.0), 0.0);
  Curve bump;
  bump.kind = Curve::Kind::Bump;
  EXPECT_DOUBLE_EQ(bump(0.0), 0.0);
  EXPECT_DOUBLE_EQ(bump(0.5), 1.0);
  EXPECT_DOUBLE_EQ(bump(0.25), 16.0 * std::pow(0.25 * 0.75, 2));
  Curve pts;
  pts.kind = Curve::Kind::Points;
  pts.points = {{0.0, 0.2}, {0.5, 1.0}, {0.8, 0.4}};
  EXPECT_DOUBLE_EQ(pts(0.0), 0.2);
  EXPECT_DOUBLE_EQ(pts(0.25), 0.6);
  EXPECT_DOUBLE_EQ(pts(0.5), 1.0);
  EXPECT_DOUBLE_EQ(pts(0.65), 0.7);
  EXPECT_DOUBLE_EQ(pts(1.0), 0.4); // beyond the last point: its weight
}

TEST(Factors, areZeroOutsideTheirRangeAndScaleTheRangeOntoTheCurve) {
  const Factor f = factor(ParamRef::Kind::Slope, 10, 30, trapezoid(0.5, 0.0));
  EXPECT_EQ(f(9.99), 0.0);
  EXPECT_EQ(f(30.01), 0.0);
  EXPECT_DOUBLE_EQ(f(10.0), 0.0);
  EXPECT_DOUBLE_EQ(f(15.0), 0.5);
  EXPECT_DOUBLE_EQ(f(30.0), 1.0);
  EXPECT_EQ(f(std::nan("")), 1.0); // unknown (flat aspect) does not veto
  // Aspect ranges wrap through north.
  const Factor north = factor(ParamRef::Kind::Aspect, 300, 60);
  EXPECT_EQ(north(350), 1.0);
  EXPECT_EQ(north(30), 1.0);
  EXPECT_EQ(north(180), 0.0);
  const Factor northBump = factor(ParamRef::Kind::Aspect, 300, 60, [] {
    Curve c;
    c.kind = Curve::Kind::Bump;
    return c;
  }());
  EXPECT_DOUBLE_EQ(northBump(0.0), 1.0); // the middle of 300..60 is north
}

// The bound the scatter quantises against holds every weight, from the scene
// alone: a points curve above 1 raises it, one below 1 does not lower it (an
// unknown value still gives 1).
TEST(Weights, theUpperBoundHoldsEveryWeightTheSpecCanGive) {
  Curve low, high;
  low.kind = high.kind = Curve::Kind::Points;
  low.points = {{0.0, 0.2}, {1.0, 0.5}};
  high.points = {{0.0, 0.0}, {0.5, 3.0}, {1.0, 1.0}};
  WeightSpec spec;
  spec.factors = {factor(ParamRef::Kind::Aspect, 0, 360, low),
                  factor(ParamRef::Kind::Slope, 0, 40, high)};
  const double bound = upperBound(spec);
  EXPECT_DOUBLE_EQ(bound, 3.0);
  double most = 0;
  for (const double aspect : {std::nan(""), 0.0, 180.0, 360.0})
    for (double slope = 0; slope <= 40; slope += 0.5)
      most = std::max(most, spec.factors[0](aspect) * spec.factors[1](slope));
  EXPECT_DOUBLE_EQ(most, 3.0); // NaN aspect (1) x the slope curve's 3
  EXPECT_LE(most, bound);
  WeightSpec plain;
  plain.factors = {factor(ParamRef::Kind::Slope, 0, 40, trapezoid(0.2, 0.2))};
  EXPECT_DOUBLE_EQ(upperBound(plain), 1.0);
  EXPECT_DOUBLE_EQ(upperBound(WeightSpec{}), 1.0);
}

TEST(Weights, equationOneIsTheProductOfTheFactorsOnHandComputedCases) {
  Fixture fx;
  const Parameters params(fx.inputs());
  WeightSpec spec;
  spec.factors = {factor(ParamRef::Kind::Slope, 0, 40, trapezoid(0.5, 0.0)),
                  factor(ParamRef::Kind::Elevation, 0, 100, trapezoid(0.0, 0.5))};
  // Cell (c, r): slope 2c, elevation 10r. At c = 5 (slope 10): 10/40 = 0.25 -> 0.5.
  // At r = 8 (80 m): 0.8 -> falling ramp (1 - 0.8) / 0.5 = 0.4. Product 0.2.
  EXPECT_NEAR(weightAt(spec, params, fx.spec.centreX(5), fx.spec.centreY(8)), 0.2, 1e-9);
  const GridWeighting gw({spec}, params, fx.spec);
  const auto g = gw.grids();
  EXPECT_NEAR(g[0](5, 8), 0.2, 1e-6);
  EXPECT_NEAR(g[0](10, 2), 1.0 * 1.0, 1e-6); // slope 20 -> 0.5 -> 1, elevation 20 -> 1
  EXPECT_NEAR(g[0](19, 5), 1.0, 1e-6);       // slope 38, elevation 50: both 1
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 20; ++c)
      EXPECT_NEAR(g[0](c, r), weightAt(spec, params, fx.spec.centreX(c), fx.spec.centreY(r)), 1e-5);
}

// Streamed one object at a time (rasters freed after their last reader), the
// same weights bit for bit as all at once, in order.
TEST(Weights, streamedGridsAreTheSameAsAllAtOnce) {
  Fixture fx;
  const Parameters params(fx.inputs());
  WeightSpec a, b, c;
  a.factors = {factor(ParamRef::Kind::Slope, 0, 40, trapezoid(0.5, 0.0))};
  b.factors = {factor(ParamRef::Kind::Elevation, 0, 100, trapezoid(0.0, 0.5)),
               factor(ParamRef::Kind::Slope, 5, 30, trapezoid(0.2, 0.2))};
  c.factors = {factor(ParamRef::Kind::Elevation, 20, 90, trapezoid(0.3, 0.0))};
  const auto all = GridWeighting({a, b, c}, params, fx.spec).grids();
  std::vector<std::size_t> order;
  streamObjectGrids({a, b, c}, params, fx.spec, [&](std::size_t k, geo::Grid<float>&& g) {
    order.push_back(k);
    ASSERT_LT(k, all.size());
    EXPECT_TRUE(std::equal(g.values().begin(), g.values().end(), all[k].values().begin(),
                           all[k].values().end()))
        << k;
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(Weights, unknownValuesCountAsOneOnGridsToo) {
  const Factor f = factor(ParamRef::Kind::Slope, 10, 30, trapezoid(0.5, 0.0));
  const float v[4] = {std::nanf(""), 5.0f, 15.0f, std::nanf("")};
  float acc[4] = {1, 1, 1, 0.5f};
  applyFactor(f, v, acc, 4);
  EXPECT_EQ(acc[0], 1.0f);
  EXPECT_EQ(acc[1], 0.0f);
  EXPECT_FLOAT_EQ(acc[2], 0.5f);
  EXPECT_EQ(acc[3], 0.5f);
  Factor cls;
  cls.param.kind = ParamRef::Kind::Class;
  float acc2[4] = {1, 1, 1, 1};
  applyFactor(cls, v, acc2, 4);
  EXPECT_EQ(acc2[0], 1.0f);
  EXPECT_EQ(acc2[1], 5.0f);
}

TEST(Weights, aTextureLimitedToSteepSlopesHasNoWeightOnFlatCells) {
  Fixture fx;
  const Parameters params(fx.inputs());
  WeightSpec steep;
  steep.factors = {factor(ParamRef::Kind::Slope, 30, 90)};
  const auto g = GridWeighting({steep}, params, fx.spec).grids()[0];
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 20; ++c)
      EXPECT_EQ(g(c, r) > 0, fx.slope(c, r) >= 30) << c;
}

TEST(Weights, classFactorsHoldAboveTheCoastalHeightAndCountAsOneBelowIt) {
  Fixture fx;
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 20; ++c)
      fx.infl(c, r) = r >= 5 ? 0.0f : 1.0f; // rows 5+ below h_c
  const Parameters params(fx.inputs());
  Factor cls;
  cls.param.kind = ParamRef::Kind::Class;
  cls.param.classes = {1};
  WeightSpec onClass{"c", {cls}};
  const auto g = GridWeighting({onClass}, params, fx.spec).grids()[0];
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 20; ++c) {
      if (r < 5)
        EXPECT_EQ(g(c, r), c >= 10 ? 1.0f : 0.0f) << c << "," << r; // above h_c
      else
        EXPECT_EQ(g(c, r), 1.0f); // below h_c
    }
  ParameterInputs noImage = fx.inputs();
  noImage.classWeights = nullptr;
  EXPECT_EQ(weightAt(onClass, Parameters(noImage), 5.0, 95.0), 1.0); // no image: slope/height only
}

TEST(Weights, spreadNoiseIsSeededAndFormsPatches) {
  Fixture fx;
  const Parameters params(fx.inputs());
  Factor s;
  s.param.kind = ParamRef::Kind::Spread;
  s.param.spread.scaleM = 50;
  s.param.spread.octaves = 3;
  s.param.spreadSeed = 7;
  s.min = 0.5;
  s.max = 1.0;
  geo::GridSpec big{200, 200, 0, 2000, 10};
  const auto a = params.raster(s.param, big);
  const auto b = params.raster(s.param, big);
  EXPECT_TRUE(std::equal(a.values().begin(), a.values().end(), b.values().begin()));
  int on = 0;
  for (float v : a.values())
    on += s(v) > 0;
  EXPECT_GT(on, 200 * 200 / 10);
  EXPECT_LT(on, 200 * 200 * 9 / 10);
}

TEST(Splat, channelsSumTo255AndTheColourMapIsTheWeightedMeanColour) {
  Fixture fx;
  const Parameters params(fx.inputs());
  // Two textures: weight 1 on the left class / right class, and a third on
  // slopes 10..40 so the middle mixes three.
  Factor left, right;
  left.param.kind = right.param.kind = ParamRef::Kind::Class;
  left.param.classes = {0};
  right.param.classes = {1};
  std::vector<WeightSpec> specs{
      {"a", {left}}, {"b", {right}}, {"c", {factor(ParamRef::Kind::Slope, 10, 40)}}};
  const std::vector<std::array<double, 3>> means{{255, 0, 0}, {0, 0, 255}, {0, 255, 0}};
  const auto s = texturing::computeSplat(GridWeighting(specs, params, fx.spec), means, 0);
  ASSERT_EQ(s.maps.size(), 1u);
  for (std::size_t i = 0; i < fx.spec.cells(); ++i) {
    int sum = 0;
    for (int ch = 0; ch < 4; ++ch)
      sum += s.maps[0][i * 4 + std::size_t(ch)];
    EXPECT_EQ(sum, 255);
  }
  // Column 2 (slope 4): only texture a -> pure red.
  EXPECT_EQ(s.colourMap(2, 3), (geo::Rgb8{255, 0, 0}));
  // Column 12 (slope 24): b and c at 1/2 each -> linear mix of blue and green.
  const geo::Rgb8 mix = s.colourMap(12, 3);
  const double half = 1.055 * std::pow(0.5, 1 / 2.4) - 0.055; // sRGB of linear 0.5
  EXPECT_NEAR(mix.r, 0, 1);
  EXPECT_NEAR(mix.g, 255 * half, 1);
  EXPECT_NEAR(mix.b, 255 * half, 1);
  EXPECT_NEAR(s.maps[0][(3 * 20 + 12) * 4 + 1], 128, 1);
  EXPECT_FALSE(s.everywhereZero[2]);
  EXPECT_NEAR(s.coverage[0] + s.coverage[1] + s.coverage[2], 1.0, 1e-9);
}
