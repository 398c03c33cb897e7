// Terrain meshing of the shared benchmark heightmaps (../shared/bench/heightmaps,
// 10 m cells, value x 500 / 65535 = metres) at a world-space error bound; time
// excludes file I/O. A heightmap that is absent skips its benchmark.
#include "io/image_file.hpp"
#include "mesh/mesher.hpp"
#include "rtin_baseline.hpp"

#include <benchmark/benchmark.h>
#include <chrono>
#include <filesystem>
#include <sys/resource.h>

namespace {

using namespace macchia;

geo::Grid<float> load(const std::string& name) {
  const io::Image16 img =
      io::readImage16(std::string(MACCHIA_SHARED_BENCH) + "/heightmaps/" + name + ".png");
  geo::Grid<float> g(geo::GridSpec{img.width, img.height, -5.0, (img.height - 0.5) * 10.0, 10.0});
  for (std::size_t i = 0; i < g.values().size(); ++i)
    g.values()[i] = float(img.pixels[i * std::size_t(img.channels)] * 500.0 / 65535.0);
  return g;
}

bool present(benchmark::State& state, const char* name) {
  const std::string path = std::string(MACCHIA_SHARED_BENCH) + "/heightmaps/" + name + ".png";
  if (std::filesystem::exists(path)) return true;
  state.SkipWithError("heightmap not present (../shared/bench/heightmaps)");
  return false;
}

void meshHeightmap(benchmark::State& state, const char* name, double bound) {
  if (!present(state, name)) return;
  const geo::Grid<float> h = load(name);
  mesh::MeshSettings s;
  s.errorBoundM = bound;
  s.lods = 1;
  s.pixelIsArea = false;
  s.tileM = 256 * 10.0;
  mesh::TerrainMesh m;
  for (auto _ : state)
    m = mesh::buildTerrainMesh(h, s);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["triangles"] = double(m.triangles());
  state.counters["max_error_m"] = m.maxErrorM;
  state.counters["rms_error_m"] = m.rmsErrorM;
  state.counters["peak_MB"] = double(u.ru_maxrss) / 1024.0;
  state.SetLabel(std::string(name) + " @ " + std::to_string(bound).substr(0, 3) +
                 " m, 256-sample tiles, 2 threads");
}

BENCHMARK_CAPTURE(meshHeightmap, island4097_1m, "island4097", 1.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK_CAPTURE(meshHeightmap, island4097_0_5m, "island4097", 0.5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(meshHeightmap, island4097_2m, "island4097", 2.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK_CAPTURE(meshHeightmap, island1025_1m, "island1025", 1.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK_CAPTURE(meshHeightmap, rugged1025_1m, "rugged1025", 1.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

// The RTIN baseline on the same heightmaps: its midpoint errors are no bound on
// the true error, so the threshold is bisected (timed apart, as search_s) to
// the largest whose mesh keeps the true max error within the bound; the timed
// part is building the error hierarchy and extracting that mesh.
void rtinHeightmap(benchmark::State& state, const char* name, double bound) {
  if (!present(state, name)) return;
  const geo::Grid<float> h = load(name);
  const auto t0 = std::chrono::steady_clock::now();
  const bench::Rtin probe(h);
  double lo = 0, hi = bound, err = probe.maxError(probe.mesh(float(bound)));
  if (err > bound)
    for (int i = 0; i < 14; ++i) {
      const double mid = 0.5 * (lo + hi);
      (probe.maxError(probe.mesh(float(mid))) <= bound ? lo : hi) = mid;
    }
  else
    lo = bound;
  const float threshold = float(lo);
  const double search =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (auto _ : state) {
    const bench::Rtin rtin(h);
    tris = rtin.mesh(threshold);
  }
  state.counters["triangles"] = double(tris.size());
  state.counters["threshold_m"] = threshold;
  state.counters["max_error_m"] = probe.maxError(tris);
  state.counters["search_s"] = search;
  state.SetLabel(std::string(name) + " @ " + std::to_string(bound).substr(0, 3) +
                 " m true error, RTIN, 1 thread");
}

BENCHMARK_CAPTURE(rtinHeightmap, island4097_1m, "island4097", 1.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(rtinHeightmap, island1025_1m, "island1025", 1.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK_CAPTURE(rtinHeightmap, rugged1025_1m, "rugged1025", 1.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

} // namespace

BENCHMARK_MAIN();
