#pragma once
// What cover to draw for a camera: GL-free, so the rules are testable headless.
#include "scatter/plants.hpp"

#include <array>
#include <glm/glm.hpp>
#include <vector>

namespace macchia::render {

struct CoverSettings {
  double grassDistanceM = 110; // D: no grass beyond
  double grassFadeM = 35;      // the band before D over which billboards fade out (dithered)
  // High cover: LOD k is drawn out to lodDistance[k] x the plant's height; the
  // last is the billboard; nothing beyond maxDistanceM.
  std::array<double, 3> lodDistance{{12.0, 40.0, 80.0}};
  double maxDistanceM = 3000;
  // ... and nothing beyond this x its height: a 2 m shrub ends at 500 m (4 px
  // at 1280 px over 60 degrees), a 12 m pine at 3 km. Past it the terrain's
  // colour map, the image's own, shows the canopy: a thicket's hundreds of
  // thousands of distant shrubs are not drawn one by one.
  double billboardPerHeight = 250;
  double crossFade = 0.15; // the cross-fade band, a share of each LOD distance
  // Wind: the plants sway with this clock (seconds; offscreen renders hold it
  // at 0, a still moment, so the same frame renders the same) and strength
  // (0: still; 1: a Mediterranean breeze).
  double windTimeS = 0;
  double windStrength = 1;
};

// Grass visibility at a distance: 1 nearer than D - band, 0 from D on, falling in between.
float grassFade(double distanceM, const CoverSettings& s);

// The LOD(s) of a plant at a distance: within a cross-fade band two LODs are
// drawn, one fading out (fadeA falling) and the next fading in (fadeB rising),
// with fadeA + fadeB = 1. lod = levels (mesh LODs + the billboard); -1: not drawn.
struct LodChoice {
  int lodA = -1, lodB = -1;
  float fadeA = 0, fadeB = 0;
};
LodChoice chooseLod(double distanceM, double heightM, int levels, const CoverSettings& s);

// Regions whose grass may show: within D of the camera (by the region's
// bounding box) and inside the view frustum (planes from a view-projection).
std::vector<int> visibleGrassRegions(const scatter::RegionGrid& regions, const glm::dvec3& camera,
                                     const glm::dmat4& viewProj, double groundMinM,
                                     double groundMaxM, const CoverSettings& s);

// Frustum test of an axis-aligned box (left, right, bottom, top, near planes of [0, 1] depth).
bool boxInFrustum(const glm::dmat4& viewProj, const glm::dvec3& lo, const glm::dvec3& hi);

} // namespace macchia::render
