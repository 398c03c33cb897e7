#include "classify/terrain_classes.hpp"

#include "classify/hsv_classes.hpp"

#include <cmath>

namespace macchia::classify {

geo::Grid<std::uint8_t> terrainClassMap(const geo::Grid<float>& heightM,
                                        const geo::Grid<float>& slopeDeg,
                                        const geo::Grid<float>& aspectDeg,
                                        const TerrainClassRules& r) {
  geo::Grid<std::uint8_t> out(heightM.spec(), kNoClass);
  const auto h = heightM.values(), s = slopeDeg.values(), a = aspectDeg.values();
  auto dst = out.values();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double z = h[i], slope = std::isfinite(s[i]) ? s[i] : 0.0;
    if (!std::isfinite(z) || z <= r.landAboveM) continue; // the coast's rules hold there
    // Facing within 45° of north (aspect is where the slope faces, downhill).
    const bool shaded = std::isfinite(a[i]) && (a[i] >= 315.0f || a[i] <= 45.0f);
    int k;
    if (slope >= r.cliffDeg)
      k = r.cliff;
    else if (z > r.bareAboveM)
      k = r.summit;
    else if (z > r.treelineM)
      k = r.high;
    else if (z >= r.woodlandAboveM &&
             (slope >= r.steepDeg || (shaded && slope >= r.shadedWoodlandDeg)))
      k = r.steep;
    else if (slope >= r.gentleDeg)
      k = r.gentle;
    else
      k = r.flat;
    if (k >= 0) dst[i] = std::uint8_t(k);
  }
  return out;
}

} // namespace macchia::classify
