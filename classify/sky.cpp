#include "classify/sky.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace macchia::classify {

std::vector<int> skyline(const geo::Grid<geo::Rgb8>& pic) {
  const int w = pic.width(), h = pic.height();
  cv::Mat rgb(h, w, CV_8UC3, const_cast<geo::Rgb8*>(pic.values().data())), hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV); // H 0..180, S and V 0..255
  cv::Mat candidate(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const cv::Vec3b v = hsv.at<cv::Vec3b>(r, c);
      const bool blue = v[0] >= 85 && v[0] <= 135;
      candidate.at<std::uint8_t>(r, c) = (v[2] > 140 && (blue || v[1] < 40)) ? 255 : 0;
    }
  cv::morphologyEx(candidate, candidate, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  // Sky touches the top: keep the components that reach row 0.
  cv::Mat labels;
  const int n = cv::connectedComponents(candidate, labels, 4, CV_32S);
  std::vector<std::uint8_t> top(std::size_t(n), 0);
  for (int c = 0; c < w; ++c)
    top[std::size_t(labels.at<int>(0, c))] = candidate.at<std::uint8_t>(0, c) ? 1 : 0;
  std::vector<int> line(std::size_t(w), -1);
  for (int c = 0; c < w; ++c) {
    if (!top[std::size_t(labels.at<int>(0, c))]) continue;
    int r = 0;
    while (r < h && top[std::size_t(labels.at<int>(r, c))] && candidate.at<std::uint8_t>(r, c))
      ++r;
    line[std::size_t(c)] = r;
  }
  return line;
}

SkylineFit fitSkyline(const std::vector<int>& photo, const std::vector<int>& render, int height,
                      int maxDx, int maxDy) {
  const int w = int(photo.size());
  auto error = [&](int dx, int dy, int* used) {
    double sum = 0;
    int n = 0;
    for (int x = 0; x < w; ++x) {
      const int xr = x - dx;
      if (xr < 0 || xr >= w) continue;
      const int p = photo[std::size_t(x)], q = render[std::size_t(xr)];
      // Only where both see a skyline inside the frame.
      if (p <= 0 || q <= 0 || p >= height || q >= height) continue;
      sum += std::abs(double(p) - double(q + dy));
      ++n;
    }
    if (used) *used = n;
    return n > w / 4 ? sum / n : std::numeric_limits<double>::infinity();
  };
  SkylineFit f;
  f.unshiftedPx = error(0, 0, &f.columns);
  f.errorPx = std::numeric_limits<double>::infinity();
  for (int dy = -maxDy; dy <= maxDy; ++dy)
    for (int dx = -maxDx; dx <= maxDx; ++dx) {
      const double e = error(dx, dy, nullptr);
      // Ties go to the smaller shift: no drift on flat skylines.
      if (e < f.errorPx - 1e-9 || (std::abs(e - f.errorPx) < 1e-9 &&
                                   std::abs(dx) + std::abs(dy) < std::abs(f.dx) + std::abs(f.dy))) {
        f.errorPx = e;
        f.dx = dx;
        f.dy = dy;
      }
    }
  return f;
}

} // namespace macchia::classify
