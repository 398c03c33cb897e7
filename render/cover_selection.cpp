#include "render/cover_selection.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::render {

float grassFade(double d, const CoverSettings& s) {
  const double t = (s.grassDistanceM - d) / std::max(1e-6, s.grassFadeM);
  return float(std::clamp(t, 0.0, 1.0));
}

LodChoice chooseLod(double d, double h, int levels, const CoverSettings& s) {
  LodChoice c;
  const double far = std::min(s.maxDistanceM, s.billboardPerHeight * std::max(h, 0.5));
  if (d > far) return c;
  for (int k = 0; k < levels; ++k) {
    const double limit =
        k < levels - 1 ? s.lodDistance[std::size_t(std::min(k, 2))] * std::max(h, 0.5) : far;
    if (k == levels - 1 || d < limit) {
      c.lodA = k;
      c.fadeA = 1.0f;
      const double band = s.crossFade * limit;
      if (k < levels - 1 && d > limit - band) { // fading over to the next LOD
        const float t = float((d - (limit - band)) / band);
        c.fadeA = 1.0f - t;
        c.lodB = k + 1;
        c.fadeB = t;
      }
      if (k == levels - 1 && d > far * (1 - s.crossFade)) // the billboard fades out at the far end
        c.fadeA = float((far - d) / (s.crossFade * far));
      return c;
    }
  }
  return c;
}

bool boxInFrustum(const glm::dmat4& vp, const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dmat4 m = glm::transpose(vp);
  const glm::dvec4 planes[5] = {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] - m[2]};
  for (const auto& p : planes) {
    const glm::dvec3 v(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
    if (p.x * v.x + p.y * v.y + p.z * v.z + p.w < 0) return false;
  }
  return true;
}

std::vector<int> visibleGrassRegions(const scatter::RegionGrid& rg, const glm::dvec3& cam,
                                     const glm::dmat4& vp, double zMin, double zMax,
                                     const CoverSettings& s) {
  std::vector<int> out;
  // Only regions near the camera can qualify: scan the window around it.
  const int c0 = std::max(0, int(std::floor((cam.x - s.grassDistanceM - rg.xMinM) / rg.regionM)));
  const int c1 =
      std::min(rg.cols - 1, int(std::floor((cam.x + s.grassDistanceM - rg.xMinM) / rg.regionM)));
  const int r0 = std::max(0, int(std::floor((rg.yMaxM - cam.y - s.grassDistanceM) / rg.regionM)));
  const int r1 =
      std::min(rg.rows - 1, int(std::floor((rg.yMaxM - cam.y + s.grassDistanceM) / rg.regionM)));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const glm::dvec3 lo(rg.x0(c), rg.y1(r) - rg.regionM, zMin),
          hi(rg.x0(c) + rg.regionM, rg.y1(r), zMax);
      const glm::dvec3 q = glm::clamp(cam, lo, hi);
      if (glm::length(q - cam) > s.grassDistanceM) continue; // one distance test per region
      if (!boxInFrustum(vp, lo, hi)) continue;               // and one frustum test
      out.push_back(r * rg.cols + c);
    }
  return out;
}

} // namespace macchia::render
