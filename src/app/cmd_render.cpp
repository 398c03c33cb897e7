// `macchia render SCENE_OR_DIR`: one offscreen frame to PNG, no window.
#include "app/cli_options.hpp"
#include "app/commands.hpp"
#include "app/scene_or_bundle.hpp"
#include "bundle/camera_clearance.hpp"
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
  auto stats = std::make_shared<bool>(false);
  auto sunAz = std::make_shared<double>(0.0);
  auto sunEl = std::make_shared<double>(0.0);
  auto when = std::make_shared<std::string>();
  auto visibilityKm = std::make_shared<double>(40.0);
  auto noAir = std::make_shared<bool>(false);
  auto noShadows = std::make_shared<bool>(false);
  cmd->add_option("SCENE_OR_DIR", *input, "A scene file (.toml) or a bundle built by macchia build")
      ->required();
  auto camera = std::make_shared<CameraOptions>(cmd, "render", bundle::CameraRequest{},
                                                "(default: the scene centre)");
  cmd->add_option("--size", *size, "Image size WxH");
  auto* oTime = cmd->add_option("--time", *when,
                                "The sun of this moment (ISO 8601 with its zone, e.g. "
                                "2020-06-05T16:30+03:00; default: the scene's [light] datetime "
                                "or its image's acquisition)");
  auto* oAz = cmd->add_option("--sun-azimuth", *sunAz,
                              "Sun azimuth, degrees clockwise from north (overrides --time)");
  auto* oEl = cmd->add_option("--sun-elevation", *sunEl,
                              "Sun elevation above the horizon, degrees (overrides --time)");
  auto* oVis = cmd->add_option("--visibility-km", *visibilityKm,
                               "The air's visibility at sea level, km, 1..500 (default: the "
                               "scene's [light] visibility_km)");
  cmd->add_flag("--no-air", *noAir,
                "No air between the camera and the ground, as a surface-reflectance image "
                "shows it (the sky is still drawn)");
  cmd->add_flag("--no-shadows", *noShadows,
                "No plant or building shadows (the terrain still shades itself and casts its own)");
  cmd->add_option("-o,--output", *out, "Output PNG");
  cmd->add_flag("--stats", *stats,
                "Print frame time, triangles, tiles drawn and the cover paged in as JSON");
  cmd->callback([=, &exitCode] {
    const ImageSize sz = parseSize(*size, "render --size");
    const int w = sz.width, h = sz.height;
    if (*oAz && !(*sunAz >= -360 && *sunAz <= 720))
      throw InputError("render --sun-azimuth: expected degrees in -360..720");
    if (*oEl && !(*sunEl >= -90 && *sunEl <= 90))
      throw InputError("render --sun-elevation: expected degrees in -90..90");
    if (*oVis && !(*visibilityKm >= 1 && *visibilityKm <= 500))
      throw InputError("render --visibility-km: expected 1..500");
    std::optional<geo::UtcTime> moment;
    if (*oTime) moment = geo::parseIsoTime(*when, "render --time");
    if (std::filesystem::is_directory(*out))
      throw InputError("render -o: " + *out + " is a folder; give the PNG's file name");
    const bundle::CameraRequest r = camera->request();
    const bundle::SceneBundle bundle = bundle::openBundle(bundleFor(*input));
    bundle::CameraPose pose = bundle::resolveCamera(bundle, r);
    const bundle::Clearance clear = bundle::clearOfPlants(bundle, pose.position);
    if (!clear.note.empty()) {
      pose.position = clear.position;
      std::fprintf(stderr, "macchia: note: %s\n", clear.note.c_str());
    }
    render::Lighting light =
        moment ? render::lightingAt(bundle, *moment) : render::sceneLighting(bundle);
    if (*oAz) light.sunAzimuthDeg = *sunAz;
    if (*oEl) light.sunElevationDeg = *sunEl;
    if (*oVis) light.visibilityM = *visibilityKm * 1000;
    light.aerialPerspective = !*noAir;
    light.plantShadows = light.buildingShadows = !*noShadows;
    const render::RenderedImage img = render::renderOffscreen(bundle, pose, w, h, light);
    const std::string tmp = *out + ".tmp.png";
    io::writeImage(tmp, img.width, img.height, 3, img.rgb.data());
    std::filesystem::rename(tmp, *out);
    // Where it went (stderr with --stats, so stdout stays one JSON object).
    std::fprintf(*stats ? stderr : stdout, "wrote %s (%dx%d)\n", out->c_str(), w, h);
    if (*stats) {
      nlohmann::ordered_json j = {{"frame_ms", img.stats.frameMs},
                                  {"cpu_ms", img.stats.cpuMs},
                                  {"triangles", img.stats.triangles},
                                  {"tiles_drawn", img.stats.tilesDrawn},
                                  {"tiles_total", img.stats.tilesTotal},
                                  {"tiles_per_lod", img.stats.tilesPerLod},
                                  {"grass_regions", img.stats.grassRegions},
                                  {"billboards", img.stats.billboards},
                                  // high cover: meshes LOD 0, 1, 2, then the billboard (impostor)
                                  {"instances_per_lod", img.stats.instancesPerLod},
                                  // the cover paged in for this view (regions within reach)
                                  {"resident_regions", img.stats.residentRegions},
                                  {"resident_bytes", img.stats.residentBytes},
                                  {"grass_gpu_bytes", img.stats.grassGpuBytes},
                                  {"terrain_gpu_bytes", img.stats.terrainGpuBytes},
                                  {"shadow_casters", img.stats.shadowCasters},
                                  {"building_shadow_casters", img.stats.buildingShadowCasters},
                                  {"buildings_near", img.stats.buildingsNear},
                                  {"buildings_far", img.stats.buildingsFar},
                                  {"size", {w, h}},
                                  // the pose as resolved: local metres (z above sea
                                  // level), heading, pitch, horizontal fov (degrees)
                                  {"camera",
                                   {pose.position.x, pose.position.y, pose.position.z,
                                    pose.headingDeg, pose.pitchDeg, pose.fovDeg}}};
      std::printf("%s\n", j.dump().c_str());
    }
    exitCode = 0;
  });
}

} // namespace macchia::app
