#include "app/viewer/camera_controller.hpp"

#include "bundle/camera_clearance.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::app {

using namespace bundle;

CameraController::CameraController(const SceneBundle& scene, CameraPose start)
    : scene_(&scene)
    , pose_(start) {}

double CameraController::groundAt(double x, double y) const {
  return scene_->surface().groundM(x, y);
}

bool CameraController::inSea(double x, double y) const {
  return scene_->surface().inSea(x, y);
}

void CameraController::setWalking(bool w) {
  walk_ = w;
  if (walk_) pose_.position.z = groundAt(pose_.position.x, pose_.position.y) + eyeHeightM;
}

void CameraController::update(const InputState& in, double dt) {
  pose_.headingDeg = std::fmod(pose_.headingDeg + in.turnDeg + 360.0, 360.0);
  pose_.pitchDeg = std::clamp(pose_.pitchDeg + in.lookDeg, -89.0, 89.0);
  if (in.toggleWalk) setWalking(!walk_);
  const double speed = (walk_ ? walkSpeed : flySpeed) * (in.fast ? 5.0 : 1.0);
  const glm::dvec3 f = forwardOf(*scene_, pose_);
  glm::dvec2 ahead = glm::normalize(glm::dvec2(f.x, f.y));
  const glm::dvec2 side(ahead.y, -ahead.x); // to the right
  glm::dvec3 move(0.0);
  if (walk_) {
    glm::dvec2 m(0.0);
    if (in.forward) m += ahead;
    if (in.back) m -= ahead;
    if (in.right) m += side;
    if (in.left) m -= side;
    if (glm::length(m) > 0) m = glm::normalize(m) * speed * dt;
    move = {m.x, m.y, 0};
  } else {
    if (in.forward) move += f;
    if (in.back) move -= f;
    if (in.right) move += glm::dvec3(side, 0);
    if (in.left) move -= glm::dvec3(side, 0);
    if (in.up) move.z += 1;
    if (in.down) move.z -= 1;
    if (glm::length(move) > 0) move = glm::normalize(move) * speed * dt;
  }
  glm::dvec3 next = pose_.position + move;
  const geo::GridSpec& g = scene_->grid;
  next.x = std::clamp(next.x, g.xMinM + 1, g.xMaxM() - 1);
  next.y = std::clamp(next.y, g.yMinM() + 1, g.yMaxM - 1);
  if (walk_) {
    if (inSea(next.x, next.y)) return; // no wading into the sea: the step is refused
    next.z = groundAt(next.x, next.y) + eyeHeightM;
    // Over the maquis (a thicket's bushes up to 3.5 m over the eye), round the
    // trees: the eye never walks into a plant, and a thicket does not stop it.
    next = clearOfPlants(*scene_, next, 0.3, bundle::kWalkOverBushesM).position;
  } else {
    next.z = std::max(next.z, groundAt(next.x, next.y) + 0.5);
  }
  pose_.position = next;
}

} // namespace macchia::app
