#include "rtin_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace macchia::bench {

Rtin::Rtin(const geo::Grid<float>& heights)
    : h_(heights)
    , size_(heights.width()) {
  const int tile = size_ - 1;
  if (heights.height() != size_ || tile < 2 || (tile & (tile - 1)) != 0)
    throw std::invalid_argument("RTIN needs a (2^k + 1)² grid");
  errors_.assign(std::size_t(size_) * size_, 0.0f);
  const std::int64_t triangles = std::int64_t(tile) * tile * 2 - 2;
  const std::int64_t parents = triangles - std::int64_t(tile) * tile;
  // Smallest triangles first, so each midpoint's error includes its children's.
  for (std::int64_t i = triangles - 1; i >= 0; --i) {
    // The triangle's hypotenuse ends (a, b) from the bits of its id.
    std::int64_t id = i + 2;
    int ax = 0, ay = 0, bx = 0, by = 0, cx = 0, cy = 0;
    if (id & 1)
      bx = by = cx = tile;
    else
      ax = ay = cy = tile;
    while ((id >>= 1) > 1) {
      const int mx = (ax + bx) >> 1, my = (ay + by) >> 1;
      if (id & 1) {
        bx = ax, by = ay, ax = cx, ay = cy;
      } else {
        ax = bx, ay = by, bx = cx, by = cy;
      }
      cx = mx, cy = my;
    }
    const int mx = (ax + bx) >> 1, my = (ay + by) >> 1;
    const std::size_t mid = std::size_t(my) * size_ + mx;
    const float interpolated = 0.5f * (h_(ax, ay) + h_(bx, by));
    float e = std::max(errors_[mid], std::abs(interpolated - h_(mx, my)));
    if (i < parents) {
      const int ccx = mx + my - ay, ccy = my + ax - mx; // the right-angle corner
      e = std::max({e, errors_[std::size_t((ay + ccy) >> 1) * size_ + ((ax + ccx) >> 1)],
                    errors_[std::size_t((by + ccy) >> 1) * size_ + ((bx + ccx) >> 1)]});
    }
    errors_[mid] = e;
  }
}

void Rtin::emit(int ax, int ay, int bx, int by, int cx, int cy, float threshold,
                std::vector<std::array<std::uint32_t, 3>>& out) const {
  const int mx = (ax + bx) >> 1, my = (ay + by) >> 1;
  if (std::abs(ax - cx) + std::abs(ay - cy) > 1 &&
      errors_[std::size_t(my) * size_ + mx] > threshold) {
    emit(cx, cy, ax, ay, mx, my, threshold, out);
    emit(bx, by, cx, cy, mx, my, threshold, out);
  } else {
    auto idx = [&](int x, int y) { return std::uint32_t(y) * std::uint32_t(size_) + x; };
    out.push_back({idx(ax, ay), idx(bx, by), idx(cx, cy)});
  }
}

std::vector<std::array<std::uint32_t, 3>> Rtin::mesh(float threshold) const {
  std::vector<std::array<std::uint32_t, 3>> out;
  const int t = size_ - 1;
  emit(0, 0, t, t, t, 0, threshold, out);
  emit(t, t, 0, 0, 0, t, threshold, out);
  return out;
}

double Rtin::maxError(const std::vector<std::array<std::uint32_t, 3>>& tris) const {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, tris.size()), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double worst) {
        for (std::size_t k = range.begin(); k < range.end(); ++k) {
          int x[3], y[3];
          double z[3];
          for (int v = 0; v < 3; ++v) {
            x[v] = int(tris[k][v] % std::uint32_t(size_));
            y[v] = int(tris[k][v] / std::uint32_t(size_));
            z[v] = h_(x[v], y[v]);
          }
          const double det =
              double(y[1] - y[2]) * (x[0] - x[2]) + double(x[2] - x[1]) * (y[0] - y[2]);
          for (int py = std::min({y[0], y[1], y[2]}); py <= std::max({y[0], y[1], y[2]}); ++py)
            for (int px = std::min({x[0], x[1], x[2]}); px <= std::max({x[0], x[1], x[2]}); ++px) {
              const double l0 =
                  (double(y[1] - y[2]) * (px - x[2]) + double(x[2] - x[1]) * (py - y[2])) / det;
              const double l1 =
                  (double(y[2] - y[0]) * (px - x[2]) + double(x[0] - x[2]) * (py - y[2])) / det;
              const double l2 = 1 - l0 - l1;
              if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
              worst = std::max(worst, std::abs(l0 * z[0] + l1 * z[1] + l2 * z[2] - h_(px, py)));
            }
        }
        return worst;
      },
      [](double a, double b) { return std::max(a, b); });
}

} // namespace macchia::bench
