#include "app/walk_video.hpp"

#include "bundle/camera_clearance.hpp"
#include "geo/error.hpp"
#include "io/image_file.hpp"
#include "io/output_bundle.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>

namespace macchia::app {

using namespace render;
using bundle::CameraPose;

namespace fs = std::filesystem;

namespace {

// One shell word, whatever the path holds.
std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

} // namespace

WalkResult renderWalk(const SceneBundle& scene, const WalkPath& path, const std::string& outDir,
                      const std::function<void(std::size_t, std::size_t)>& progress, bool force) {
  std::vector<CameraPose> poses = walkPoses(path, scene);
  // The eye kept out of crowns and bushes on the way (bundle/camera_clearance.hpp).
  std::vector<double> keptClear(poses.size(), 0.0);
  std::size_t clearedFrames = 0;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const bundle::Clearance c = bundle::clearOfPlants(scene, poses[f].position);
    poses[f].position = c.position;
    keptClear[f] = c.movedM + c.liftedM;
    clearedFrames += keptClear[f] > 0;
  }
  io::OutputBundle bundle(outDir, "walk", force);
  OffscreenContext ctx;
  Renderer renderer(scene);
  RenderTarget target(path.width, path.height, 4);
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  std::future<void> pendingWrite;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    if (path.start) // the sun follows the walk's clock
      renderer.setLighting(render::lightingAt(
          scene, {path.start->unixSeconds + std::int64_t(std::llround(double(f) / path.fps))}));
    if (render::CoverSettings* cover = renderer.coverSettings()) // the wind on the walk's clock
      cover->windTimeS = double(f) / path.fps;
    target.bind();
    renderer.draw(poses[f], path.width, path.height);
    std::vector<std::uint8_t> rgb = target.readRgb();
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%05zu.png", f + 1);
    // PNG encoding is single-threaded: overlap it with the next frame's render.
    if (pendingWrite.valid()) pendingWrite.get();
    pendingWrite = std::async(std::launch::async,
                              [file = bundle.path(name), w = path.width, h = path.height,
                               px = std::move(rgb)] { io::writeImage(file, w, h, 3, px.data()); });
    const auto& p = poses[f];
    const geo::LonLat ll = scene.frame.toLonLat(p.position.x, p.position.y);
    const double ground = scene.surface().groundM(p.position.x, p.position.y);
    frames.push_back({{"frame", f + 1},
                      {"lat", ll.lat},
                      {"lon", ll.lon},
                      {"alt_m", p.position.z},
                      {"above_ground_m", p.position.z - ground},
                      {"heading_deg", p.headingDeg},
                      {"pitch_deg", p.pitchDeg},
                      {"sun_azimuth_deg", renderer.lighting().sunAzimuthDeg},
                      {"sun_elevation_deg", renderer.lighting().sunElevationDeg},
                      {"kept_clear_m", keptClear[f]}});
    if (progress) progress(f + 1, poses.size());
  }
  if (pendingWrite.valid()) pendingWrite.get();
  WalkResult res;
  res.frames = poses.size();
  nlohmann::ordered_json j = {{"frames", res.frames},
                              {"fps", path.fps},
                              {"size", {path.width, path.height}},
                              {"mode", path.fly ? "fly" : "walk"},
                              {"frames_kept_clear", clearedFrames},
                              {"poses", frames}};
  io::writeFileAtomic(bundle.path("walk.json"), j.dump(2) + "\n");
  // A video when Debian's ffmpeg is there.
  const std::string staging =
      fs::path(bundle.path("frames/frame_00001.png")).parent_path().string();
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    const std::string mp4 = bundle.path("walk.mp4");
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", path.fps);
    // yuv420p needs even sizes: odd frames are padded by one pixel.
    const std::string cmd = "ffmpeg -nostdin -loglevel error -y -framerate " + std::string(rate) +
                            " -i " + shellQuoted(staging + "/frame_%05d.png") +
                            " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p"
                            " -fflags +bitexact -flags +bitexact " +
                            shellQuoted(mp4);
    res.video = std::system(cmd.c_str()) == 0;
    res.note = res.video ? "wrote walk.mp4 with ffmpeg" : "ffmpeg failed: the PNG frames are there";
  } else {
    res.note = "ffmpeg is not installed (Debian package ffmpeg): wrote the PNG frames only";
  }
  if (clearedFrames)
    res.note += "; the eye was kept out of plants in " + std::to_string(clearedFrames) +
                " frames (walk.json kept_clear_m)";
  bundle.commit();
  return res;
}

} // namespace macchia::app
