#include "geo/horizon.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/parallel_for.h>

namespace macchia::geo {

namespace {
// The steepest rise (tan of the angle) from cell (c, r) towards unit direction
// (dx east, dy north) within reach, stepping one cell at a time on the
// bilinear surface; stops early once it passes `enough`.
double steepestRise(const Grid<float>& z, int c, int r, double dx, double dy, double reachM,
                    double enough) {
  const GridSpec& g = z.spec();
  const double x0 = g.centreX(c), y0 = g.centreY(r), z0 = z(c, r);
  double best = -1e9;
  // One cell at a time near the cell, then 8 % further each step: far terrain
  // only matters for its big forms, and a 1 m DEM costs ~80 steps, not 1500.
  for (double d = g.cellM; d <= reachM; d += std::max(g.cellM, 0.08 * d)) {
    const double x = x0 + dx * d, y = y0 + dy * d;
    const double fc = g.colOf(x), fr = g.rowOf(y);
    if (fc < 0 || fr < 0 || fc > g.width - 1 || fr > g.height - 1) break;
    const double rise = (sampleBilinear(z, x, y) - z0) / d;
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
  const double a = azimuthDeg * M_PI / 180.0, dx = std::sin(a), dy = std::cos(a);
  constexpr double kHalfDisc = 0.265 * M_PI / 180.0;
  const double top = std::tan(elevationDeg * M_PI / 180.0 + kHalfDisc);
  const double bottom = std::tan(elevationDeg * M_PI / 180.0 - kHalfDisc);
  tbb::parallel_for(0, z.height(), [&](int r) {
    for (int c = 0; c < z.width(); ++c) {
      const double rise = steepestRise(z, c, r, dx, dy, reachM, top);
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
  tbb::parallel_for(0, z.height(), [&](int r) {
    for (int c = 0; c < z.width(); ++c) {
      double hidden = 0;
      for (int i = 0; i < directions; ++i) {
        const double a = 2 * M_PI * (i + 0.5) / directions;
        const double rise =
            std::max(0.0, steepestRise(z, c, r, std::sin(a), std::cos(a), reachM, 1e9));
        hidden += rise * rise / (1.0 + rise * rise); // sin² of the horizon angle
      }
      out(c, r) = std::uint8_t(std::lround(255.0 * (1.0 - hidden / directions)));
    }
  });
  return out;
}

} // namespace macchia::geo
