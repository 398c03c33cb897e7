#include "geo/horizon.hpp"

#include "geo/cpu_features.hpp"
#include "geo/horizon_simd.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <vector>

namespace macchia::geo {

namespace {
// The samples along one direction (dx east, dy north): one cell at a time near
// the cell, then 8 % further each step (far terrain only matters for its big
// forms, and a 1 m DEM costs ~80 steps, not 1500). On a regular grid their
// offsets in cells are the same from every cell, so they are computed once.
struct Ray {
  std::vector<double> d, cols, rows; // distance (m), offset in columns, in rows
};

Ray makeRay(const GridSpec& g, double dx, double dy, double reachM) {
  Ray ray;
  for (double d = g.cellM; d <= reachM; d += std::max(g.cellM, 0.08 * d)) {
    ray.d.push_back(d);
    ray.cols.push_back(dx * d / g.cellM);
    ray.rows.push_back(-dy * d / g.cellM); // rows run south
  }
  return ray;
}

// The steepest rise (tan of the angle) from cell (c, r) along the ray on the
// bilinear surface, until it leaves the grid; stops early once it passes
// `enough`.
double steepestRise(const Grid<float>& z, int c, int r, const Ray& ray, double enough) {
  const int w = z.width(), h = z.height();
  const double z0 = z(c, r), maxC = w - 1, maxR = h - 1;
  const int lastC = std::max(0, w - 2), lastR = std::max(0, h - 2);
  double best = -1e9;
  for (std::size_t k = 0; k < ray.d.size(); ++k) {
    const double fc = c + ray.cols[k], fr = r + ray.rows[k];
    if (fc < 0 || fr < 0 || fc > maxC || fr > maxR) break;
    const int c0 = std::min(int(fc), lastC), r0 = std::min(int(fr), lastR);
    const int c1 = std::min(c0 + 1, w - 1), r1 = std::min(r0 + 1, h - 1);
    const double tx = fc - c0, ty = fr - r0;
    const float* row0 = z.row(r0);
    const float* row1 = z.row(r1);
    const double top = double(row0[c0]) * (1 - tx) + double(row0[c1]) * tx;
    const double bottom = double(row1[c0]) * (1 - tx) + double(row1[c1]) * tx;
    const double rise = (top * (1 - ty) + bottom * ty - z0) / ray.d[k];
    if (rise > best) {
      best = rise;
      if (best > enough) break;
    }
  }
  return best;
}
} // namespace

Grid<std::uint8_t> sunVisibility(const Grid<float>& z, double azimuthDeg, double elevationDeg,
                                 double reachM) {
  Grid<std::uint8_t> out(z.spec(), 0);
  if (elevationDeg <= -0.27) return out; // the whole disc is below the horizon
  const double a = azimuthDeg * M_PI / 180.0;
  const Ray ray = makeRay(z.spec(), std::sin(a), std::cos(a), reachM);
  constexpr double kHalfDisc = 0.265 * M_PI / 180.0;
  const double top = std::tan(elevationDeg * M_PI / 180.0 + kHalfDisc);
  const double bottom = std::tan(elevationDeg * M_PI / 180.0 - kHalfDisc);
  tbb::parallel_for(0, z.height(), [&](int r) {
    for (int c = 0; c < z.width(); ++c) {
      const double rise = steepestRise(z, c, r, ray, top);
      // The share of the disc above the terrain's horizon, linear in angle's tan.
      const double seen = rise <= bottom ? 1.0 : rise >= top ? 0.0 : (top - rise) / (top - bottom);
      out(c, r) = std::uint8_t(std::lround(255.0 * seen));
    }
  });
  return out;
}

Grid<std::uint8_t> skyView(const Grid<float>& z, int directions, double reachM) {
  Grid<std::uint8_t> out(z.spec(), 255);
  directions = std::clamp(directions, 4, 64);
  std::vector<Ray> rays;
  for (int i = 0; i < directions; ++i) {
    const double a = 2 * M_PI * (i + 0.5) / directions;
    rays.push_back(makeRay(z.spec(), std::sin(a), std::cos(a), reachM));
  }
  const int w = z.width(), h = z.height();
  const double maxC = w - 1, maxR = h - 1;
  const int lastC = std::max(0, w - 2), lastR = std::max(0, h - 2);
  const bool simd = w >= 2 && cpuHasAvx2();
  // steepestRise for a whole row of cells at once, one ray step at a time:
  // every cell of the row samples the same two DEM rows at a step, so each
  // step sweeps those rows in order instead of each cell jumping between
  // rows, and four cells go at once (geo/horizon_simd.cpp). The arithmetic
  // is steepestRise's, operation for operation: the bytes are the same. A ray
  // leaves the grid once and for all (its offsets grow with distance), so a
  // cell out of range at a step is out at every later one, as at its break.
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    const auto n = std::size_t(w);
    std::vector<double> best(n), hidden(n);
    for (int r = rows.begin(); r < rows.end(); ++r) {
      const float* zr = z.row(r);
      std::fill(hidden.begin(), hidden.end(), 0.0);
      for (const Ray& ray : rays) {
        std::fill(best.begin(), best.end(), -1e9);
        for (std::size_t k = 0; k < ray.d.size(); ++k) {
          const double fr = r + ray.rows[k];
          if (fr < 0 || fr > maxR) break;
          const int r0 = std::min(int(fr), lastR), r1 = std::min(r0 + 1, h - 1);
          RiseStep step{z.row(r0), z.row(r1), zr, w, ray.cols[k], fr - r0, ray.d[k], lastC};
          for (int c = simd ? steepestRiseStepAvx2(step, best.data()) : 0; c < w; ++c) {
            const double fc = c + step.colOffset;
            // A rise past steepestRise's `enough` (1e9) stopped its ray.
            if (fc < 0 || fc > maxC || best[std::size_t(c)] > 1e9) continue;
            const int c0 = std::min(int(fc), lastC), c1 = std::min(c0 + 1, w - 1);
            const double tx = fc - c0, ty = step.ty;
            const double top = double(step.row0[c0]) * (1 - tx) + double(step.row0[c1]) * tx;
            const double bottom = double(step.row1[c0]) * (1 - tx) + double(step.row1[c1]) * tx;
            const double rise = (top * (1 - ty) + bottom * ty - double(zr[c])) / step.d;
            if (rise > best[std::size_t(c)]) best[std::size_t(c)] = rise;
          }
        }
        for (int c = 0; c < w; ++c) {
          const double rise = std::max(0.0, best[std::size_t(c)]);
          hidden[std::size_t(c)] += rise * rise / (1.0 + rise * rise); // sin² of the horizon angle
        }
      }
      for (int c = 0; c < w; ++c)
        out(c, r) = std::uint8_t(std::lround(255.0 * (1.0 - hidden[std::size_t(c)] / directions)));
    }
  });
  return out;
}

} // namespace macchia::geo
