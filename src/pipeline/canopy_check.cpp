#include "pipeline/canopy_check.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <tbb/parallel_for.h>

namespace macchia {

namespace {
// Sets the cells of `strip` whose centres lie inside the convex `ring`
// (raster cells: cell (c, r) spans [c, c + 1) x [r, r + 1)). OpenCV's
// fillConvexPoly also sets every cell an edge touches — half a cell more all
// round, +17 % on a 3 m crown at 0.5 m —, which a cover share must not count.
void fillCentres(cv::Mat& strip, const std::vector<cv::Point2d>& ring) {
  double y0 = 1e300, y1 = -1e300;
  for (const auto& p : ring)
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const int r0 = std::max(0, int(std::ceil(y0 - 0.5))),
            r1 = std::min(strip.rows - 1, int(std::ceil(y1 - 0.5)) - 1);
  const std::size_t n = ring.size();
  for (int r = r0; r <= r1; ++r) {
    const double yc = r + 0.5;
    double xl = 1e300, xr = -1e300;
    for (std::size_t k = 0; k < n; ++k) {
      const cv::Point2d& a = ring[k];
      const cv::Point2d& b = ring[(k + 1) % n];
      if ((a.y <= yc) == (b.y <= yc)) continue; // the edge does not cross this row's centres
      const double x = a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x);
      xl = std::min(xl, x), xr = std::max(xr, x);
    }
    if (!(xr > xl)) continue;
    const int c0 = std::max(0, int(std::ceil(xl - 0.5))),
              c1 = std::min(strip.cols - 1, int(std::ceil(xr - 0.5)) - 1);
    if (c1 >= c0) std::fill_n(strip.ptr<std::uint8_t>(r) + c0, c1 - c0 + 1, std::uint8_t(1));
  }
}
} // namespace

double CanopyShare::fraction() const {
  return pixels > 0 && areaM2 > 0 ? coveredM2 / areaM2 : 0.0;
}

std::array<CanopyShare, classify::kCoverCount>
canopyByCover(const std::vector<scatter::Plant>& plants,
              const std::vector<scatter::SpeciesDef>& species,
              const std::vector<std::vector<std::array<float, 2>>>& outlines,
              const geo::Grid<std::uint8_t>& classMap, const std::vector<int>& pixelCover,
              const geo::Grid<std::uint8_t>& sea) {
  const geo::GridSpec& g = classMap.spec();
  // Raster cells per class pixel side: half metres.
  const int n = std::max(1, int(std::lround(2.0 * g.cellM)));
  const double px = g.cellM / n;
  // Each plant's crown polygon, scaled and turned; and the widest reach.
  double reach = 0;
  std::vector<double> extent(species.size(), 0.0); // an outline's farthest vertex
  for (std::size_t s = 0; s < species.size() && s < outlines.size(); ++s) {
    for (const auto& v : outlines[s])
      extent[s] = std::max(extent[s], double(std::hypot(v[0], v[1])));
    reach = std::max(reach, species[s].crownMax() * extent[s]);
  }
  const int rowsReach = int(std::ceil(reach / g.cellM)) + 1;
  // Plants by the class map row their centre is in (a counting sort).
  std::vector<std::uint32_t> first(std::size_t(g.height) + 1, 0), order;
  const auto rowOf = [&](const scatter::Plant& p) {
    return std::clamp(int(std::floor((g.yMaxM - p.y) / g.cellM)), 0, g.height - 1);
  };
  const auto canopy = [&](const scatter::Plant& p) {
    return p.species < species.size() && p.species < outlines.size() &&
           species[p.species].kind != scatter::SpeciesKind::Rock && !outlines[p.species].empty();
  };
  for (const auto& p : plants)
    if (canopy(p)) ++first[std::size_t(rowOf(p)) + 1];
  for (std::size_t r = 1; r < first.size(); ++r)
    first[r] += first[r - 1];
  order.resize(first.back());
  {
    std::vector<std::uint32_t> at(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < plants.size(); ++i)
      if (canopy(plants[i])) order[at[std::size_t(rowOf(plants[i]))]++] = std::uint32_t(i);
  }

  // The sea mask may be on another grid (the DEM's): looked up at the pixel's centre.
  const geo::GridSpec& sg = sea.spec();
  const auto wet = [&](int c, int r) {
    const int sc = int(std::floor(sg.colOf(g.centreX(c)) + 0.5)),
              sr = int(std::floor(sg.rowOf(g.centreY(r)) + 0.5));
    return sc < 0 || sr < 0 || sc >= sg.width || sr >= sg.height || sea(sc, sr) != 0;
  };
  // Per class map row: covered raster cells and land pixels, per cover.
  struct RowCount {
    std::array<std::size_t, classify::kCoverCount> pixels{}, cells{};
  };
  std::vector<RowCount> rows(std::size_t(g.height));
  tbb::parallel_for(0, g.height, [&](int r) {
    RowCount& out = rows[std::size_t(r)];
    bool any = false;
    for (int c = 0; c < g.width && !any; ++c)
      any = !wet(c, r) && classMap(c, r) < pixelCover.size() && pixelCover[classMap(c, r)] >= 0;
    if (!any) return;
    cv::Mat strip(n, g.width * n, CV_8U, cv::Scalar(0));
    const double yTop = g.yMaxM - r * g.cellM;
    std::vector<cv::Point2d> ring;
    for (int q = std::max(0, r - rowsReach); q <= std::min(g.height - 1, r + rowsReach); ++q)
      for (std::uint32_t k = first[std::size_t(q)]; k < first[std::size_t(q) + 1]; ++k) {
        const scatter::Plant& p = plants[order[k]];
        const auto& d = species[p.species];
        const double crown = scatter::crownRadiusM(d, p);
        if (!(crown > 0)) continue;
        const double e = crown * extent[p.species], centre = (yTop - p.y) / px;
        if (centre + e / px < 0 || centre - e / px > n) continue; // misses this strip
        const double ang = p.rotation * 2.0 * M_PI / 256.0, ca = std::cos(ang), sa = std::sin(ang);
        ring.clear();
        for (const auto& v : outlines[p.species]) {
          const double x = p.x + crown * (ca * v[0] - sa * v[1]);
          const double y = p.y + crown * (sa * v[0] + ca * v[1]);
          ring.emplace_back((x - g.xMinM) / px, (yTop - y) / px);
        }
        fillCentres(strip, ring);
      }
    for (int c = 0; c < g.width; ++c) {
      if (classMap(c, r) >= pixelCover.size() || wet(c, r)) continue;
      const int cover = pixelCover[classMap(c, r)];
      if (cover < 0) continue;
      ++out.pixels[std::size_t(cover)];
      out.cells[std::size_t(cover)] +=
          std::size_t(cv::countNonZero(strip(cv::Rect(c * n, 0, n, n))));
    }
  });
  std::array<CanopyShare, classify::kCoverCount> share{};
  for (const RowCount& rc : rows)
    for (int k = 0; k < classify::kCoverCount; ++k) {
      share[std::size_t(k)].pixels += rc.pixels[std::size_t(k)];
      share[std::size_t(k)].coveredM2 += double(rc.cells[std::size_t(k)]) * px * px;
    }
  for (auto& s : share)
    s.areaM2 = double(s.pixels) * g.cellM * g.cellM;
  return share;
}

} // namespace macchia
