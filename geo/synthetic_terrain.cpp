#include "geo/synthetic_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/parallel_for.h>

namespace macchia::geo {

Grid<float> makeSyntheticTerrain(const GridSpec& s, const SyntheticTerrainParams& p) {
  Grid<float> g(s);
  const double cx = 0.5 * (s.xMinM + s.xMaxM()), cy = 0.5 * (s.yMinM() + s.yMaxM);
  const double hx = 0.5 * s.widthM(), hy = 0.5 * s.heightM();
  tbb::parallel_for(0, s.height, [&](int r) {
    for (int c = 0; c < s.width; ++c) {
      const double x = s.centreX(c), y = s.centreY(r);
      // fBm is roughly Gaussian around 0: map +-0.6 to the full height range.
      double t = std::clamp(0.5 + fbm(p.seed, x, y, p.fbm) / 1.2, 0.0, 1.0);
      if (p.islandFalloff > 0) {
        const double d = std::hypot((x - cx) / hx, (y - cy) / hy); // 1 at the edge midpoints
        const double e = std::clamp((1.0 - d) / p.islandFalloff, 0.0, 1.0);
        t *= e * e * (3.0 - 2.0 * e);
      }
      g(c, r) = float(p.minM + t * (p.maxM - p.minM));
    }
  });
  return g;
}

} // namespace macchia::geo
