// Frame time at 1280 x 720 over the sample scene from three fixed cameras
// (llvmpipe here), with the terrain triangles drawn.
#include "pipeline/build.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"

#include <benchmark/benchmark.h>
#include <filesystem>

namespace {

using namespace macchia;

const bundle::SceneBundle& sample() {
  static const bundle::SceneBundle b = [] {
    const auto dir = std::filesystem::temp_directory_path() / "macchia-render-bench";
    BuildOptions o;
    o.cache = cache::StageCache::defaultLocation();
    buildScene(loadScene(std::string(MACCHIA_SAMPLES) + "/haifa_carmel/scene.toml"), dir, o);
    return bundle::loadBundle(dir);
  }();
  return b;
}

void frame(benchmark::State& state, double lat, double lon, double agl, double heading,
           double pitch) {
  bundle::CameraRequest r;
  r.lat = lat, r.lon = lon, r.aglM = agl, r.headingDeg = heading, r.pitchDeg = pitch, r.fovDeg = 70;
  const bundle::CameraPose pose = bundle::resolveCamera(sample(), r);
  render::OffscreenContext ctx;
  render::Renderer renderer(sample());
  render::RenderTarget target(1280, 720, 4);
  target.bind();
  render::FrameStats st = renderer.draw(pose, 1280, 720); // warm-up
  double gpuMs = 0;
  for (auto _ : state) {
    st = renderer.draw(pose, 1280, 720);
    // draw() never waits for the GPU; a benchmark frame ends when the GPU is done.
    gpuMs += renderer.gpuFrameMs(true);
  }
  state.counters["gpu_ms"] =
      gpuMs / double(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["triangles"] = double(st.triangles);
  state.counters["tiles"] = st.tilesDrawn;
  state.counters["billboards"] = double(st.billboards);
  std::size_t instances = 0;
  for (std::size_t n : st.instancesPerLod)
    instances += n;
  state.counters["plants"] = double(instances);
}

BENCHMARK_CAPTURE(frame, ridge_wnw, 32.80, 34.99, 150.0, 290.0, -8.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(frame, aerial_cape, 32.79, 34.995, 2200.0, 330.0, -38.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(frame, maquis_ground, 32.8070, 34.9832, 1.7, 60.0, -4.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(frame, shore_walk, 32.79, 34.952, 3.0, 10.0, -3.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

} // namespace

BENCHMARK_MAIN();
