// The anchor of issue 22's classify comparison: a plain OpenCV program that
// reads an RGB image, converts it to HSV, applies ten HSV ranges in order
// (the sample scene's, first match wins) and writes the class map as a PNG.
//
//   classify-anchor IMAGE OUT.png
#include <array>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {
struct Range {
  double hue0, hue1, sat0, sat1, val0, val1; // degrees, 0..1, 0..1 (as the scene gives them)
};
// The sample's [[classes]] (data_samples/haifa_carmel/scene.toml), one range each.
const std::array<Range, 10> kRanges{{{170, 260, 0.2, 1.0, 0.0, 0.3},
                                     {0, 360, 0.0, 1.0, 0.0, 0.12},
                                     {95, 210, 0.2, 1.0, 0.1, 0.7},
                                     {50, 95, 0.5, 1.0, 0.1, 0.3},
                                     {35, 95, 0.4, 1.0, 0.1, 0.42},
                                     {60, 95, 0.3, 1.0, 0.3, 1.0},
                                     {38, 55, 0.35, 0.55, 0.82, 1.0},
                                     {0, 360, 0.0, 0.3, 0.55, 1.0},
                                     {25, 60, 0.42, 0.8, 0.35, 0.66},
                                     {0, 360, 0.0, 1.0, 0.0, 1.0}}};
} // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: classify-anchor IMAGE OUT.png\n");
    return 2;
  }
  const cv::Mat bgr = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (bgr.empty()) {
    std::fprintf(stderr, "classify-anchor: cannot read %s\n", argv[1]);
    return 2;
  }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL); // hue 0..255 over the full circle
  cv::Mat labels(hsv.size(), CV_8U, cv::Scalar(255)), mask;
  for (int k = int(kRanges.size()) - 1; k >= 0; --k) { // the first range painted last wins
    const Range& r = kRanges[std::size_t(k)];
    cv::inRange(hsv, cv::Scalar(r.hue0 / 360.0 * 255.0, r.sat0 * 255.0, r.val0 * 255.0),
                cv::Scalar(r.hue1 / 360.0 * 255.0, r.sat1 * 255.0, r.val1 * 255.0), mask);
    labels.setTo(k, mask);
  }
  if (!cv::imwrite(argv[2], labels)) {
    std::fprintf(stderr, "classify-anchor: cannot write %s\n", argv[2]);
    return 3;
  }
  return 0;
}
