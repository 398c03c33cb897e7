#include "classify/forest.hpp"

#include "classify/hsv_classes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/ml.hpp>

namespace macchia::classify {

namespace {

// SplitMix64: a fixed, portable sequence (std::shuffle's is the library's own).
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return std::size_t(next() % n); }
};

template <class T> void shuffle(std::vector<T>& v, SplitMix& rng) {
  for (std::size_t i = v.size(); i > 1; --i)
    std::swap(v[i - 1], v[rng.below(i)]);
}

cv::Ptr<cv::ml::RTrees> train(const Features& f, std::vector<TrainingSample> samples,
                              const ForestSettings& s, std::uint64_t seed) {
  // The forest's bootstrap draws follow the row order; the scene's seed sets it.
  SplitMix rng{seed ^ 0x5EEDF0E57ull};
  shuffle(samples, rng);
  cv::Mat x(int(samples.size()), f.count, CV_32F);
  cv::Mat y(int(samples.size()), 1, CV_32S);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::copy_n(f.row(samples[i].pixel), f.count, x.ptr<float>(int(i)));
    y.at<int>(int(i)) = samples[i].cls;
  }
  auto forest = cv::ml::RTrees::create();
  forest->setMaxDepth(s.maxDepth);
  forest->setMinSampleCount(s.minSamples);
  forest->setActiveVarCount(0); // sqrt(features) per split
  forest->setCalculateVarImportance(false);
  forest->setUseSurrogates(false);
  forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, s.trees, 0.0));
  cv::theRNG().state = seed | 1; // in case the library draws from it
  forest->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y));
  return forest;
}

std::vector<int> predict(const cv::ml::RTrees& forest, const Features& f,
                         const std::vector<std::size_t>& pixels) {
  std::vector<int> out(pixels.size());
  // In slices, so a large image never needs a second copy of all its features.
  constexpr std::size_t kSlice = 1 << 16;
  for (std::size_t s = 0; s < pixels.size(); s += kSlice) {
    const std::size_t n = std::min(kSlice, pixels.size() - s);
    cv::Mat x(int(n), f.count, CV_32F), y;
    for (std::size_t i = 0; i < n; ++i)
      std::copy_n(f.row(pixels[s + i]), f.count, x.ptr<float>(int(i)));
    forest.predict(x, y);
    for (std::size_t i = 0; i < n; ++i)
      out[s + i] = int(std::lround(y.at<float>(int(i))));
  }
  return out;
}

} // namespace

std::int64_t spatialBlock(double xM, double yM, double blockM) {
  const auto bx = std::int64_t(std::floor(xM / blockM));
  const auto by = std::int64_t(std::floor(yM / blockM));
  return bx * 2'000'003 + by;
}

geo::Grid<std::uint8_t> classifyWithForest(const Features& features,
                                           const geo::Grid<std::uint8_t>& valid,
                                           const std::vector<TrainingSample>& samples,
                                           int classCount, const ForestSettings& settings,
                                           std::uint64_t seed) {
  const auto forest = train(features, samples, settings, seed);
  std::vector<std::size_t> pixels;
  for (std::size_t i = 0; i < valid.values().size(); ++i)
    if (valid.values()[i]) pixels.push_back(i);
  const std::vector<int> cls = predict(*forest, features, pixels);
  geo::Grid<std::uint8_t> out(valid.spec(), kNoClass);
  for (std::size_t i = 0; i < pixels.size(); ++i)
    out.values()[pixels[i]] = std::uint8_t(std::clamp(cls[i], 0, classCount - 1));
  return out;
}

Accuracy crossValidate(const Features& features, const std::vector<TrainingSample>& samples,
                       int classCount, const ForestSettings& settings, std::uint64_t seed) {
  Accuracy a;
  a.method = "spatial_cv";
  a.blockM = settings.blockM;
  a.classCount = classCount;
  a.confusion.assign(std::size_t(classCount) * classCount, 0);
  std::vector<std::int64_t> blocks;
  for (const TrainingSample& s : samples)
    blocks.push_back(s.block);
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  SplitMix rng{seed ^ 0xF01D5ull};
  shuffle(blocks, rng);
  a.folds = std::min<int>(settings.folds, int(blocks.size()));
  if (a.folds < 2) return a; // one block: nothing to hold out
  std::map<std::int64_t, int> foldOf;
  for (std::size_t i = 0; i < blocks.size(); ++i)
    foldOf[blocks[i]] = int(i % std::size_t(a.folds));
  for (int k = 0; k < a.folds; ++k) {
    std::vector<TrainingSample> train_, test;
    for (const TrainingSample& s : samples)
      (foldOf[s.block] == k ? test : train_).push_back(s);
    if (train_.empty() || test.empty()) continue;
    const auto forest = train(features, train_, settings, seed + std::uint64_t(k));
    std::vector<std::size_t> pixels;
    for (const auto& s : test)
      pixels.push_back(s.pixel);
    const std::vector<int> got = predict(*forest, features, pixels);
    for (std::size_t i = 0; i < test.size(); ++i)
      ++a.confusion[std::size_t(test[i].cls) * classCount +
                    std::size_t(std::clamp(got[i], 0, classCount - 1))];
  }
  return a;
}

} // namespace macchia::classify
