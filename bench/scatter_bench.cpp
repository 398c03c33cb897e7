// Scattering: grass candidates per second (weight rasters precomputed), high
// cover to 12 M plants over 10 x 10 km, and the survival simulation.
#include "scatter/collision_scatter.hpp"
#include "scatter/grass_scatter.hpp"
#include "scatter/survival.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

namespace {

using namespace macchia;
using namespace macchia::scatter;

struct Field {
  geo::GridSpec dem;
  geo::Grid<std::uint8_t> sea;
  std::vector<WeightGrid> w;
  CoverField field;
  Field(double sizeM, int species)
      : dem{int(sizeM / 10), int(sizeM / 10), 0, sizeM, 10} {
    sea = geo::Grid<std::uint8_t>(dem, 0);
    for (int k = 0; k < species; ++k) {
      geo::Grid<float> g(dem);
      for (int r = 0; r < dem.height; ++r)
        for (int c = 0; c < dem.width; ++c)
          g(c, r) = float(0.5 + 0.5 * std::sin(0.01 * c * (k + 1) + 0.013 * r)) / float(species);
      w.push_back(WeightGrid::from(g));
    }
    field.extent = dem;
    field.sea = &sea;
    for (auto& g : w)
      field.weights.push_back(&g);
  }
};

double peakMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

void grassCandidates(benchmark::State& state) {
  static Field f(10000, 6);
  const RegionGrid regions = RegionGrid::over(f.dem, 128);
  std::size_t candidates = 0, instances = 0;
  for (auto _ : state) {
    const GrassField g = scatterGrass(f.field, {0, 1, 2, 3, 4, 5}, regions, {1.0, 1.0}, 1);
    candidates += g.candidates;
    instances = g.total();
  }
  state.counters["Mcandidates/s"] =
      benchmark::Counter(double(candidates) / 1e6, benchmark::Counter::kIsRate);
  state.counters["instances"] = double(instances);
  state.SetLabel("10 x 10 km, 1 m cells (100 M candidates), 6 species, 2 threads");
}
BENCHMARK(grassCandidates)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void highCover12M(benchmark::State& state) {
  static Field f(10000, 1);
  f.w[0] = WeightGrid::from(geo::Grid<float>(f.dem, 1.0f));
  SpeciesDef s;
  s.radiusM = 1.0;
  s.densityPerHa = 1200; // 12 M plants on 10,000 ha, centres >= 2 m apart
  const RegionGrid regions = RegionGrid::over(f.dem, 128);
  CollisionSettings cs;
  cs.attemptsPerPlant = 8;
  std::size_t placed = 0, attempts = 0;
  for (auto _ : state) {
    CollisionStats st;
    const auto plants = scatterHighCover(f.field, {s}, {0}, regions, cs, 3, &st);
    placed += plants.size();
    attempts = st.attempts;
    benchmark::DoNotOptimize(plants.data());
  }
  state.counters["plants"] = double(placed) / double(state.iterations());
  state.counters["Mplants/s"] =
      benchmark::Counter(double(placed) / 1e6, benchmark::Counter::kIsRate);
  state.counters["attempts"] = double(attempts);
  state.counters["peak_MB"] = peakMb();
  state.SetLabel("radius 1 m, 10 x 10 km, 2 threads");
}
BENCHMARK(highCover12M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void survival100k(benchmark::State& state) {
  static Field f(3200, 2); // 1,024 ha
  SpeciesDef a;
  a.radiusM = 1.5;
  a.densityPerHa = double(state.range(0)); // per species: 50/ha gives 102.4 k plants
  a.seedRadiusM = 6;
  a.seedsPerIteration = 2;
  a.maturityAge = 2;
  a.maxAge = 80;
  a.growth = 0.1;
  SpeciesDef b = a;
  b.radiusM = 2.0;
  for (auto& g : f.w)
    g = WeightGrid::from(geo::Grid<float>(f.dem, 1.0f));
  const RegionGrid regions = RegionGrid::over(f.dem, 128);
  const std::vector<SpeciesDef> species{a, b};
  const auto start = scatterHighCover(f.field, species, {0, 1}, regions, {}, 4);
  const auto capacity = speciesTargets(f.field, species, {0, 1}, regions, {});
  std::size_t n = 0;
  for (auto _ : state) {
    const auto out = simulateSurvival(f.field, species, start, regions, capacity, {100}, 5);
    n = out.size();
  }
  state.counters["start_plants"] = double(start.size());
  state.counters["end_plants"] = double(n);
  state.SetLabel("100 iterations, 2 species, 2 threads");
}
BENCHMARK(survival100k)
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

} // namespace

BENCHMARK_MAIN();
