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

std::vector<int> skylineFromDepth(const std::vector<float>& depth, int w, int h, float skyDepth) {
  std::vector<int> line(std::size_t(w), -1);
  for (int c = 0; c < w; ++c) {
    int r = 0;
    while (r < h && depth[std::size_t(r) * w + c] == skyDepth)
      ++r;
    line[std::size_t(c)] = r == 0 ? -1 : r;
  }
  return line;
}

SkylineFit fitSkyline(const std::vector<int>& photo, const std::vector<int>& render, int height,
                      int maxDx, int maxDy) {
  const int w = int(photo.size());
  auto inside = [&](int v) { return v > 0 && v < height; };
  auto error = [&](double dx, double dy, int* used) {
    double sum = 0;
    int n = 0;
    for (int x = 0; x < w; ++x) {
      const double xr = x - dx;
      const int x0 = int(std::floor(xr));
      if (x0 < 0 || x0 >= w) continue;
      const double t = xr - x0;
      const int p = photo[std::size_t(x)], q0 = render[std::size_t(x0)];
      const int q1 = x0 + 1 < w ? render[std::size_t(x0 + 1)] : q0;
      // Only where both see a skyline inside the frame.
      if (!inside(p) || !inside(q0) || (t > 0 && !inside(q1))) continue;
      sum += std::abs(double(p) - ((1 - t) * q0 + t * q1 + dy));
      ++n;
    }
    if (used) *used = n;
    return n > w / 4 ? sum / n : std::numeric_limits<double>::infinity();
  };
  SkylineFit f;
  f.unshiftedPx = error(0, 0, &f.columns);
  f.errorPx = f.unshiftedPx;
  auto consider = [&](double dx, double dy) {
    if (std::abs(dx) > maxDx + 1e-9 || std::abs(dy) > maxDy + 1e-9) return;
    const double e = error(dx, dy, nullptr);
    // Ties go to the smaller shift: no drift on flat skylines.
    if (e < f.errorPx - 1e-9 || (std::abs(e - f.errorPx) < 1e-9 &&
                                 std::abs(dx) + std::abs(dy) < std::abs(f.dx) + std::abs(f.dy))) {
      f.errorPx = e;
      f.dx = dx;
      f.dy = dy;
    }
  };
  if (maxDx == 0 && maxDy == 0) return f;
  double step = std::max(1.0, std::ceil(std::max(maxDx, maxDy) / 8.0));
  for (double dy = -std::floor(maxDy / step) * step; dy <= maxDy + 1e-9; dy += step)
    for (double dx = -std::floor(maxDx / step) * step; dx <= maxDx + 1e-9; dx += step)
      consider(dx, dy);
  while (step > 0.125 + 1e-9) {
    step /= 2;
    const double cx = f.dx, cy = f.dy;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i)
        consider(cx + i * step, cy + j * step);
  }
  return f;
}

} // namespace macchia::classify
