#include "classify/cleanup.hpp"

#include "classify/hsv_classes.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace macchia::classify {

namespace {
// A run of one class in one row: [x0, x1).
struct Run {
  int x0, x1;
  std::uint8_t cls;
};

// Disjoint sets over runs: parent[i] < 0 marks a root holding -size pixels.
struct Components {
  std::vector<std::int32_t> parent;
  std::int32_t root(std::int32_t i) {
    while (parent[std::size_t(i)] >= 0) {
      const std::int32_t p = parent[std::size_t(i)];
      if (parent[std::size_t(p)] >= 0) parent[std::size_t(i)] = parent[std::size_t(p)]; // halving
      i = p;
    }
    return i;
  }
  void unite(std::int32_t a, std::int32_t b) {
    a = root(a), b = root(b);
    if (a == b) return;
    if (parent[std::size_t(a)] > parent[std::size_t(b)]) std::swap(a, b); // a is larger
    parent[std::size_t(a)] += parent[std::size_t(b)];
    parent[std::size_t(b)] = a;
  }
};

// The runs of classes below classCount in one row, in order.
void rowRuns(const std::uint8_t* row, int w, int classCount, std::vector<Run>& runs) {
  runs.clear();
  for (int x = 0; x < w;) {
    const std::uint8_t k = row[x];
    const int x0 = x;
    while (x < w && row[x] == k)
      ++x;
    if (k < classCount) runs.push_back({x0, x, k});
  }
}

// Calls f(run index, run) for every run, row by row, and `link` for each pair
// of 8-connected runs of one class in consecutive rows. The run indices are the
// same on every call, so a second pass finds each run's component without any
// per-pixel label image.
template <class OnRun, class OnLink>
void scanRuns(const geo::Grid<std::uint8_t>& cls, int classCount, OnRun&& onRun, OnLink&& link) {
  const int w = cls.width(), h = cls.height();
  std::vector<Run> above, here;
  std::int32_t aboveFirst = 0, next = 0;
  for (int r = 0; r < h; ++r) {
    rowRuns(cls.row(r), w, classCount, here);
    const std::int32_t hereFirst = next;
    std::size_t j = 0;
    for (std::size_t i = 0; i < here.size(); ++i) {
      const Run& a = here[i];
      onRun(hereFirst + std::int32_t(i), r, a);
      // Runs above touching [x0 - 1, x1] (diagonals included).
      while (j < above.size() && above[j].x1 < a.x0) // ends before x0 - 1
        ++j;
      for (std::size_t k = j; k < above.size() && above[k].x0 <= a.x1; ++k)
        if (above[k].cls == a.cls) link(hereFirst + std::int32_t(i), aboveFirst + std::int32_t(k));
    }
    next += std::int32_t(here.size());
    aboveFirst = hereFirst;
    std::swap(above, here);
  }
}
} // namespace

std::size_t removeSpeckle(geo::Grid<std::uint8_t>& classMap, int classCount, int minAreaPx) {
  if (minAreaPx <= 1) return 0;
  const int w = classMap.width(), h = classMap.height();
  cv::Mat cls(h, w, CV_8U, classMap.values().data());
  // Non-zero: pixels that must take a class from elsewhere (speckle, nodata).
  cv::Mat replace = (cls == kNoClass) / 255;
  // The 8-connected patches of each class, all classes in one pass over runs
  // (one label image per class would be 10 passes and 4 bytes a pixel).
  Components comp;
  scanRuns(
      classMap, classCount,
      [&](std::int32_t, int, const Run& a) { comp.parent.push_back(-std::int32_t(a.x1 - a.x0)); },
      [&](std::int32_t a, std::int32_t b) { comp.unite(a, b); });
  std::size_t changed = 0;
  scanRuns(
      classMap, classCount,
      [&](std::int32_t i, int r, const Run& a) {
        if (-comp.parent[std::size_t(comp.root(i))] >= minAreaPx) return;
        std::uint8_t* rep = replace.ptr<std::uint8_t>(r);
        std::fill(rep + a.x0, rep + a.x1, std::uint8_t(2));
        changed += std::size_t(a.x1 - a.x0);
      },
      [](std::int32_t, std::int32_t) {});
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
