#pragma once
// Cascaded shadow maps for the plants' cast shadows: the view frustum cut in
// two slices, each enclosed by a sphere whose size depends only on the
// camera's field of view, seen from the sun by an orthographic projection
// moved in whole texels. So the shadows neither swim nor shimmer as the
// camera moves or turns (the terrain's own shadows are the DEM's horizon map).
#include "bundle/camera.hpp"

#include <array>
#include <glm/glm.hpp>

namespace macchia::render {

struct ShadowCascade {
  glm::dmat4 viewProj{1.0}; // world -> clip (x, y in -1..1, depth 0..1 towards the sun's far side)
  glm::dvec3 centre{0.0};   // of the enclosing sphere
  double radiusM = 0;
  double farM = 0;   // where the cascade ends, metres from the camera
  double texelM = 0; // one texel's side on the ground plane of the map
};

constexpr double kShadowNearEndM = 40, kShadowFarEndM = 320;

// `towardsSun`: unit vector. `mapSize`: texels a side. Casters up to
// `casterReachM` outside a sphere towards the sun still land in its depth range.
std::array<ShadowCascade, 2> shadowCascades(const bundle::SceneBundle& scene,
                                            const bundle::CameraPose& camera, double aspect,
                                            const glm::dvec3& towardsSun, int mapSize,
                                            double casterReachM = 150);

} // namespace macchia::render
