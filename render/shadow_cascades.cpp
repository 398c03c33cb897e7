#include "render/shadow_cascades.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace macchia::render {

std::array<ShadowCascade, 2> shadowCascades(const bundle::SceneBundle& scene,
                                            const bundle::CameraPose& camera, double aspect,
                                            const glm::dvec3& towardsSun, int mapSize,
                                            double casterReachM) {
  const glm::dmat4 toWorld = glm::inverse(bundle::viewMatrix(scene, camera));
  const glm::dvec3 forward = glm::normalize(glm::dvec3(toWorld * glm::dvec4(0, 0, -1, 0)));
  const double tanY = std::tan(0.5 * bundle::verticalFovRad(camera, aspect));
  const double tanX = tanY * aspect;
  // The sun's frame: a rotation only, the same for every cascade.
  const glm::dvec3 up = std::abs(towardsSun.z) > 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  const glm::dmat4 sunRotation = glm::lookAtRH(towardsSun, glm::dvec3(0.0), up);
  const double ends[3] = {0.0, kShadowNearEndM, kShadowFarEndM};
  std::array<ShadowCascade, 2> out;
  for (int i = 0; i < 2; ++i) {
    const double n = ends[i], f = ends[i + 1];
    // A sphere around the slice: centred half-way along the view axis, out to
    // its far corners. Its radius depends on the field of view alone.
    const double mid = 0.5 * (n + f);
    const double r =
        std::sqrt(std::pow(0.5 * (f - n), 2) + std::pow(f * tanX, 2) + std::pow(f * tanY, 2));
    const double texel = 2.0 * r / mapSize;
    // The centre moved in whole texels across the sun's view.
    glm::dvec3 c = glm::dvec3(sunRotation * glm::dvec4(camera.position + forward * mid, 1.0));
    c.x = std::floor(c.x / texel) * texel;
    c.y = std::floor(c.y / texel) * texel;
    const glm::dvec3 centre = glm::dvec3(glm::inverse(sunRotation) * glm::dvec4(c, 1.0));
    const double back = r + casterReachM;
    const glm::dmat4 view = glm::lookAtRH(centre + towardsSun * back, centre, up);
    const glm::dmat4 proj = glm::orthoRH_ZO(-r, r, -r, r, 0.0, back + r);
    out[std::size_t(i)] = {proj * view, centre, r, f, texel};
  }
  return out;
}

} // namespace macchia::render
