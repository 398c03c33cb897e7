#include "geo/terrain_params.hpp"

#include <cmath>
#include <limits>
#include <tbb/parallel_for.h>

namespace macchia::geo {

TerrainParams computeTerrainParams(const Grid<float>& z) {
  const GridSpec& s = z.spec();
  TerrainParams out{Grid<float>(s), Grid<float>(s)};
  const double toDeg = 180.0 / M_PI;
  tbb::parallel_for(0, s.height, [&](int r) {
    const int rn = std::max(r - 1, 0), rs = std::min(r + 1, s.height - 1);
    const double dyM = (rs - rn) * s.cellM;
    for (int c = 0; c < s.width; ++c) {
      const int cw = std::max(c - 1, 0), ce = std::min(c + 1, s.width - 1);
      const double dxM = (ce - cw) * s.cellM;
      double dzdx = 0.0, dzdy = 0.0;
      if (dxM > 0)
        dzdx =
            ((z(ce, rn) + 2.0 * z(ce, r) + z(ce, rs)) - (z(cw, rn) + 2.0 * z(cw, r) + z(cw, rs))) /
            (4.0 * dxM);
      if (dyM > 0) // rows run south, so north minus south is +y
        dzdy =
            ((z(cw, rn) + 2.0 * z(c, rn) + z(ce, rn)) - (z(cw, rs) + 2.0 * z(c, rs) + z(ce, rs))) /
            (4.0 * dyM);
      out.slopeDeg(c, r) = float(std::atan(std::hypot(dzdx, dzdy)) * toDeg);
      if (dzdx == 0.0 && dzdy == 0.0) {
        out.aspectDeg(c, r) = std::numeric_limits<float>::quiet_NaN();
      } else {
        double a = std::atan2(-dzdx, -dzdy) * toDeg;
        if (a < 0) a += 360.0;
        out.aspectDeg(c, r) = float(a);
      }
    }
  });
  return out;
}

} // namespace macchia::geo
