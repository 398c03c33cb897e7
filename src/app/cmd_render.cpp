// `macchia render SCENE_OR_DIR`: one offscreen frame to PNG, no window.
#include "app/commands.hpp"
#include "app/scene_or_bundle.hpp"
#include "geo/error.hpp"
#include "io/image_file.hpp"
#include "render/renderer.hpp"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace macchia::app {

void addRenderCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "render", "Render a built scene (a DIR bundle, or a scene file built through the "
                "stage cache) offscreen to PNG");
  auto input = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("shot.png");
  auto size = std::make_shared<std::string>("1280x720");
  auto req = std::make_shared<bundle::CameraRequest>();
  auto lat = std::make_shared<double>(), lon = std::make_shared<double>();
  auto alt = std::make_shared<double>(), agl = std::make_shared<double>();
  auto stats = std::make_shared<bool>(false);
  auto sunAz = std::make_shared<double>(render::Lighting{}.sunAzimuthDeg);
  auto sunEl = std::make_shared<double>(render::Lighting{}.sunElevationDeg);
  cmd->add_option("SCENE_OR_DIR", *input, "A scene file (.toml) or a bundle built by macchia build")
      ->required();
  auto* oLat =
      cmd->add_option("--lat", *lat, "Camera latitude, degrees (default: the scene centre)");
  auto* oLon = cmd->add_option("--lon", *lon, "Camera longitude, degrees");
  auto* oAlt = cmd->add_option("--alt", *alt, "Camera height above sea level, metres");
  auto* oAgl = cmd->add_option("--agl", *agl, "Camera height above the ground, metres (default 2)");
  cmd->add_option("--heading", req->headingDeg, "Degrees clockwise from true north");
  cmd->add_option("--pitch", req->pitchDeg, "Degrees, negative looks down");
  cmd->add_option("--fov", req->fovDeg, "Horizontal field of view, degrees");
  cmd->add_option("--size", *size, "Image size WxH");
  cmd->add_option("--sun-azimuth", *sunAz, "Sun azimuth, degrees clockwise from north");
  cmd->add_option("--sun-elevation", *sunEl, "Sun elevation above the horizon, degrees");
  cmd->add_option("-o,--output", *out, "Output PNG");
  cmd->add_flag("--stats", *stats, "Print frame time, triangles and tiles drawn as JSON");
  cmd->callback([=, &exitCode] {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(size->c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 8 ||
        h < 8 || w > 16384 || h > 16384)
      throw InputError("render --size: expected WxH with 8..16384 pixels each, got \"" + *size +
                       "\"");
    bundle::CameraRequest r = *req;
    if (*oLat) r.lat = *lat;
    if (*oLon) r.lon = *lon;
    if (*oAlt) r.altM = *alt;
    if (*oAgl) r.aglM = *agl;
    const bundle::SceneBundle bundle = bundle::loadBundle(bundleFor(*input));
    const bundle::CameraPose pose = bundle::resolveCamera(bundle, r);
    render::Lighting light;
    light.sunAzimuthDeg = *sunAz;
    light.sunElevationDeg = *sunEl;
    const render::RenderedImage img = render::renderOffscreen(bundle, pose, w, h, light);
    const std::string tmp = *out + ".tmp.png";
    io::writeImage(tmp, img.width, img.height, 3, img.rgb.data());
    std::filesystem::rename(tmp, *out);
    if (*stats) {
      nlohmann::ordered_json j = {{"frame_ms", img.stats.frameMs},
                                  {"triangles", img.stats.triangles},
                                  {"tiles_drawn", img.stats.tilesDrawn},
                                  {"tiles_total", img.stats.tilesTotal},
                                  {"tiles_per_lod", img.stats.tilesPerLod},
                                  {"grass_regions", img.stats.grassRegions},
                                  {"billboards", img.stats.billboards},
                                  // high cover: meshes LOD 0, 1, 2, then the billboard (impostor)
                                  {"instances_per_lod", img.stats.instancesPerLod},
                                  {"size", {w, h}}};
      std::printf("%s\n", j.dump().c_str());
    }
    exitCode = 0;
  });
}

} // namespace macchia::app
