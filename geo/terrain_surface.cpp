#include "geo/terrain_surface.hpp"

#include <cmath>

namespace macchia::geo {

std::array<double, 3> TerrainSurface::normal(double x, double y, double stepM) const {
  const double dx = (terrainM(x + stepM, y) - terrainM(x - stepM, y)) / (2 * stepM);
  const double dy = (terrainM(x, y + stepM) - terrainM(x, y - stepM)) / (2 * stepM);
  const double n = std::sqrt(dx * dx + dy * dy + 1.0);
  return {-dx / n, -dy / n, 1.0 / n};
}

MeshSurface::MeshSurface(const Grid<float>& elevationM, double seaLevelM,
                         const Grid<float>* shoreDistanceM)
    : TerrainSurface(seaLevelM, shoreDistanceM)
    , dem_(elevationM) {}

void MeshSurface::addTriangles(const float* xyz, std::size_t stride, std::size_t vertexCount,
                               const std::uint32_t* indices, std::size_t indexCount) {
  for (std::size_t i = 0; i + 2 < indexCount; i += 3) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = indices[i + std::size_t(k)];
      if (v >= vertexCount) return; // a broken index list: stop (the DEM covers the rest)
      for (int c = 0; c < 3; ++c)
        t.p[std::size_t(3 * k + c)] = xyz[std::size_t(v) * stride + std::size_t(c)];
    }
    tris_.push_back(t);
  }
}

void MeshSurface::finish() {
  const GridSpec& g = dem_.spec();
  // About four triangles a bucket on a mesh as dense as the DEM.
  const double cell = g.cellM * 2.0;
  buckets_ = {std::max(1, int(std::ceil(g.widthM() / cell))),
              std::max(1, int(std::ceil(g.heightM() / cell))), g.xMinM, g.yMaxM, cell};
  const std::size_t n = std::size_t(buckets_.width) * std::size_t(buckets_.height);
  auto range = [&](const Tri& t, int& c0, int& c1, int& r0, int& r1) {
    const float x0 = std::min({t.p[0], t.p[3], t.p[6]}), x1 = std::max({t.p[0], t.p[3], t.p[6]});
    const float y0 = std::min({t.p[1], t.p[4], t.p[7]}), y1 = std::max({t.p[1], t.p[4], t.p[7]});
    c0 = std::clamp(int(std::floor((x0 - buckets_.xMinM) / cell)), 0, buckets_.width - 1);
    c1 = std::clamp(int(std::floor((x1 - buckets_.xMinM) / cell)), 0, buckets_.width - 1);
    r0 = std::clamp(int(std::floor((buckets_.yMaxM - y1) / cell)), 0, buckets_.height - 1);
    r1 = std::clamp(int(std::floor((buckets_.yMaxM - y0) / cell)), 0, buckets_.height - 1);
  };
  offsets_.assign(n + 1, 0);
  for (const Tri& t : tris_) {
    int c0, c1, r0, r1;
    range(t, c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        ++offsets_[std::size_t(r) * std::size_t(buckets_.width) + std::size_t(c) + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
    offsets_[i + 1] += offsets_[i];
  items_.assign(offsets_[n], 0);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t k = 0; k < tris_.size(); ++k) {
    int c0, c1, r0, r1;
    range(tris_[k], c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        items_[fill[std::size_t(r) * std::size_t(buckets_.width) + std::size_t(c)]++] =
            std::uint32_t(k);
  }
}

double MeshSurface::terrainM(double x, double y) const {
  if (!offsets_.empty()) {
    const int c = int(std::floor((x - buckets_.xMinM) / buckets_.cellM));
    const int r = int(std::floor((buckets_.yMaxM - y) / buckets_.cellM));
    if (c >= 0 && r >= 0 && c < buckets_.width && r < buckets_.height) {
      const std::size_t b = std::size_t(r) * std::size_t(buckets_.width) + std::size_t(c);
      for (std::uint32_t i = offsets_[b]; i < offsets_[b + 1]; ++i) {
        const auto& p = tris_[items_[i]].p;
        // Barycentric coordinates in double: shared edges give the same height
        // from either side.
        const double ax = p[0], ay = p[1], bx = p[3], by = p[4], cx = p[6], cy = p[7];
        const double d = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy);
        if (d == 0) continue;
        const double l0 = ((by - cy) * (x - cx) + (cx - bx) * (y - cy)) / d;
        const double l1 = ((cy - ay) * (x - cx) + (ax - cx) * (y - cy)) / d;
        const double l2 = 1.0 - l0 - l1;
        constexpr double eps = -1e-9;
        if (l0 >= eps && l1 >= eps && l2 >= eps) return l0 * p[2] + l1 * p[5] + l2 * p[8];
      }
    }
  }
  return sampleBilinear(dem_, x, y);
}

} // namespace macchia::geo
