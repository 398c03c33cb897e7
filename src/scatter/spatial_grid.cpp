#include "scatter/spatial_grid.hpp"

#include "scatter/huge_pages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace macchia::scatter {

SpatialGrid::SpatialGrid(const geo::GridSpec& e, double maxRadiusM, std::size_t capacity)
    : x0_(e.xMinM)
    , y1_(e.yMaxM)
    , cell_(std::max(4.0 * maxRadiusM, 1e-3))
    , nx_(std::max(1, int(std::ceil(e.widthM() / cell_))))
    , ny_(std::max(1, int(std::ceil(e.heightM() / cell_)))) {
  bx_ = (nx_ + 31) / 32;
  const std::size_t cells = std::size_t(bx_) * std::size_t((ny_ + 31) / 32) * 1024u;
  assignLarge(head_, cells, std::int32_t(-1));
  // Every chunk but a cell's newest is full: at most capacity / 4 full chunks
  // and one partial chunk per occupied cell. Pages are touched as chunks are
  // used, so the bound costs address space, not memory.
  chunkCapacity_ = capacity / kPerChunk + std::min(capacity, cells) + 1;
  if (chunkCapacity_ > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("SpatialGrid: too many discs for one grid");
  chunks_ = std::make_unique_for_overwrite<Chunk[]>(chunkCapacity_); // written before read
  adviseHugePages(chunks_.get(), chunkCapacity_ * sizeof(Chunk));
}

void SpatialGrid::clear() {
  std::fill(head_.begin(), head_.end(), -1);
  used_ = 0;
}

int SpatialGrid::cellOf(double x, double y, int& cx, int& cy) const {
  cx = std::clamp(int(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
  cy = std::clamp(int(std::floor((y1_ - y) / cell_)), 0, ny_ - 1);
  return int(slot(cx, cy));
}

void SpatialGrid::insert(float x, float y, float r) {
  int cx, cy;
  std::int32_t& head = head_[std::size_t(cellOf(x, y, cx, cy))];
  if (head < 0 || chunks_[std::size_t(head)].count == kPerChunk) {
    const std::int32_t c = used_.fetch_add(1, std::memory_order_relaxed);
    if (std::size_t(c) >= chunkCapacity_)
      throw std::length_error("SpatialGrid: more discs than its capacity");
    chunks_[std::size_t(c)].count = 0;
    chunks_[std::size_t(c)].next = head;
    head = c;
  }
  Chunk& k = chunks_[std::size_t(head)];
  k.x[k.count] = x;
  k.y[k.count] = y;
  k.r[k.count] = r;
  ++k.count;
}

bool SpatialGrid::collides(double x, double y, double r) const {
  int cx, cy;
  cellOf(x, y, cx, cy);
  // Float like the plants themselves: 1 mm at 10 km, far below any radius.
  const float fx = float(x), fy = float(y), fr = float(r);
  auto hit = [&](int xx, int yy) {
    for (std::int32_t c = head_[slot(xx, yy)]; c >= 0; c = chunks_[std::size_t(c)].next) {
      const Chunk& k = chunks_[std::size_t(c)];
      for (int i = 0; i < k.count; ++i) {
        const float ddx = k.x[i] - fx, ddy = k.y[i] - fy, rr = k.r[i] + fr;
        if (ddx * ddx + ddy * ddy < rr * rr) return true;
      }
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
