#pragma once
// A walk or flight: the path file read into waypoints, and one camera pose per
// frame along it, clamped above the terrain surface (no GL: app/walk_video draws it).
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "geo/utc_time.hpp"

#include <optional>
#include <string>
#include <vector>

namespace macchia::bundle {

struct Waypoint {
  double x = 0, y = 0;              // local metres
  std::optional<double> aglM;       // height above ground here
  std::optional<double> headingDeg; // a fixed heading here (else: ahead, or at the target)
  std::optional<double> timeS;      // when the camera passes here
};

struct WalkPath {
  std::vector<Waypoint> waypoints;
  bool fly = false;
  double speedMps = 1.4; // walking; flying defaults to 20
  double fps = 10;
  double heightM = 1.7;             // above ground where a waypoint gives none
  double minClearanceM = 1.0;       // never closer to the ground than this
  std::optional<glm::dvec3> target; // look at this point (local metres)
  double fovDeg = 70, pitchDeg = 0;
  int width = 960, height = 540;
  bool speedGiven = false, heightGiven = false; // by the path file (not defaults)
  // [walk] start: the moment of the first frame; the sun follows the path's
  // clock from there (none: the scene's own light throughout).
  std::optional<geo::UtcTime> start;
};

// TOML ([walk] and [[waypoints]] with lat/lon or x/y) or GPX (tracks, routes or
// waypoints through GDAL). Errors name the file and key.
WalkPath readWalkPath(const std::string& file, const SceneBundle& scene);

// One pose per frame along a centripetal Catmull-Rom spline through the
// waypoints: at constant speed (or the waypoints' times), clamped above the
// terrain, looking ahead along the path (or at the target / the given headings).
std::vector<CameraPose> walkPoses(const WalkPath& path, const SceneBundle& scene);

} // namespace macchia::bundle
