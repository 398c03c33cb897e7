// `macchia view SCENE_OR_DIR`: the real-time viewer.
#include "app/cli_options.hpp"
#include "app/commands.hpp"
#include "app/viewer/viewer_window.hpp"
#include "geo/error.hpp"

#include <cstdio>

namespace macchia::app {

void addViewCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "view", "Walk and fly through a scene in a window; edit its parameters live "
              "(a scene file) and save them");
  auto input = std::make_shared<std::string>();
  auto size = std::make_shared<std::string>("1280x720");
  auto frames = std::make_shared<int>(0);
  auto capture = std::make_shared<std::string>();
  cmd->add_option("SCENE_OR_DIR", *input, "A scene file (live editing) or a built bundle")
      ->required();
  cmd->add_option("--size", *size, "Window size WxH");
  bundle::CameraRequest defaults;
  defaults.aglM = 40;
  defaults.pitchDeg = -12;
  auto camera = std::make_shared<CameraOptions>(cmd, "view", defaults,
                                                "(default: the scene centre, 40 m up)");
  cmd->add_option("--frames", *frames, "Close after this many frames (0: run until closed)");
  cmd->add_option("--capture", *capture,
                  "With --frames: write the last frame, panel included, to this PNG");
  cmd->callback([=, &exitCode] {
    const ImageSize sz = parseSize(*size, "view --size");
    if (*frames < 0) throw InputError("view --frames: expected a count >= 0");
    exitCode =
        app::runViewerWindow(*input, sz.width, sz.height, *frames, *capture,
                             camera->given() ? std::optional(camera->request()) : std::nullopt);
  });
}

} // namespace macchia::app
