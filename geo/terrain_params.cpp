#include "geo/terrain_params.hpp"

#include <cmath>
#include <limits>
#include <tbb/parallel_for.h>
#include <vector>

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

void aspectToTrueNorth(Grid<float>& aspectDeg, const LocalFrame& frame) {
  const GridSpec& s = aspectDeg.spec();
  constexpr int kStep = 32;
  const int lw = (s.width - 1) / kStep + 2, lh = (s.height - 1) / kStep + 2;
  std::vector<double> lattice(std::size_t(lw) * lh);
  for (int j = 0; j < lh; ++j)
    for (int i = 0; i < lw; ++i)
      lattice[std::size_t(j) * lw + i] = frame.gridNorthToTrueDeg(
          s.centreX(0) + i * kStep * s.cellM, s.centreY(0) - j * kStep * s.cellM);
  tbb::parallel_for(0, s.height, [&](int r) {
    const int j = r / kStep;
    const double v = double(r % kStep) / kStep;
    for (int c = 0; c < s.width; ++c) {
      float& a = aspectDeg(c, r);
      if (std::isnan(a)) continue;
      const int i = c / kStep;
      const double u = double(c % kStep) / kStep;
      const double* l0 = &lattice[std::size_t(j) * lw + i];
      const double* l1 = l0 + lw;
      const double g = (1 - v) * ((1 - u) * l0[0] + u * l0[1]) + v * ((1 - u) * l1[0] + u * l1[1]);
      double t = std::fmod(double(a) + g, 360.0);
      if (t < 0) t += 360.0;
      const float f = float(t); // may round up to 360 just below it
      a = f >= 360.0f ? 0.0f : f;
    }
  });
}

} // namespace macchia::geo
