#include "scatter/plants.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace macchia::scatter {

double fullCrownRadiusM(const SpeciesDef& s, const Plant& p) {
  const double lo = s.crownMin(), hi = s.crownMax();
  if (!(hi > lo)) return lo;
  const double span = s.heightMaxM - s.heightMinM;
  const double tall = span > 0 ? std::clamp((p.heightM - s.heightMinM) / span, 0.0, 1.0) : 0.5;
  std::uint32_t bx, by;
  std::memcpy(&bx, &p.x, 4);
  std::memcpy(&by, &p.y, 4);
  std::uint64_t h = (std::uint64_t(bx) << 32 | by) * 0x9E3779B97F4A7C15ull;
  h ^= h >> 29;
  const double own = double(h >> 40) / double(1ull << 24);
  return lo + (hi - lo) * (0.5 * tall + 0.5 * own);
}

RegionGrid RegionGrid::over(const geo::GridSpec& g, double regionM) {
  RegionGrid r;
  r.xMinM = g.xMinM;
  r.yMaxM = g.yMaxM;
  r.widthM = g.widthM();
  r.heightM = g.heightM();
  r.regionM = regionM;
  r.cols = std::max(1, int(std::ceil(g.widthM() / regionM - 1e-9)));
  r.rows = std::max(1, int(std::ceil(g.heightM() / regionM - 1e-9)));
  r.islandCols = r.cols;
  r.islandRows = r.rows;
  return r;
}

RegionGrid RegionGrid::window(int c0, int r0, int nc, int nr) const {
  RegionGrid w = *this;
  w.col0 = std::clamp(col0 + c0, col0, col0 + cols);
  w.row0 = std::clamp(row0 + r0, row0, row0 + rows);
  w.cols = std::max(0, std::min(col0 + c0 + nc, col0 + cols) - w.col0);
  w.rows = std::max(0, std::min(row0 + r0 + nr, row0 + rows) - w.row0);
  return w;
}

int RegionGrid::indexOf(double x, double y) const {
  const int c = std::clamp(int(std::floor((x - xMinM) / regionM)) - col0, 0, cols - 1);
  const int r = std::clamp(int(std::floor((yMaxM - y) / regionM)) - row0, 0, rows - 1);
  return r * cols + c;
}

int RegionGrid::windowIndexOf(double x, double y) const {
  if (count() <= 0) return -1;
  const int nc = islandCols ? islandCols : col0 + cols, nr = islandRows ? islandRows : row0 + rows;
  const int c = std::clamp(int(std::floor((x - xMinM) / regionM)), 0, nc - 1) - col0;
  const int r = std::clamp(int(std::floor((yMaxM - y) / regionM)), 0, nr - 1) - row0;
  if (c < 0 || c >= cols || r < 0 || r >= rows) return -1;
  return r * cols + c;
}

std::size_t GrassField::total() const {
  std::size_t n = 0;
  for (const auto& r : perRegion)
    n += r.size();
  return n;
}

std::array<double, 2> GrassField::position(int region, const GrassInstance& g) const {
  const int col = region % regions.cols, row = region / regions.cols;
  const double step = regions.regionM / GrassInstance::kSteps;
  return {regions.x0(col) + (g.u() + 0.5) * step, regions.y1(row) - (g.v() + 0.5) * step};
}

} // namespace macchia::scatter
