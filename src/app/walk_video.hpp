#pragma once
// `macchia walk`: a camera path rendered to a frame sequence (and a video).
#include "bundle/walk_path.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace macchia::app {

using bundle::SceneBundle;
using bundle::WalkPath;

struct WalkResult {
  std::size_t frames = 0;
  bool video = false;
  std::string note;
};
// Writes frames/frame_00001.png ..., walk.json (the poses) and walk.mp4 when ffmpeg is installed.
// progress(done, total) is called after each frame (a long walk renders for minutes).
// outDir is replaced whole (io::OutputBundle): a folder of other files only with `force`.
WalkResult renderWalk(const SceneBundle& scene, const WalkPath& path, const std::string& outDir,
                      const std::function<void(std::size_t, std::size_t)>& progress = {},
                      bool force = false);

} // namespace macchia::app
