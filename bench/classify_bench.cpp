// Classification throughput on a large image: the sample's Landsat scene resized
// to 8192² (67 MP), the sample's default class set, haze correction folded in.
// Baseline in the same run: bare cv::cvtColor to HSV + cv::inRange.
#include "classify/classifier.hpp"
#include "classify/cleanup.hpp"
#include "geo/raster_source.hpp"
#include "geo/rgb_image.hpp"
#include "scene/scene.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>
#include <random>
#include <tbb/global_control.h>

namespace {

constexpr int kSize = 8192;

const cv::Mat& bigImage() {
  static const cv::Mat img = [] {
    const macchia::geo::RasterSource src = macchia::geo::RasterSource::open(
        std::string(MACCHIA_SAMPLES) + "/haifa_carmel/landsat8_rgb.tif");
    const auto rgb =
        macchia::geo::toRgbImage(macchia::geo::readNativeBands(src, {1, 2, 3}), 0, 255);
    cv::Mat small(rgb.rgb.height(), rgb.rgb.width(), CV_8UC3,
                  const_cast<macchia::geo::Rgb8*>(rgb.rgb.values().data()));
    cv::Mat big;
    cv::resize(small, big, cv::Size(kSize, kSize), 0, 0, cv::INTER_LINEAR);
    return big;
  }();
  return img;
}

// The same size with every pixel an independent random colour (seeded): the
// worst case for a colour table, no two neighbours alike.
const cv::Mat& randomImage() {
  static const cv::Mat img = [] {
    cv::Mat m(kSize, kSize, CV_8UC3);
    std::mt19937_64 rng(20261217);
    auto* p = reinterpret_cast<std::uint64_t*>(m.data);
    for (std::size_t i = 0; i < std::size_t(kSize) * kSize * 3 / 8; ++i)
      p[i] = rng();
    return m;
  }();
  return img;
}

// state.range(1): 0 the real texture, 1 random pixels.
const cv::Mat& imageFor(const benchmark::State& state) {
  return state.range(1) ? randomImage() : bigImage();
}

const macchia::Scene& sampleScene() {
  static const macchia::Scene s =
      macchia::loadScene(std::string(MACCHIA_SAMPLES) + "/haifa_carmel/scene.toml");
  return s;
}

void setRate(benchmark::State& state) {
  state.counters["MP/s"] = benchmark::Counter(double(kSize) * kSize * state.iterations() / 1e6,
                                              benchmark::Counter::kIsRate);
}

void opencvCvtColorAndInRange(benchmark::State& state) {
  const cv::Mat& img = imageFor(state);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  cv::setNumThreads(1);
  cv::Mat hsv, mask;
  const int ranges = int(state.range(0));
  // One untimed pass first: the outputs' first-touch page faults (slow on this
  // VM) are not the conversion's cost.
  cv::cvtColor(img, hsv, cv::COLOR_RGB2HSV);
  cv::inRange(hsv, cv::Scalar(20, 50, 50), cv::Scalar(40, 255, 255), mask);
  for (auto _ : state) {
    cv::cvtColor(img, hsv, cv::COLOR_RGB2HSV);
    for (int k = 0; k < ranges; ++k)
      cv::inRange(hsv, cv::Scalar(20 + 30 * k, 50, 50), cv::Scalar(40 + 30 * k, 255, 255), mask);
    benchmark::DoNotOptimize(mask.data);
  }
  setRate(state);
  state.SetLabel(std::to_string(ranges) + " inRange" + (state.range(1) ? ", random" : ""));
}
BENCHMARK(opencvCvtColorAndInRange)
    ->ArgsProduct({{1, 3}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void macchiaHazeAndAllClasses(benchmark::State& state) {
  const cv::Mat& img = imageFor(state);
  macchia::geo::Grid<macchia::geo::Rgb8> grid(
      macchia::geo::GridSpec{kSize, kSize, 0, double(kSize), 1});
  std::memcpy(grid.values().data(), img.data, std::size_t(kSize) * kSize * 3);
  const auto& scene = sampleScene();
  const macchia::classify::Classifier classifier(scene.classify.classes);
  const auto haze = macchia::classify::estimateHaze(grid, nullptr, scene.classify.haze);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              std::size_t(state.range(0)));
  macchia::geo::Grid<std::uint8_t> classes(grid.spec());  // reused, as the baseline reuses its Mats
  classifier.classifyInto(grid, nullptr, &haze, classes); // untimed, as for the baseline
  for (auto _ : state) {
    classifier.classifyInto(grid, nullptr, &haze, classes);
    benchmark::DoNotOptimize(classes.values().data());
  }
  setRate(state);
  state.SetLabel(std::to_string(scene.classify.classes.classes.size()) + " classes, " +
                 std::to_string(state.range(0)) + " thread(s)" +
                 (state.range(1) ? ", random" : ""));
}
BENCHMARK(macchiaHazeAndAllClasses)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The haze estimate (once per image, before classifying), timed apart.
void macchiaHazeEstimate(benchmark::State& state) {
  const cv::Mat& img = bigImage();
  macchia::geo::Grid<macchia::geo::Rgb8> grid(
      macchia::geo::GridSpec{kSize, kSize, 0, double(kSize), 1});
  std::memcpy(grid.values().data(), img.data, std::size_t(kSize) * kSize * 3);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              std::size_t(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        macchia::classify::estimateHaze(grid, nullptr, sampleScene().classify.haze));
  setRate(state);
  state.SetLabel(std::to_string(state.range(0)) + " thread(s)");
}
BENCHMARK(macchiaHazeEstimate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void macchiaBuildColourTable(benchmark::State& state) {
  for (auto _ : state) {
    macchia::classify::Classifier c(sampleScene().classify.classes);
    benchmark::DoNotOptimize(&c);
  }
  state.SetLabel("2^24 colours through cv::cvtColor, 2 threads");
}
BENCHMARK(macchiaBuildColourTable)->Unit(benchmark::kMillisecond)->UseRealTime();

void macchiaSpeckleCleanup(benchmark::State& state) {
  const cv::Mat& img = bigImage();
  macchia::geo::Grid<macchia::geo::Rgb8> grid(
      macchia::geo::GridSpec{kSize, kSize, 0, double(kSize), 1});
  std::memcpy(grid.values().data(), img.data, std::size_t(kSize) * kSize * 3);
  const macchia::classify::Classifier classifier(sampleScene().classify.classes);
  const auto classes = classifier.classify(grid, nullptr, nullptr);
  const int n = int(sampleScene().classify.classes.classes.size());
  for (auto _ : state) {
    auto copy = classes;
    benchmark::DoNotOptimize(macchia::classify::removeSpeckle(copy, n, 4 * 30));
  }
  setRate(state);
}
BENCHMARK(macchiaSpeckleCleanup)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

} // namespace

BENCHMARK_MAIN();
