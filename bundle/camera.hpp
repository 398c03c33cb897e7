#pragma once
#include "bundle/bundle.hpp"

#include <glm/glm.hpp>
#include <optional>

namespace macchia::bundle {

// Where a camera stands and looks, in the scene's local frame.
struct CameraPose {
  glm::dvec3 position{0.0}; // local metres, z above sea level
  double headingDeg = 0;    // clockwise from true north
  double pitchDeg = 0;      // negative looks down
  double fovDeg = 60;       // horizontal field of view
};

// A camera as users give it: lat/lon, and a height above sea level or ground.
struct CameraRequest {
  std::optional<double> lat, lon;   // default: the scene centre
  std::optional<double> altM, aglM; // one of them; default 2 m above ground
  double headingDeg = 0, pitchDeg = -10, fovDeg = 60;
};

// Checks the request (pitch within ±90°, field of view in (0, 180), the
// position inside the scene) and resolves it; throws InputError naming the option.
CameraPose resolveCamera(const SceneBundle& scene, const CameraRequest& request);

// The camera's forward and up vectors in local metres.
glm::dvec3 forwardOf(const SceneBundle& scene, const CameraPose& pose);
glm::dmat4 viewMatrix(const SceneBundle& scene, const CameraPose& pose);
// Reversed-Z infinite perspective for GL's [0, 1] clip depth: 1 at the near plane.
glm::dmat4 projectionMatrix(const CameraPose& pose, double aspect, double nearM);
double verticalFovRad(const CameraPose& pose, double aspect);

} // namespace macchia::bundle
