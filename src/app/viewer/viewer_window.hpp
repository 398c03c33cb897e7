#pragma once
#include "bundle/camera.hpp"

#include <optional>
#include <string>

namespace macchia::app {

// `macchia view`: a GLFW window on the renderer, with the Dear ImGui panel.
// maxFrames > 0 closes the window after that many frames (the CI smoke test).
// capture: when not empty, the last frame (with the panel) is written there as PNG.
// start: the first camera (default: the scene centre, 40 m up).
int runViewerWindow(const std::string& sceneOrDir, int width, int height, int maxFrames,
                    const std::string& capture = {},
                    const std::optional<bundle::CameraRequest>& start = {});

} // namespace macchia::app
