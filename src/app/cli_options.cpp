#include "app/cli_options.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia::app {

namespace {
std::string num(double v) {
  return shownNumber(v);
}
} // namespace

ImageSize parseSize(const std::string& text, const std::string& option) {
  auto fail = [&] {
    throw InputError(option + ": expected WxH with " + std::to_string(kMinSizePx) + ".." +
                     std::to_string(kMaxSizePx) + " pixels each (e.g. 1280x720), got \"" + text +
                     "\"");
  };
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size() || x > 5 || text.size() - x > 6)
    fail();
  auto whole = [&](std::size_t from, std::size_t to) {
    int v = 0;
    for (std::size_t i = from; i < to; ++i) {
      if (text[i] < '0' || text[i] > '9') fail();
      v = v * 10 + (text[i] - '0');
    }
    return v;
  };
  const ImageSize s{whole(0, x), whole(x + 1, text.size())};
  if (s.width < kMinSizePx || s.height < kMinSizePx || s.width > kMaxSizePx ||
      s.height > kMaxSizePx)
    fail();
  return s;
}

CameraOptions::CameraOptions(CLI::App* cmd, const std::string& command,
                             const bundle::CameraRequest& defaults, const std::string& placeNote,
                             Set set)
    : command_(command)
    , defaults_(defaults) {
  if (set == Set::Full) {
    oLat_ = cmd->add_option("--lat", lat_, "Camera latitude, degrees " + placeNote);
    oLon_ = cmd->add_option("--lon", lon_, "Camera longitude, degrees");
    oAlt_ = cmd->add_option("--alt", alt_, "Camera height above sea level, metres");
    oAgl_ = cmd->add_option("--agl", agl_,
                            "Camera height above the ground, metres (default " +
                                num(defaults.aglM.value_or(2.0)) + ")");
    oHeading_ = cmd->add_option("--heading", heading_,
                                "Degrees clockwise from true north (default " +
                                    num(defaults.headingDeg) + ")");
  }
  oPitch_ = cmd->add_option(
      "--pitch", pitch_, "Degrees, negative looks down (default " + num(defaults.pitchDeg) + ")");
  oFov_ = cmd->add_option(
      "--fov", fov_, "Horizontal field of view, degrees (default " + num(defaults.fovDeg) + ")");
}

std::optional<double> CameraOptions::given(const CLI::Option* o, double v, const char* name,
                                           double lo, double hi) const {
  if (!o || !*o) return std::nullopt;
  if (!(v >= lo && v <= hi)) {
    const std::string n = name;
    const std::string expected = n == "--pitch" ? "degrees in -90..90 (negative looks down)"
                                 : n == "--fov" ? "a horizontal field of view in (0, 180) degrees"
                                 : n == "--heading"
                                     ? "degrees clockwise from true north in -360..720"
                                     : "a number in " + num(lo) + ".." + num(hi);
    throw InputError(command_ + " " + n + ": expected " + expected + ", got " + num(v));
  }
  return v;
}

bool CameraOptions::given() const {
  for (const CLI::Option* o : {oLat_, oLon_, oAlt_, oAgl_, oHeading_, oPitch_, oFov_})
    if (o && *o) return true;
  return false;
}

bundle::CameraRequest CameraOptions::request() const {
  bundle::CameraRequest r = defaults_;
  if (auto v = given(oLat_, lat_, "--lat", -90, 90)) r.lat = v;
  if (auto v = given(oLon_, lon_, "--lon", -180, 180)) r.lon = v;
  if (auto v = given(oAlt_, alt_, "--alt", -500, 100000)) r.altM = v, r.aglM.reset();
  if (auto v = given(oAgl_, agl_, "--agl", 0, 100000)) r.aglM = v;
  if (oAlt_ && oAgl_ && *oAlt_ && *oAgl_)
    throw InputError(command_ + ": give --alt or --agl, not both");
  if (auto v = given(oHeading_, heading_, "--heading", -360, 720)) r.headingDeg = *v;
  if (auto v = given(oPitch_, pitch_, "--pitch", -90, 90)) r.pitchDeg = *v;
  if (auto v = given(oFov_, fov_, "--fov", 0.01, 179.9)) r.fovDeg = *v;
  return r;
}

void CameraOptions::applyTo(bundle::CompareOptions& o) const {
  o.lat = given(oLat_, lat_, "--lat", -90, 90);
  o.lon = given(oLon_, lon_, "--lon", -180, 180);
  o.altM = given(oAlt_, alt_, "--alt", -500, 100000);
  o.aglM = given(oAgl_, agl_, "--agl", 0, 100000);
  o.headingDeg = given(oHeading_, heading_, "--heading", -360, 720);
  o.pitchDeg = given(oPitch_, pitch_, "--pitch", -90, 90);
  o.fovDeg = given(oFov_, fov_, "--fov", 0.01, 179.9);
}

std::optional<double> CameraOptions::fovDeg() const {
  return given(oFov_, fov_, "--fov", 0.01, 179.9);
}
std::optional<double> CameraOptions::pitchDeg() const {
  return given(oPitch_, pitch_, "--pitch", -89, 89);
}

} // namespace macchia::app
