// The plants' cast shadows: they only take light away, they fall on the side
// away from the sun, and their cascades move in whole texels (no swimming).
#include "bundle/camera.hpp"
#include "render/renderer.hpp"
#include "render/shadow_cascades.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

using namespace macchia;

namespace {
const bundle::SceneBundle& sample() {
  static const bundle::SceneBundle b = bundle::openBundle(test::sampleBundle());
  return b;
}
} // namespace

// Looking straight down on scattered shrubs (grassland in the south-west, a
// tenth of it under crowns: in the maquis's thicket a shadow falls on a
// neighbour's crown either way) with the sun low in the west: with the
// plants' shadows the frame is darker, never lighter, and what darkens lies
// east of the plants.
TEST(PlantShadows, takeLightAwayOnTheSideAwayFromTheSun) {
  bundle::CameraRequest q;
  q.lat = 32.7853, q.lon = 34.9701, q.aglM = 60, q.headingDeg = 0, q.pitchDeg = -89.9;
  q.fovDeg = 60;
  const bundle::CameraPose pose = bundle::resolveCamera(sample(), q);
  render::Lighting light = render::sceneLighting(sample());
  light.sunAzimuthDeg = 270, light.sunElevationDeg = 20;
  light.aerialPerspective = false;
  light.buildingShadows = false; // a house west of the frame would shade a corner
  const int w = 320, h = 320;
  light.plantShadows = false;
  const auto off = render::renderOffscreen(sample(), pose, w, h, light);
  light.plantShadows = true;
  const auto on = render::renderOffscreen(sample(), pose, w, h, light);
  EXPECT_EQ(off.stats.shadowCasters, 0u);
  EXPECT_GT(on.stats.shadowCasters, 20u);
  std::size_t darker = 0, lighter = 0;
  std::vector<std::uint8_t> dark(std::size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sum = 0;
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = (std::size_t(y) * w + x) * 3 + k;
        sum += int(off.rgb[i]) - int(on.rgb[i]);
      }
      if (sum > 24) ++darker, dark[std::size_t(y) * w + x] = 1;
      if (sum < -6) ++lighter;
    }
  const double share = double(darker) / (w * h);
  EXPECT_GT(share, 0.02);
  EXPECT_LT(share, 0.6);
  EXPECT_LT(lighter, std::size_t(w * h / 500)) << "shadows brightened pixels";
  // The plants (green against the ground, in the frame without shadows):
  // darkened pixels lie east of them (the camera heads north: east is right)
  // far more often than west.
  auto isPlant = [&](int x, int y) {
    const std::size_t i = (std::size_t(y) * w + x) * 3;
    const int r = off.rgb[i], g = off.rgb[i + 1], b = off.rgb[i + 2];
    return g > r + 15 && g > b + 15;
  };
  std::size_t east = 0, west = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!isPlant(x, y)) continue;
      for (int d = 4; d <= 30; d += 2) {
        if (x + d < w && dark[std::size_t(y) * w + x + d]) ++east;
        if (x - d >= 0 && dark[std::size_t(y) * w + x - d]) ++west;
      }
    }
  EXPECT_GT(east, 2 * west) << east << " east, " << west << " west";
}

// The cascades' spheres keep their size as the camera moves and turns, and
// their centres sit on whole texels of the sun's view: the shadow map moves
// in whole texels, so shadow edges stay put.
TEST(PlantShadows, cascadesMoveInWholeTexels) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(-0.6, 0.3, 0.5));
  bundle::CameraPose a;
  a.position = {100, 200, 50}, a.headingDeg = 30, a.pitchDeg = -5, a.fovDeg = 70;
  bundle::CameraPose b = a;
  b.position += glm::dvec3(0.37, -1.91, 0.2), b.headingDeg = 75;
  const auto ca = render::shadowCascades(sample(), a, 16.0 / 9, sun, 2048);
  const auto cb = render::shadowCascades(sample(), b, 16.0 / 9, sun, 2048);
  const glm::dmat4 rot = glm::lookAtRH(sun, glm::dvec3(0.0), glm::dvec3(0, 0, 1));
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(ca[i].radiusM, cb[i].radiusM) << i;
    EXPECT_NEAR(ca[i].texelM, 2 * ca[i].radiusM / 2048, 1e-12);
    for (const auto* c : {&ca[i], &cb[i]}) {
      const glm::dvec3 s(rot * glm::dvec4(c->centre, 1.0));
      EXPECT_NEAR(s.x / c->texelM, std::round(s.x / c->texelM), 1e-6) << i;
      EXPECT_NEAR(s.y / c->texelM, std::round(s.y / c->texelM), 1e-6) << i;
    }
    // A point at the centre maps to the middle of the map, depth inside 0..1.
    const glm::dvec4 p = ca[i].viewProj * glm::dvec4(ca[i].centre, 1.0);
    EXPECT_NEAR(p.x, 0.0, 1e-9);
    EXPECT_NEAR(p.y, 0.0, 1e-9);
    EXPECT_GT(p.z, 0.0);
    EXPECT_LT(p.z, 1.0);
  }
  EXPECT_LT(ca[0].farM, ca[1].farM);
  EXPECT_LT(ca[0].radiusM, ca[1].radiusM);
}

// The town casts too: looking straight down on a house standing alone (the
// sample's, on the Carmel's slope above Haifa, 120 m from the next), its
// shadow darkens the ground on the side away from the sun: east of it with
// the sun in the west, west of it with the sun in the east.
TEST(BuildingShadows, fallOnTheSideAwayFromTheSun) {
  bundle::CameraRequest q;
  q.lat = 32.8062272, q.lon = 34.9892637, q.aglM = 150, q.headingDeg = 0, q.pitchDeg = -89.9;
  q.fovDeg = 30;
  const bundle::CameraPose pose = bundle::resolveCamera(sample(), q);
  const int w = 320, h = 320;
  // The mean column of the pixels the buildings' shadows darken, sun at `azimuth`.
  auto shadowColumn = [&](double azimuth) {
    render::Lighting light = render::sceneLighting(sample());
    light.sunAzimuthDeg = azimuth, light.sunElevationDeg = 40;
    light.aerialPerspective = false;
    light.plantShadows = false; // the buildings' alone
    light.buildingShadows = false;
    const auto off = render::renderOffscreen(sample(), pose, w, h, light);
    light.buildingShadows = true;
    const auto on = render::renderOffscreen(sample(), pose, w, h, light);
    EXPECT_EQ(off.stats.buildingShadowCasters, 0u);
    EXPECT_EQ(on.stats.shadowCasters, 0u);
    EXPECT_GT(on.stats.buildingShadowCasters, 0u);
    EXPECT_GT(on.stats.buildingsNear, 0u);
    double sumX = 0;
    std::size_t darker = 0, lighter = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = (std::size_t(y) * w + x) * 3;
        const int d = int(off.rgb[i]) + off.rgb[i + 1] + off.rgb[i + 2] - on.rgb[i] -
                      on.rgb[i + 1] - on.rgb[i + 2];
        if (d > 30) sumX += x, ++darker;
        if (d < -6) ++lighter;
      }
    EXPECT_GT(double(darker) / (w * h), 0.005) << azimuth;
    EXPECT_LT(lighter, std::size_t(w * h / 500)) << "shadows brightened pixels";
    return darker ? sumX / double(darker) : 0.0;
  };
  const double west = shadowColumn(270), east = shadowColumn(90);
  // The camera heads north (east is right) over the house: its ~15 m shadow
  // lies tens of pixels either side of the centre (about 4 px a metre here).
  EXPECT_GT(west, 0.5 * w + 15) << west;
  EXPECT_LT(east, 0.5 * w - 15) << east;
}
