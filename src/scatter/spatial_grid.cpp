#include "scatter/spatial_grid.hpp"

#include "scatter/huge_pages.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::scatter {

SpatialGrid::SpatialGrid(const geo::GridSpec& e, double maxRadiusM, std::size_t capacity)
    : x0_(e.xMinM)
    , y1_(e.yMaxM)
    , cell_(std::max(4.0 * maxRadiusM, 1e-3))
    , nx_(std::max(1, int(std::ceil(e.widthM() / cell_))))
    , ny_(std::max(1, int(std::ceil(e.heightM() / cell_))))
    , bx_((nx_ + 31) / 32)
    , nodes_(std::make_unique_for_overwrite<Node[]>(capacity)) { // written before read
  assignLarge(head_, std::size_t(bx_) * std::size_t((ny_ + 31) / 32) * 1024u, std::int32_t(-1));
  adviseHugePages(nodes_.get(), capacity * sizeof(Node));
}

void SpatialGrid::clear() {
  std::fill(head_.begin(), head_.end(), -1);
}

int SpatialGrid::cellOf(double x, double y, int& cx, int& cy) const {
  cx = std::clamp(int(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
  cy = std::clamp(int(std::floor((y1_ - y) / cell_)), 0, ny_ - 1);
  return int(slot(cx, cy));
}

void SpatialGrid::insert(const std::vector<Plant>& plants, std::int32_t i) {
  int cx, cy;
  const Plant& p = plants[std::size_t(i)];
  const int c = cellOf(p.x, p.y, cx, cy);
  nodes_[std::size_t(i)] = {p.x, p.y, p.radiusM, head_[std::size_t(c)]};
  head_[std::size_t(c)] = i;
}

bool SpatialGrid::collides(double x, double y, double r) const {
  int cx, cy;
  cellOf(x, y, cx, cy);
  // Float like the plants themselves: 1 mm at 10 km, far below any radius.
  const float fx = float(x), fy = float(y), fr = float(r);
  auto hit = [&](int xx, int yy) {
    for (std::int32_t i = head_[slot(xx, yy)]; i >= 0; i = nodes_[std::size_t(i)].next) {
      const Node& p = nodes_[std::size_t(i)];
      const float ddx = p.x - fx, ddy = p.y - fy, rr = p.r + fr;
      if (ddx * ddx + ddy * ddy < rr * rr) return true;
    }
    return false;
  };
  // Cells are twice the largest reach (r + r_max <= 2 r_max), so a disc
  // reaches at most the 2 x 2 block on its side of the cell: own cell first.
  if (hit(cx, cy)) return true;
  const double fx0 = (x - x0_) / cell_ - cx, fy0 = (y1_ - y) / cell_ - cy;
  const int nxc = cx + (fx0 >= 0.5 ? 1 : -1), nyc = cy + (fy0 >= 0.5 ? 1 : -1);
  const bool okX = nxc >= 0 && nxc < nx_, okY = nyc >= 0 && nyc < ny_;
  if (okX && hit(nxc, cy)) return true;
  if (okY && hit(cx, nyc)) return true;
  return okX && okY && hit(nxc, nyc);
}

} // namespace macchia::scatter
