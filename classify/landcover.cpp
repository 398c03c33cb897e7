#include "classify/landcover.hpp"

#include "classify/hsv_classes.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

namespace macchia::classify {

geo::Grid<std::uint8_t> landcoverClassMap(const geo::Grid<float>& codes,
                                          const std::vector<std::pair<double, int>>& classOf) {
  geo::Grid<std::uint8_t> out(codes.spec(), kNoClass);
  const auto in = codes.values();
  auto dst = out.values();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const float v = in[i];
    if (!std::isfinite(v)) continue;
    // Codes are integers in every map we know; the nearest one is the code.
    const double code = std::round(double(v));
    const auto it =
        std::lower_bound(classOf.begin(), classOf.end(), std::pair<double, int>{code, -1});
    if (it != classOf.end() && it->first == code) dst[i] = std::uint8_t(it->second);
  }
  return out;
}

LandcoverSamples landcoverSamples(const geo::Grid<std::uint8_t>& classMap,
                                  const geo::Grid<std::uint8_t>& valid, int classCount, int edgePx,
                                  double blockM, std::size_t maxPerClass, std::uint64_t seed) {
  const geo::GridSpec& g = classMap.spec();
  LandcoverSamples out;
  out.perClass.assign(std::size_t(classCount), 0);
  const cv::Mat cm(g.height, g.width, CV_8UC1, const_cast<std::uint8_t*>(classMap.values().data()));
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * edgePx + 1, 2 * edgePx + 1));
  std::mt19937_64 rng(seed ^ 0x6c616e64636f7672ull); // "landcovr": its own stream
  for (int k = 0; k < classCount; ++k) {
    cv::Mat mask = cm == k, inner;
    // Pixels off the grid count as another class: the map's border is an edge too.
    cv::erode(mask, inner, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    std::vector<std::size_t> pixels;
    for (int r = 0; r < g.height; ++r) {
      const std::uint8_t* row = inner.ptr<std::uint8_t>(r);
      for (int c = 0; c < g.width; ++c)
        if (row[c] && valid(c, r)) pixels.push_back(std::size_t(r) * std::size_t(g.width) + c);
    }
    out.interior += pixels.size();
    if (pixels.size() > maxPerClass) {
      // A partial Fisher-Yates: the first maxPerClass are a uniform choice.
      for (std::size_t i = 0; i < maxPerClass; ++i)
        std::swap(
            pixels[i],
            pixels[i + std::uniform_int_distribution<std::size_t>(0, pixels.size() - 1 - i)(rng)]);
      pixels.resize(maxPerClass);
      std::sort(pixels.begin(), pixels.end());
    }
    out.perClass[std::size_t(k)] = pixels.size();
    for (const std::size_t p : pixels) {
      const int c = int(p % std::size_t(g.width)), r = int(p / std::size_t(g.width));
      out.samples.push_back({p, k, spatialBlock(g.centreX(c), g.centreY(r), blockM)});
    }
  }
  return out;
}

} // namespace macchia::classify
