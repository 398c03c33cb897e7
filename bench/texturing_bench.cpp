// Texturing: Eq. (1) for 8 textures x 5 parameters on a 4096² splat grid, then
// normalisation, 8-bit splat maps and the colour map. Parameter rasters
// (bilinear from the DEM-grid inputs, spread noise) are built once and timed
// on their own.
#include "geo/synthetic_terrain.hpp"
#include "geo/terrain_params.hpp"
#include "texturing/splat.hpp"
#include "weights/weighting.hpp"

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

namespace {

using namespace macchia;

struct Inputs {
  geo::GridSpec dem{1024, 1024, 0, 10240, 10};
  geo::Grid<float> elev, shore, infl, coverage;
  geo::TerrainParams terrain;
  std::vector<geo::Grid<float>> classW;
  Inputs() {
    geo::SyntheticTerrainParams p;
    p.fbm.scaleM = 3000;
    p.islandFalloff = 0.3;
    elev = geo::makeSyntheticTerrain(dem, p);
    terrain = geo::computeTerrainParams(elev);
    shore = geo::Grid<float>(dem);
    infl = geo::Grid<float>(dem, 1.0f);
    coverage = geo::Grid<float>(dem, 1.0f);
    classW.assign(3, geo::Grid<float>(dem));
    for (std::size_t i = 0; i < dem.cells(); ++i) {
      shore.values()[i] = elev.values()[i] * 10.0f;
      const float t = 0.5f + 0.5f * std::sin(float(i % 1024) * 0.01f + float(i / 1024) * 0.007f);
      classW[0].values()[i] = t;
      classW[1].values()[i] = 1.0f - t;
      classW[2].values()[i] = 0.5f;
    }
  }
  weights::ParameterInputs params() const {
    weights::ParameterInputs in;
    in.elevationM = &elev;
    in.slopeDeg = &terrain.slopeDeg;
    in.aspectDeg = &terrain.aspectDeg;
    in.shoreDistanceM = &shore;
    in.classInfluence = &infl;
    in.classWeights = &classW;
    in.imageCoverage = &coverage;
    return in;
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

std::vector<weights::WeightSpec> eightTexturesFiveParameters() {
  using weights::ParamRef;
  std::vector<weights::WeightSpec> specs;
  for (int t = 0; t < 8; ++t) {
    weights::WeightSpec s;
    s.name = std::string("t").append(std::to_string(t)); // (GCC 12 PR105651 with "t" + ...)
    auto add = [&](ParamRef::Kind k, double lo, double hi, weights::Curve::Kind c) {
      weights::Factor f;
      f.param.kind = k;
      f.min = lo;
      f.max = hi;
      f.curve.kind = c;
      s.factors.push_back(f);
    };
    add(ParamRef::Kind::Elevation, -50 + 20 * t, 300 + 30 * t, weights::Curve::Kind::Trapezoid);
    add(ParamRef::Kind::Slope, 0, 20 + 8 * t, weights::Curve::Kind::Trapezoid);
    add(ParamRef::Kind::ShoreDistance, -500, 5000, weights::Curve::Kind::Bump);
    weights::Factor cls;
    cls.param.kind = ParamRef::Kind::Class;
    cls.param.classes = {t % 3};
    s.factors.push_back(cls);
    weights::Factor spread;
    spread.param.kind = ParamRef::Kind::Spread;
    spread.param.spread.scaleM = 400;
    spread.param.spread.octaves = 3;
    spread.param.spreadSeed = std::uint64_t(t) + 1;
    spread.min = 0.1 + 0.05 * t;
    spread.max = 1.0;
    spread.curve.kind = weights::Curve::Kind::Trapezoid;
    s.factors.push_back(spread);
    specs.push_back(std::move(s));
  }
  return specs;
}

constexpr int kSplat = 4096;
const geo::GridSpec kGrid{kSplat, kSplat, 0, 10240, 10240.0 / kSplat};

const weights::GridWeighting& weighting() {
  static const weights::Parameters params(inputs().params());
  static const weights::GridWeighting w(eightTexturesFiveParameters(), params, kGrid);
  return w;
}

void setTexelRate(benchmark::State& state) {
  state.counters["Mtexel/s"] = benchmark::Counter(double(kGrid.cells()) * state.iterations() / 1e6,
                                                  benchmark::Counter::kIsRate);
}

void parameterRasters(benchmark::State& state) {
  const weights::Parameters params(inputs().params());
  const auto specs = eightTexturesFiveParameters();
  for (auto _ : state) {
    weights::GridWeighting w(specs, params, kGrid);
    benchmark::DoNotOptimize(&w);
  }
  state.SetLabel("elevation, slope, shore distance, 3 class mixes, 8 spread noises");
}
BENCHMARK(parameterRasters)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void weightingOnly(benchmark::State& state) {
  const auto& w = weighting();
  for (auto _ : state) {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, kGrid.height, 32), [&](const tbb::blocked_range<int>& rows) {
          std::vector<std::vector<float>> buf(8, std::vector<float>(std::size_t(kGrid.width)));
          std::vector<float*> ptrs;
          for (auto& b : buf)
            ptrs.push_back(b.data());
          for (int r = rows.begin(); r < rows.end(); ++r) {
            w.row(r, ptrs);
            benchmark::DoNotOptimize(ptrs[7][0]);
          }
        });
  }
  setTexelRate(state);
  state.SetLabel("8 textures x 5 parameters, 2 threads");
}
BENCHMARK(weightingOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void splatAndColourMap(benchmark::State& state) {
  const auto& w = weighting();
  std::vector<std::array<double, 3>> means;
  for (int t = 0; t < 8; ++t)
    means.push_back({30.0 * t, 200.0 - 20 * t, 100.0});
  for (auto _ : state) {
    auto s = texturing::computeSplat(w, means, 0);
    benchmark::DoNotOptimize(s.maps[0].data());
  }
  setTexelRate(state);
  state.SetLabel("weights + normalise + 2 RGBA maps + colour map, 2 threads");
}
BENCHMARK(splatAndColourMap)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

} // namespace

BENCHMARK_MAIN();
