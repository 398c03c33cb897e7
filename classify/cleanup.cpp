#include "classify/cleanup.hpp"

#include "classify/hsv_classes.hpp"

#include <opencv2/imgproc.hpp>

namespace macchia::classify {

std::size_t removeSpeckle(geo::Grid<std::uint8_t>& classMap, int classCount, int minAreaPx) {
  if (minAreaPx <= 1) return 0;
  const int w = classMap.width(), h = classMap.height();
  cv::Mat cls(h, w, CV_8U, classMap.values().data());
  // Non-zero: pixels that must take a class from elsewhere (speckle, nodata).
  cv::Mat replace = (cls == kNoClass) / 255;
  std::size_t changed = 0;
  cv::Mat mask, labels, stats, centroids; // reused across classes: no page faults per class
  for (int k = 0; k < classCount; ++k) {
    cv::compare(cls, cv::Scalar(k), mask, cv::CMP_EQ);
    if (cv::countNonZero(mask) == 0) continue;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<std::uint8_t> small(std::size_t(n), 0);
    bool any = false;
    for (int i = 1; i < n; ++i)
      if (stats.at<int>(i, cv::CC_STAT_AREA) < minAreaPx) small[i] = 1, any = true;
    if (!any) continue;
    for (int r = 0; r < h; ++r) {
      const int* lab = labels.ptr<int>(r);
      std::uint8_t* rep = replace.ptr<std::uint8_t>(r);
      for (int c = 0; c < w; ++c)
        if (small[lab[c]]) rep[c] = 2, ++changed;
    }
  }
  if (changed == 0) return 0;
  // Fill the speckle from its surroundings: a breadth-first flood from the kept
  // pixels, so each speckle pixel takes the class of the nearest kept one
  // (chessboard distance; ties broken by a fixed neighbour order). Only
  // speckle pixels are visited, which keeps it cheap on large images.
  static constexpr int kDc[8] = {0, -1, 1, 0, -1, 1, -1, 1}, kDr[8] = {-1, 0, 0, 1, -1, -1, 1, 1};
  std::vector<std::int32_t> queue;
  auto flagged = [&](int c, int r) { return replace.at<std::uint8_t>(r, c) == 2; };
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if (!flagged(c, r)) continue;
      for (int k = 0; k < 8; ++k) {
        const int nc = c + kDc[k], nr = r + kDr[k];
        if (nc < 0 || nr < 0 || nc >= w || nr >= h || replace.at<std::uint8_t>(nr, nc) != 0)
          continue;
        cls.at<std::uint8_t>(r, c) = cls.at<std::uint8_t>(nr, nc);
        replace.at<std::uint8_t>(r, c) = 3; // assigned, in the queue
        queue.push_back(r * w + c);
        break;
      }
    }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int r = queue[q] / w, c = queue[q] % w;
    for (int k = 0; k < 8; ++k) {
      const int nc = c + kDc[k], nr = r + kDr[k];
      if (nc < 0 || nr < 0 || nc >= w || nr >= h || !flagged(nc, nr)) continue;
      cls.at<std::uint8_t>(nr, nc) = cls.at<std::uint8_t>(r, c);
      replace.at<std::uint8_t>(nr, nc) = 3;
      queue.push_back(nr * w + nc);
    }
  }
  return changed;
}

} // namespace macchia::classify
