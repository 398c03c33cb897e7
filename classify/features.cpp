#include "classify/features.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace macchia::classify {

namespace {

// A missing value (nodata band, DEM hole) as a number the forest can split on:
// far below every real value of every feature.
constexpr float kMissing = -1.0e4f;

float orMissing(double v) {
  return std::isfinite(v) ? float(v) : kMissing;
}

const geo::Grid<float>* bandNamed(const FeatureInputs& in, const std::string& name) {
  for (const auto& [n, g] : in.bands)
    if (n == name) return g;
  return nullptr;
}

} // namespace

Features computeFeatures(const FeatureInputs& in) {
  const geo::GridSpec& spec = in.rgb->spec();
  const int w = spec.width, h = spec.height;
  cv::Mat rgb(h, w, CV_32FC3);
  for (int r = 0; r < h; ++r) {
    auto* p = rgb.ptr<cv::Vec3f>(r);
    const geo::Rgb8* q = in.rgb->row(r);
    for (int c = 0; c < w; ++c)
      p[c] = cv::Vec3f(q[c].r / 255.f, q[c].g / 255.f, q[c].b / 255.f);
  }
  cv::Mat hsv, lab;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV); // H 0..360, S, V 0..1
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab); // L 0..100, a, b about -128..127
  std::vector<cv::Mat> labCh;
  cv::split(lab, labCh);
  // Texture: the window's mean and deviation of lightness; the window's mean
  // colour (a, b) says what a mixed pixel's surroundings are.
  const int win = in.windowPx | 1;
  cv::Mat meanL, meanL2, meanA, meanB;
  const cv::Size k(win, win);
  cv::boxFilter(labCh[0], meanL, CV_32F, k, {-1, -1}, true, cv::BORDER_REFLECT);
  cv::boxFilter(labCh[0].mul(labCh[0]), meanL2, CV_32F, k, {-1, -1}, true, cv::BORDER_REFLECT);
  cv::boxFilter(labCh[1], meanA, CV_32F, k, {-1, -1}, true, cv::BORDER_REFLECT);
  cv::boxFilter(labCh[2], meanB, CV_32F, k, {-1, -1}, true, cv::BORDER_REFLECT);

  Features f;
  f.names = {"hue_x", "hue_y",  "saturation",  "value",  "L",     "a",
             "b",     "L_mean", "L_deviation", "a_mean", "b_mean"};
  for (const auto& [n, g] : in.bands)
    f.names.push_back(n);
  const geo::Grid<float>* nir = bandNamed(in, "nir");
  const geo::Grid<float>* red = bandNamed(in, "red");
  const geo::Grid<float>* green = bandNamed(in, "green");
  const bool ndvi = nir && red, ndwi = nir && green;
  if (ndvi) f.names.push_back("ndvi");
  if (ndwi) f.names.push_back("ndwi");
  if (in.heightM) f.names.push_back("height_m");
  if (in.slopeDeg) f.names.push_back("slope_deg");
  f.count = int(f.names.size());
  f.values.assign(spec.cells() * std::size_t(f.count), 0.0f);

  auto index = [](const geo::Grid<float>* a, const geo::Grid<float>* b, std::size_t i) {
    const double x = a->values()[i], y = b->values()[i];
    return orMissing(std::abs(x + y) > 1e-12 ? (x - y) / (x + y) : std::nan(""));
  };
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (int r = 0; r < h; ++r) {
    const auto* hp = hsv.ptr<cv::Vec3f>(r);
    const auto* lp = lab.ptr<cv::Vec3f>(r);
    for (int c = 0; c < w; ++c) {
      const std::size_t i = std::size_t(r) * w + c;
      float* o = f.values.data() + i * std::size_t(f.count);
      const double s = hp[c][1];
      // Hue as a vector scaled by saturation: continuous across 0°/360° and
      // meaningless (zero) for greys.
      *o++ = float(s * std::cos(hp[c][0] * kDeg));
      *o++ = float(s * std::sin(hp[c][0] * kDeg));
      *o++ = float(s);
      *o++ = hp[c][2];
      *o++ = lp[c][0];
      *o++ = lp[c][1];
      *o++ = lp[c][2];
      const float m = meanL.at<float>(r, c);
      *o++ = m;
      *o++ = std::sqrt(std::max(0.0f, meanL2.at<float>(r, c) - m * m));
      *o++ = meanA.at<float>(r, c);
      *o++ = meanB.at<float>(r, c);
      for (const auto& band : in.bands)
        *o++ = orMissing(band.second->values()[i]);
      if (ndvi) *o++ = index(nir, red, i);
      if (ndwi) *o++ = index(green, nir, i);
      const double x = spec.centreX(c), y = spec.centreY(r);
      const double z = in.heightM ? geo::sampleBilinear(*in.heightM, x, y) : 0.0;
      const bool low = z <= in.terrainFloorM;
      if (in.heightM) *o++ = orMissing(low ? in.terrainFloorM : z);
      if (in.slopeDeg) *o++ = low ? 0.0f : orMissing(geo::sampleBilinear(*in.slopeDeg, x, y));
    }
  }
  return f;
}

} // namespace macchia::classify
