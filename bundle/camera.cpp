#include "bundle/camera.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>

namespace macchia::bundle {

namespace {
std::string num(double v) {
  return shownNumber(v);
}
} // namespace

CameraPose resolveCamera(const SceneBundle& s, const CameraRequest& r) {
  if (!(r.pitchDeg >= -90 && r.pitchDeg <= 90))
    throw InputError("render --pitch: expected degrees in -90..90 (negative looks down), got " +
                     num(r.pitchDeg));
  if (!(r.fovDeg > 0 && r.fovDeg < 180))
    throw InputError("render --fov: expected a horizontal field of view in (0, 180) degrees, got " +
                     num(r.fovDeg));
  if (r.altM && r.aglM) throw InputError("render: give --alt or --agl, not both");
  CameraPose p;
  const geo::GridSpec& g = s.grid;
  if (r.lat.has_value() != r.lon.has_value()) throw InputError("render: give both --lat and --lon");
  if (r.lat) {
    if (!(*r.lat >= -90 && *r.lat <= 90))
      throw InputError("render --lat: expected -90..90, got " + num(*r.lat));
    if (!(*r.lon >= -180 && *r.lon <= 180))
      throw InputError("render --lon: expected -180..180, got " + num(*r.lon));
    const geo::LocalXY xy = s.frame.toLocal(*r.lat, *r.lon);
    p.position = {xy.x, xy.y, 0};
  } else {
    p.position = {0.5 * (g.xMinM + g.xMaxM()), 0.5 * (g.yMinM() + g.yMaxM), 0};
  }
  if (!g.contains(p.position.x, p.position.y)) {
    const auto a = s.frame.toLonLat(g.xMinM, g.yMinM()), b = s.frame.toLonLat(g.xMaxM(), g.yMaxM);
    throw InputError("render --lat/--lon: " + num(r.lat.value_or(0)) + ", " +
                     num(r.lon.value_or(0)) + " is outside the scene (about lat " + num(a.lat) +
                     ".." + num(b.lat) + ", lon " + num(a.lon) + ".." + num(b.lon) + ")");
  }
  const double ground = s.surface().groundM(p.position.x, p.position.y);
  if (r.altM) {
    p.position.z = *r.altM;
    if (*r.altM < ground)
      throw InputError("render --alt: " + num(*r.altM) + " m is below the ground (" + num(ground) +
                       " m) there");
  } else {
    const double agl = r.aglM.value_or(2.0);
    if (!(agl > 0))
      throw InputError("render --agl: expected metres above the ground > 0, got " + num(agl));
    p.position.z = ground + agl;
  }
  p.headingDeg = r.headingDeg;
  p.pitchDeg = r.pitchDeg;
  p.fovDeg = r.fovDeg;
  return p;
}

namespace {
// The heading as an azimuth in the frame (its +y is grid north, headings are true).
double frameAzimuthRad(const SceneBundle& s, const CameraPose& p) {
  return glm::radians(p.headingDeg - s.frame.gridNorthToTrueDeg(p.position.x, p.position.y));
}
// Straight up or down at most: a walk's pitch plus the slope under it, or a photo
// fit's refinement, can ask for more, which would turn the view over.
double pitchRad(const CameraPose& p) {
  return glm::radians(std::clamp(p.pitchDeg, -90.0, 90.0));
}
} // namespace

glm::dvec3 forwardOf(const SceneBundle& s, const CameraPose& p) {
  const double az = frameAzimuthRad(s, p), pitch = pitchRad(p);
  return {std::sin(az) * std::cos(pitch), std::cos(az) * std::cos(pitch), std::sin(pitch)};
}

glm::dmat4 viewMatrix(const SceneBundle& s, const CameraPose& p) {
  // The camera's own up (the forward tilted a quarter turn up along the heading), not
  // the world's +z: a view straight down (pitch -90) is exactly nadir, with the heading
  // at the top of the image, where lookAt with +z up is undefined.
  const double az = frameAzimuthRad(s, p), pitch = pitchRad(p);
  const glm::dvec3 up(-std::sin(az) * std::sin(pitch), -std::cos(az) * std::sin(pitch),
                      std::cos(pitch));
  return glm::lookAt(p.position, p.position + forwardOf(s, p), up);
}

double verticalFovRad(const CameraPose& p, double aspect) {
  return 2.0 * std::atan(std::tan(glm::radians(p.fovDeg) * 0.5) / aspect);
}

glm::dmat4 projectionMatrix(const CameraPose& p, double aspect, double nearM) {
  const double f = 1.0 / std::tan(verticalFovRad(p, aspect) * 0.5);
  glm::dmat4 m(0.0);
  m[0][0] = f / aspect;
  m[1][1] = f;
  m[2][3] = -1.0;  // w = -z_eye
  m[3][2] = nearM; // depth = near / -z_eye
  return m;
}

} // namespace macchia::bundle
