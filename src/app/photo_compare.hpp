#pragma once
// `macchia compare`: the same view as a photo, from its EXIF, refined by skylines.
#include "bundle/photo_camera.hpp"

#include <optional>
#include <string>

namespace macchia::app {

using bundle::CameraPose;
using bundle::CompareOptions;
using bundle::SceneBundle;

struct CompareResult {
  CameraPose exifPose, refinedPose;
  double skylineBeforePx = 0, skylineAfterPx = 0; // at the refine size
  int skylineColumns = 0, iterationsUsed = 0;
  int width = 0, height = 0;
  double sunAzimuthDeg = 0, sunElevationDeg = 0; // the light it was rendered in
  std::vector<std::string> notes;
};

// Writes render.png, side_by_side.png, blend.png and compare.json into outDir.
// outDir is replaced whole (io::OutputBundle): a folder of other files only with `force`.
CompareResult comparePhoto(const SceneBundle& scene, const std::string& photo,
                           const CompareOptions& options, const std::string& outDir,
                           bool force = false);

} // namespace macchia::app
