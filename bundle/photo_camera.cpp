#include "bundle/photo_camera.hpp"

#include "geo/error.hpp"

#include <cmath>

namespace macchia::bundle {

double horizontalFovFrom35mm(double focal35mm, double aspect) {
  const double halfDiag = std::hypot(36.0, 24.0) / 2 / focal35mm; // tan of half the diagonal angle
  return 2 * std::atan(halfDiag * aspect / std::sqrt(1 + aspect * aspect)) * 180 / M_PI;
}

CameraRequest cameraFromExif(const SceneBundle& scene, const io::PhotoExif& exif,
                             const CompareOptions& o, const std::string& photo,
                             std::vector<std::string>& notes) {
  CameraRequest req;
  req.lat = o.lat ? o.lat : exif.lat;
  req.lon = o.lon ? o.lon : exif.lon;
  if (!req.lat || !req.lon)
    throw InputError("compare: " + photo +
                     " has no GPS position in its EXIF; give --lat and --lon");
  const geo::LocalXY xy = scene.frame.toLocal(*req.lat, *req.lon);
  if (!scene.grid.contains(xy.x, xy.y))
    throw InputError("compare: the photo's position (lat " + std::to_string(*req.lat) + ", lon " +
                     std::to_string(*req.lon) + ") is outside the scene");
  const double ground = scene.surface().groundM(xy.x, xy.y);
  if (o.aglM)
    req.aglM = o.aglM;
  else if (o.altM)
    req.altM = o.altM;
  else if (exif.altM && *exif.altM > ground + 0.5)
    req.altM = exif.altM;
  else {
    req.aglM = 1.7;
    notes.push_back(
        exif.altM
            ? "the GPS altitude is at or below the ground here: the camera stands 1.7 m above it"
            : "no GPS altitude: the camera stands 1.7 m above the ground");
  }
  if (o.headingDeg)
    req.headingDeg = *o.headingDeg;
  else if (exif.headingDeg) {
    req.headingDeg = *exif.headingDeg;
    if (exif.headingMagnetic) {
      req.headingDeg += o.declinationDeg;
      notes.push_back("GPSImgDirection is magnetic: " +
                      std::string(o.declinationDeg == 0 ? "taken as true (give --declination)"
                                                        : "converted with --declination"));
    }
  } else {
    throw InputError("compare: " + photo + " has no GPSImgDirection; give --heading");
  }
  req.pitchDeg = o.pitchDeg.value_or(0.0);
  // Field of view: 35 mm equivalent focal length (by the 43.3 mm diagonal), or focal length and
  // sensor width.
  const double aspect = double(exif.width) / exif.height;
  if (o.fovDeg)
    req.fovDeg = *o.fovDeg;
  else if (exif.focal35mm)
    req.fovDeg = horizontalFovFrom35mm(*exif.focal35mm, aspect);
  else if (exif.focalMm && o.sensorWidthMm) {
    req.fovDeg = 2 * std::atan(*o.sensorWidthMm / (2 * *exif.focalMm)) * 180 / M_PI;
  } else {
    throw InputError(
        "compare: " + photo +
        " gives no 35 mm focal length; give --fov (or --sensor-width with its focal length)");
  }
  return req;
}

} // namespace macchia::bundle
