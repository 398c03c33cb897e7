#include "classify/class_weights.hpp"

#include "classify/hsv_classes.hpp"

#include <opencv2/imgproc.hpp>

namespace macchia::classify {

ClassWeights classWeights(const geo::Grid<std::uint8_t>& classMap, int classCount, double widthM) {
  const int w = classMap.width(), h = classMap.height();
  const cv::Mat cls(h, w, CV_8U, const_cast<std::uint8_t*>(classMap.values().data()));
  // A blurred step rises 10 % -> 90 % over 2.563 sigma.
  const double sigmaPx = widthM / 2.563 / classMap.spec().cellM;
  auto blur = [&](const cv::Mat& in, cv::Mat& out) {
    if (sigmaPx < 0.3)
      in.copyTo(out);
    else
      cv::GaussianBlur(in, out, cv::Size(0, 0), sigmaPx, sigmaPx, cv::BORDER_REPLICATE);
  };
  cv::Mat valid, validBlur;
  cv::Mat(cls != kNoClass).convertTo(valid, CV_32F, 1.0 / 255.0);
  blur(valid, validBlur);

  // Blurring leaves float dust (0.99999994, 3e-8) where a weight is exactly 1 or
  // 0: snap it, so "off its class" is exactly 0 and "inside the image" exactly 1.
  auto snap = [](cv::Mat& m) {
    m.setTo(1.0f, m > 1.0f - 1e-5f);
    m.setTo(0.0f, m < 1e-5f);
  };
  snap(validBlur);
  ClassWeights out;
  out.coverage = geo::Grid<float>(classMap.spec());
  validBlur.copyTo(cv::Mat(h, w, CV_32F, out.coverage.values().data()));
  for (int k = 0; k < classCount; ++k) {
    cv::Mat m, mb;
    cv::Mat(cls == k).convertTo(m, CV_32F, 1.0 / 255.0);
    blur(m, mb);
    geo::Grid<float> g(classMap.spec());
    cv::Mat dst(h, w, CV_32F, g.values().data());
    // Normalised convolution; far from any data the weight is 0 (coverage says so).
    cv::Mat denom = cv::max(validBlur, 1e-6);
    cv::divide(mb, denom, dst);
    dst.setTo(0.0f, validBlur < 1e-4);
    cv::min(dst, 1.0, dst);
    snap(dst);
    out.perClass.push_back(std::move(g));
  }
  return out;
}

} // namespace macchia::classify
