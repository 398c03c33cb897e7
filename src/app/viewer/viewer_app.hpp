#pragma once
// The viewer without its window: camera control, live rebuilds swapped in,
// rendering into whatever framebuffer is bound, the panel's model.
#include "app/editor/scene_editor.hpp"
#include "app/viewer/camera_controller.hpp"
#include "render/renderer.hpp"

#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>

namespace macchia::app {

using bundle::CameraRequest;
using render::FrameStats;
using render::Lighting;
using render::Renderer;

class ViewerApp {
public:
  // `input`: a scene file (live editing on) or a bundle folder (view only).
  // `start`: the first camera (default: the scene centre, 40 m up, looking down 12°).
  ViewerApp(const std::string& input, InputSource& in, Clock& clock,
            const std::optional<CameraRequest>& start = {});
  ~ViewerApp();
  // One frame: input, camera, a finished rebuild swapped in, drawing. Returns false to quit.
  bool frame(int width, int height);
  const FrameStats& stats() const { return stats_; }
  CameraController& camera() { return *controller_; }
  const SceneBundle& bundle() const { return *bundle_; }
  editor::SceneEditor* editor() { return editor_.get(); }
  // Starts a background rebuild of the edited scene (the window keeps drawing).
  void rebuild();
  // True from rebuild() until the new bundle is drawn (building, then loading it).
  bool rebuilding() const { return (editor_ && editor_->building()) || loading_.valid(); }
  std::uint64_t bundleGeneration() const { return generation_; }
  const std::vector<StageRun>& lastStages() const { return lastStages_; }
  const std::string& lastError() const { return lastError_; }
  // The `macchia render` command line for the current pose, and the shot it makes.
  std::string renderCommand(const std::string& png, int width, int height) const;
  void screenshot(const std::string& png, int width, int height);
  std::string status() const; // lat, lon, altitude, heading for the overlay
  double frameMs() const { return frameMs_; }
  // The sun's moment when the panel chose one (none: the scene's own light);
  // the screenshot's command line carries it as --time.
  const std::optional<geo::UtcTime>& moment() const { return moment_; }
  void setMoment(const geo::UtcTime& t);
  const Lighting& lighting() const { return renderer_->lighting(); }

private:
  void swapIn(std::unique_ptr<SceneBundle> next);
  InputSource& in_;
  Clock& clock_;
  std::filesystem::path bundleDir_;
  std::unique_ptr<editor::SceneEditor> editor_;
  cache::StageCache cache_;
  std::unique_ptr<SceneBundle> bundle_;
  // A rebuilt bundle read from disk on a worker thread, so the window keeps
  // drawing; only its GL upload (the new Renderer) happens on the draw thread.
  std::future<std::unique_ptr<SceneBundle>> loading_;
  std::unique_ptr<Renderer> renderer_;
  std::optional<geo::UtcTime> moment_;
  std::unique_ptr<CameraController> controller_;
  FrameStats stats_;
  std::vector<StageRun> lastStages_;
  std::string lastError_;
  std::uint64_t generation_ = 0;
  double last_ = -1, frameMs_ = 0;
  int shots_ = 0;
};

} // namespace macchia::app
