#include "bundle/water_surfaces.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::bundle {

std::vector<WaterSurface> lakeSurfaces(const geo::Grid<std::uint16_t>& mask,
                                       const std::vector<double>& levelsM) {
  const geo::GridSpec& g = mask.spec();
  std::vector<WaterSurface> out(levelsM.size());
  for (std::size_t k = 0; k < levelsM.size(); ++k)
    out[k].levelM = levelsM[k];
  if (levelsM.empty()) return out;
  const int w = g.width, h = g.height;
  auto lakeAt = [&](int c, int r) -> int {
    if (c < 0 || r < 0 || c >= w || r >= h) return -1;
    const int v = mask(c, r);
    return v >= 2 && v < int(levelsM.size()) + 2 ? v - 2 : -1;
  };
  // Lake k covers its own cells and their neighbours (the first lake met wins
  // a cell between two).
  std::vector<int> row(std::size_t(w), -1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      int k = lakeAt(c, r);
      for (int dr = -1; dr <= 1 && k < 0; ++dr)
        for (int dc = -1; dc <= 1 && k < 0; ++dc)
          k = lakeAt(c + dc, r + dr);
      row[std::size_t(c)] = k;
    }
    for (int c = 0; c < w;) {
      const int k = row[std::size_t(c)];
      int e = c + 1;
      while (e < w && row[std::size_t(e)] == k)
        ++e;
      if (k >= 0) {
        const float x0 = float(g.xMinM + c * g.cellM), x1 = float(g.xMinM + e * g.cellM);
        const float y1 = float(g.yMaxM - r * g.cellM), y0 = float(g.yMaxM - (r + 1) * g.cellM);
        WaterSurface& s = out[std::size_t(k)];
        // Counter-clockwise from above.
        s.xy.insert(s.xy.end(), {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1});
      }
      c = e;
    }
  }
  for (WaterSurface& s : out) {
    if (s.xy.empty()) continue;
    s.xMin = s.xMax = s.xy[0], s.yMin = s.yMax = s.xy[1];
    for (std::size_t i = 0; i < s.xy.size(); i += 2) {
      s.xMin = std::min(s.xMin, s.xy[i]), s.xMax = std::max(s.xMax, s.xy[i]);
      s.yMin = std::min(s.yMin, s.xy[i + 1]), s.yMax = std::max(s.yMax, s.xy[i + 1]);
    }
  }
  return out;
}

} // namespace macchia::bundle
