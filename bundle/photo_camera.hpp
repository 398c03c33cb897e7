#pragma once
// The camera of a geotagged photo, from its EXIF and the user's overrides (no GL:
// app/photo_compare renders and refines it).
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "io/exif.hpp"

#include <optional>
#include <string>

namespace macchia::bundle {

struct CompareOptions {
  std::optional<double> lat, lon, altM, aglM, headingDeg, pitchDeg, fovDeg, sensorWidthMm;
  double declinationDeg = 0; // added to a magnetic GPSImgDirection
  double searchHeadingDeg = 5, searchPitchDeg = 3;
  int iterations = 3;
  int refineWidth = 1280; // refine the skyline at most this wide (llvmpipe is slow)
  int maxWidth = 0;       // outputs at the photo's size, or at most this wide (0: no limit)
};

// The horizontal field of view of a 35 mm equivalent focal length: the
// equivalence is by the diagonal (43.27 mm), so any aspect ratio works.
double horizontalFovFrom35mm(double focal35mm, double aspect);

// The camera a photo's EXIF gives, with the options' overrides: GPS position
// (must lie in the scene), altitude (GPS, or 1.7 m above the ground when it is
// missing or underground), heading (a magnetic one plus declinationDeg), pitch
// (EXIF has none: 0 unless given), field of view. Clear errors when GPS, heading
// or field of view are neither there nor given; notes say what was assumed.
CameraRequest cameraFromExif(const SceneBundle& scene, const io::PhotoExif& exif,
                             const CompareOptions& options, const std::string& photo,
                             std::vector<std::string>& notes);

} // namespace macchia::bundle
