#pragma once
#include "app/viewer/viewer_input.hpp"
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"

namespace macchia::app {

using bundle::CameraPose;
using bundle::SceneBundle;

// Fly and walk. Walking keeps the eye `eyeHeightM` above the ground, follows
// the terrain, and refuses steps into the sea.
class CameraController {
public:
  CameraController(const SceneBundle& scene, CameraPose start);
  void update(const InputState& in, double dtSeconds);
  const CameraPose& pose() const { return pose_; }
  void setPose(const CameraPose& p) { pose_ = p; }
  bool walking() const { return walk_; }
  void setWalking(bool w);
  void setScene(const SceneBundle& scene) { scene_ = &scene; }
  double groundAt(double x, double y) const;
  bool inSea(double x, double y) const;
  double eyeHeightM = 1.7;
  double walkSpeed = 1.4, flySpeed = 60.0; // m/s; `fast` multiplies by 5

private:
  const SceneBundle* scene_;
  CameraPose pose_;
  bool walk_ = false;
};

} // namespace macchia::app
