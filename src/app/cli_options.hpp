#pragma once
// What the subcommands share: one WxH parser, one set of camera options (render,
// compare, view, walk), the subcommand and --version handling of main.
#include "bundle/camera.hpp"
#include "bundle/photo_camera.hpp"

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace macchia::app {

struct ImageSize {
  int width = 0, height = 0;
};
inline constexpr int kMinSizePx = 8, kMaxSizePx = 16384;

// "1280x720" (or "1280X720"): two whole numbers in kMinSizePx..kMaxSizePx, nothing
// else. Throws InputError naming `option` (e.g. "render --size").
ImageSize parseSize(const std::string& text, const std::string& option);

// --lat --lon --alt --agl --heading --pitch --fov on one subcommand. Values are
// checked when read (finite, in range) with messages naming the command.
class CameraOptions {
public:
  enum class Set { Full, ViewOnly }; // ViewOnly: --heading --pitch --fov (a walk path places it)
  CameraOptions(CLI::App* cmd, const std::string& command, const bundle::CameraRequest& defaults,
                const std::string& placeNote, Set set = Set::Full);
  // Whether any of the options was given.
  bool given() const;
  // The request with the defaults for what was not given.
  bundle::CameraRequest request() const;
  // Only what was given, over a photo's EXIF camera.
  void applyTo(bundle::CompareOptions& o) const;
  // Given values for a walk path (nullopt: keep the path's).
  std::optional<double> fovDeg() const;
  std::optional<double> pitchDeg() const;

private:
  std::optional<double> given(const CLI::Option* o, double v, const char* name, double lo,
                              double hi) const;
  std::string command_;
  bundle::CameraRequest defaults_;
  double lat_ = 0, lon_ = 0, alt_ = 0, agl_ = 0, heading_ = 0, pitch_ = 0, fov_ = 0;
  CLI::Option *oLat_ = nullptr, *oLon_ = nullptr, *oAlt_ = nullptr, *oAgl_ = nullptr,
              *oHeading_ = nullptr, *oPitch_ = nullptr, *oFov_ = nullptr;
};

} // namespace macchia::app
