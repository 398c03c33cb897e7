// Georeferencing: load + mosaic + resample the full two-tile SRTM DEM
// (2401 x 1201 source cells, ~190 x 110 km) onto the local frame, then slope/aspect.
#include "geo/terrain_params.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

#include <benchmark/benchmark.h>

namespace {

macchia::Scene fullDemScene(macchia::geo::Projection projection) {
  macchia::Scene s;
  s.file = std::string(MACCHIA_SAMPLES) + "/haifa_carmel/bench.toml";
  s.dir = std::string(MACCHIA_SAMPLES) + "/haifa_carmel";
  macchia::RasterInput dem;
  for (const char* t : {"srtm3_tiles/N32E034.hgt", "srtm3_tiles/N32E035.hgt"}) {
    dem.paths.push_back(s.dir / t);
    dem.pathsAsWritten.push_back(t);
  }
  dem.bands = {1};
  dem.options.what = "bench dem";
  s.georeference.dem = dem;
  s.georeference.frame.projection = projection;
  return s; // cell size: the DEM's own finer spacing (~78 m)
}

void georeferenceFullDem(benchmark::State& state) {
  const macchia::Scene scene =
      fullDemScene(state.range(0) ? macchia::geo::Projection::Utm : macchia::geo::Projection::Enu);
  std::size_t cells = 0;
  for (auto _ : state) {
    macchia::Georeferencer g(scene.georeference); // open + mosaic + validate
    macchia::Georeferenced out = g.run();
    cells = out.elevationM.values().size();
    benchmark::DoNotOptimize(out.terrain.slopeDeg.values().data());
  }
  state.counters["cells"] = double(cells);
  state.counters["Mcells/s"] =
      benchmark::Counter(double(cells) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) ? "utm" : "enu");
}
BENCHMARK(georeferenceFullDem)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void slopeAspectOnly(benchmark::State& state) {
  macchia::geo::Grid<float> z(macchia::geo::GridSpec{2401, 1201, 0, 1201 * 80.0, 80.0});
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c)
      z(c, r) = float(100 * std::sin(c * 0.01) * std::cos(r * 0.013));
  for (auto _ : state) {
    auto t = macchia::geo::computeTerrainParams(z);
    benchmark::DoNotOptimize(t.slopeDeg.values().data());
  }
  state.counters["Mcells/s"] = benchmark::Counter(
      double(z.values().size()) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(slopeAspectOnly)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
