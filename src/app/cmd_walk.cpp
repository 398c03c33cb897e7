// `macchia walk SCENE_OR_DIR PATH -o DIR`: a camera path to frames (and a video).
#include "app/cli_options.hpp"
#include "app/commands.hpp"
#include "app/scene_or_bundle.hpp"
#include "app/walk_video.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"

#include <algorithm>
#include <cstdio>

namespace macchia::app {

void addWalkCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "walk", "Render a walk or flight along waypoints (TOML or GPX) to a PNG sequence, and "
              "to walk.mp4 when ffmpeg is installed");
  auto input = std::make_shared<std::string>();
  auto pathFile = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto fps = std::make_shared<double>(), speed = std::make_shared<double>();
  auto height = std::make_shared<double>();
  auto size = std::make_shared<std::string>();
  auto fly = std::make_shared<bool>(false);
  cmd->add_option("SCENE_OR_DIR", *input, "A scene file (.toml) or a bundle built by macchia build")
      ->required();
  cmd->add_option("PATH", *pathFile, "Waypoints: a .toml path file or a .gpx track")->required();
  cmd->add_option("-o,--output", *out, "Output folder")->required();
  auto* oFps = cmd->add_option("--fps", *fps, "Frames per second (overrides the path file)");
  auto* oSpeed = cmd->add_option("--speed", *speed, "Speed along the path, m/s");
  auto* oHeight = cmd->add_option("--height", *height, "Height above the ground, metres");
  auto* oSize = cmd->add_option("--size", *size, "Frame size WxH");
  cmd->add_flag("--fly", *fly, "Flying defaults (20 m/s, 60 m up) for a GPX track");
  auto force = std::make_shared<bool>(false);
  cmd->add_flag("--force", *force, "Replace the output folder even when it is not a Macchia walk");
  bundle::CameraRequest defaults;
  defaults.pitchDeg = bundle::WalkPath{}.pitchDeg;
  defaults.fovDeg = bundle::WalkPath{}.fovDeg;
  auto camera =
      std::make_shared<CameraOptions>(cmd, "walk", defaults, "", CameraOptions::Set::ViewOnly);
  cmd->callback([=, &exitCode] {
    // The path file is checked before the (slow) bundle is loaded.
    geo::requireRegularFile(*pathFile, "walk: path");
    // Every option is checked before the (slow) bundle is loaded.
    if (*oFps && !(*fps >= 0.1 && *fps <= 120)) throw InputError("walk --fps: expected 0.1..120");
    if (*oSpeed && !(*speed >= 0.01 && *speed <= 10000))
      throw InputError("walk --speed: expected a speed in 0.01..10000 m/s");
    if (*oHeight && !(*height > 0 && *height <= 100000))
      throw InputError("walk --height: expected a height in (0, 100000] metres");
    std::optional<ImageSize> sz;
    if (*oSize) sz = parseSize(*size, "walk --size");
    const auto fov = camera->fovDeg();
    const auto pitch = camera->pitchDeg();
    const bundle::SceneBundle bundle = bundle::openBundle(bundleFor(*input));
    bundle::WalkPath path = bundle::readWalkPath(*pathFile, bundle);
    if (*fly) { // flying defaults, where the path file does not say
      path.fly = true;
      if (!path.speedGiven) path.speedMps = 20;
      if (!path.heightGiven) path.heightM = 60;
    }
    if (*oFps) path.fps = *fps;
    if (*oSpeed) path.speedMps = *speed;
    if (*oHeight) path.heightM = *height;
    if (sz) path.width = sz->width, path.height = sz->height;
    if (fov) path.fovDeg = *fov;
    if (pitch) path.pitchDeg = *pitch;
    // Progress on stderr, about every 5 %, so stdout keeps only the summary.
    const auto progress = [](std::size_t done, std::size_t total) {
      const std::size_t step = std::max<std::size_t>(1, total / 20);
      if (done % step == 0 || done == total)
        std::fprintf(stderr, "walk: frame %zu of %zu\n", done, total);
    };
    const app::WalkResult r = app::renderWalk(bundle, path, *out, progress, *force);
    std::printf("wrote %zu frames to %s/frames/ and walk.json\n%s\n", r.frames, out->c_str(),
                r.note.c_str());
    exitCode = 0;
  });
}

} // namespace macchia::app
