// `macchia view SCENE_OR_DIR`: the real-time viewer.
#include "app/commands.hpp"
#include "geo/error.hpp"
#include "app/viewer/viewer_window.hpp"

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
  cmd->add_option("--frames", *frames, "Close after this many frames (0: run until closed)");
  cmd->add_option("--capture", *capture,
                  "With --frames: write the last frame, panel included, to this PNG");
  cmd->callback([=, &exitCode] {
    int w = 0, h = 0;
    if (std::sscanf(size->c_str(), "%dx%d", &w, &h) != 2 || w < 64 || h < 64)
      throw InputError("view --size: expected WxH, got \"" + *size + "\"");
    exitCode = app::runViewerWindow(*input, w, h, *frames, *capture);
  });
}

} // namespace macchia::app
