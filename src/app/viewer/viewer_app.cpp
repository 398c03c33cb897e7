#include "app/viewer/viewer_app.hpp"

#include "cache/hasher.hpp"
#include "geo/error.hpp"
#include "io/image_file.hpp"
#include "render/gl_util.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace macchia::app {

using namespace bundle;
using namespace render;

namespace fs = std::filesystem;

ViewerApp::ViewerApp(const std::string& input, InputSource& in, Clock& clock,
                     const std::optional<CameraRequest>& first)
    : in_(in)
    , clock_(clock) {
  cache_ = cache::StageCache::defaultLocation();
  if (fs::is_directory(input)) {
    bundleDir_ = input;
  } else {
    if (!fs::exists(input)) throw InputError("view: no scene file or bundle at " + input);
    editor_ = std::make_unique<editor::SceneEditor>(input);
    const fs::path base = cache_.enabled() ? cache_.dir() : fs::temp_directory_path() / "macchia";
    bundleDir_ =
        base / "bundles" / cache::hex(cache::Hasher().str(fs::absolute(input).string()).digest());
    BuildOptions o;
    o.cache = cache_;
    lastStages_ = buildScene(editor_->scene(), bundleDir_, o).stages;
  }
  bundle_ = std::make_unique<SceneBundle>(openBundle(bundleDir_));
  renderer_ = std::make_unique<Renderer>(*bundle_, std::nullopt, true);
  CameraRequest start;
  start.aglM = 40;
  start.pitchDeg = -12;
  if (first) start = *first;
  controller_ = std::make_unique<CameraController>(*bundle_, resolveCamera(*bundle_, start));
}

ViewerApp::~ViewerApp() = default;

void ViewerApp::rebuild() {
  if (!editor_) return;
  // The build rewrites the bundle folder: a load still reading it finishes first.
  if (loading_.valid()) loading_.wait();
  editor_->rebuild(bundleDir_, cache_);
}

void ViewerApp::setMoment(const geo::UtcTime& t) {
  moment_ = t;
  renderer_->setLighting(lightingAt(*bundle_, t));
}

void ViewerApp::swapIn(std::unique_ptr<SceneBundle> next) {
  auto nextRenderer = std::make_unique<Renderer>(
      *next, moment_ ? std::optional<Lighting>(lightingAt(*next, *moment_)) : std::nullopt, true);
  renderer_ = std::move(nextRenderer);
  bundle_ = std::move(next);
  controller_->setScene(*bundle_);
  ++generation_;
}

bool ViewerApp::frame(int width, int height) {
  const double now = clock_.seconds();
  const double dt = last_ < 0 ? 0.0 : std::clamp(now - last_, 0.0, 0.25);
  last_ = now;
  const InputState in = in_.poll();
  if (in.quit) return false;
  controller_->update(in, dt);
  if (editor_) {
    if (auto done = editor_->poll()) {
      if (done->error.empty()) {
        lastStages_ = done->result.stages;
        lastError_.clear();
        loading_ = std::async(std::launch::async, [dir = bundleDir_] {
          return std::make_unique<SceneBundle>(openBundle(dir));
        });
      } else {
        lastError_ = done->error;
      }
    }
  }
  if (loading_.valid() && loading_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    try {
      swapIn(loading_.get());
    } catch (const std::exception& e) {
      lastError_ = e.what(); // keep drawing the bundle we have
    }
  }
  // The plants sway on the viewer's clock; screenshots hold it still, as `render` does.
  if (CoverSettings* cover = renderer_->coverSettings()) cover->windTimeS = now;
  stats_ = renderer_->draw(controller_->pose(), width, height);
  frameMs_ = stats_.frameMs;
  if (in.screenshot) {
    const std::string png = "macchia-view-" + std::to_string(++shots_) + ".png";
    screenshot(png, width, height);
    std::printf("wrote %s; the same shot: %s\n", png.c_str(),
                renderCommand(png, width, height).c_str());
  }
  return true;
}

std::string ViewerApp::renderCommand(const std::string& png, int width, int height) const {
  const CameraPose& p = controller_->pose();
  const geo::LonLat ll = bundle_->frame.toLonLat(p.position.x, p.position.y);
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "macchia render %s --lat %.7f --lon %.7f --alt %.2f --heading %.2f --pitch %.2f --fov %.1f "
      "--size %dx%d -o %s",
      bundleDir_.string().c_str(), ll.lat, ll.lon, p.position.z, p.headingDeg, p.pitchDeg, p.fovDeg,
      width, height, png.c_str());
  return moment_ ? std::string(buf) + " --time " + moment_->iso() : std::string(buf);
}

void ViewerApp::screenshot(const std::string& png, int width, int height) {
  // The pose as the printed command line gives it (rounded), drawn by this
  // renderer into an offscreen target: the picture `macchia render` makes.
  const CameraPose& p = controller_->pose();
  const geo::LonLat ll = bundle_->frame.toLonLat(p.position.x, p.position.y);
  CameraRequest r;
  r.lat = std::round(ll.lat * 1e7) / 1e7;
  r.lon = std::round(ll.lon * 1e7) / 1e7;
  r.altM = std::round(p.position.z * 100) / 100;
  r.headingDeg = std::round(p.headingDeg * 100) / 100;
  r.pitchDeg = std::round(p.pitchDeg * 100) / 100;
  r.fovDeg = std::round(p.fovDeg * 10) / 10;
  const CameraPose pose = resolveCamera(*bundle_, r);
  GLint prev = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev);
  RenderTarget target(width, height, 4);
  target.bind();
  CoverSettings* cover = renderer_->coverSettings();
  const double windTime = cover ? cover->windTimeS : 0.0;
  if (cover) cover->windTimeS = 0;
  renderer_->draw(pose, width, height, true); // complete, whatever is still streaming in
  if (cover) cover->windTimeS = windTime;
  const std::vector<std::uint8_t> rgb = target.readRgb();
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev));
  io::writeImage(png, width, height, 3, rgb.data());
}

std::string ViewerApp::status() const {
  const CameraPose& p = controller_->pose();
  const geo::LonLat ll = bundle_->frame.toLonLat(p.position.x, p.position.y);
  const double ground = controller_->groundAt(p.position.x, p.position.y);
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "lat %.6f  lon %.6f  alt %.1f m (%.1f m above ground)  heading %.1f°  pitch %.1f°  %s",
      ll.lat, ll.lon, p.position.z, p.position.z - ground, p.headingDeg, p.pitchDeg,
      controller_->walking() ? "walking" : "flying");
  return buf;
}

} // namespace macchia::app
