#include "bundle/walk_path.hpp"

#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "io/toml_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

namespace macchia::bundle {

namespace fs = std::filesystem;

namespace {

WalkPath readGpx(const std::string& file, const SceneBundle& scene) {
  geo::initGdal();
  static const char* const kGpxOnly[] = {"GPX", nullptr}; // no other vector driver for a path
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(file.c_str(), GDAL_OF_VECTOR, kGpxOnly));
  if (!ds) throw InputError("walk: GDAL cannot read " + file + " as GPX");
  WalkPath p;
  for (const char* layerName : {"track_points", "route_points", "waypoints"}) {
    OGRLayer* layer = ds->GetLayerByName(layerName);
    if (!layer) continue;
    for (auto& f : *layer) {
      const OGRPoint* pt = f->GetGeometryRef() ? f->GetGeometryRef()->toPoint() : nullptr;
      if (!pt) continue;
      const double lat = pt->getY(), lon = pt->getX();
      if (!(std::abs(lat) <= 90 && std::abs(lon) <= 180))
        throw InputError("walk: " + file + " " + layerName + " " +
                         std::to_string(p.waypoints.size() + 1) + ": lat/lon out of range");
      const geo::LocalXY xy = scene.frame.toLocal(lat, lon);
      if (!scene.grid.contains(xy.x, xy.y))
        throw InputError("walk: " + file + " " + layerName + " " +
                         std::to_string(p.waypoints.size() + 1) + " (lat " + std::to_string(lat) +
                         ", lon " + std::to_string(lon) + ") is outside the scene");
      p.waypoints.push_back({xy.x, xy.y, {}, {}, {}});
    }
    if (!p.waypoints.empty()) break;
  }
  if (p.waypoints.size() < 2)
    throw InputError("walk: " + file + " holds fewer than two track, route or way points");
  return p;
}

// Centripetal Catmull-Rom through p0..p3, t in [0, 1] between p1 and p2.
glm::dvec2 catmullRom(glm::dvec2 p0, glm::dvec2 p1, glm::dvec2 p2, glm::dvec2 p3, double t) {
  auto knot = [](glm::dvec2 a, glm::dvec2 b, double k) {
    return k + std::pow(std::max(glm::length(b - a), 1e-6), 0.5);
  };
  const double t0 = 0, t1 = knot(p0, p1, t0), t2 = knot(p1, p2, t1), t3 = knot(p2, p3, t2);
  const double u = t1 + (t2 - t1) * t;
  const glm::dvec2 a1 = (t1 - u) / (t1 - t0) * p0 + (u - t0) / (t1 - t0) * p1;
  const glm::dvec2 a2 = (t2 - u) / (t2 - t1) * p1 + (u - t1) / (t2 - t1) * p2;
  const glm::dvec2 a3 = (t3 - u) / (t3 - t2) * p2 + (u - t2) / (t3 - t2) * p3;
  const glm::dvec2 b1 = (t2 - u) / (t2 - t0) * a1 + (u - t0) / (t2 - t0) * a2;
  const glm::dvec2 b2 = (t3 - u) / (t3 - t1) * a2 + (u - t1) / (t3 - t1) * a3;
  return (t2 - u) / (t2 - t1) * b1 + (u - t1) / (t2 - t1) * b2;
}

} // namespace

WalkPath readWalkPath(const std::string& file, const SceneBundle& scene) {
  if (!fs::exists(file)) throw InputError("walk: path file not found: " + file);
  const std::string ext = fs::path(file).extension().string();
  if (ext == ".gpx" || ext == ".GPX") return readGpx(file, scene);
  const toml::table root = io::parseTomlFile(file);
  io::TomlTable top(root, "", std::make_shared<const std::string>(file));
  WalkPath p;
  if (auto t = top.optTable("walk")) {
    p.fly = t->choice("mode", {"walk", "fly"}, "walk") == "fly";
    p.speedGiven = t->has("speed_mps");
    p.heightGiven = t->has("height_m");
    p.speedMps = t->number("speed_mps", p.fly ? 20.0 : 1.4);
    t->requirePositive("speed_mps", p.speedMps);
    p.fps = t->number("fps", p.fps);
    t->requireRange("fps", p.fps, 0.1, 120);
    p.heightM = t->number("height_m", p.fly ? 60.0 : 1.7);
    t->requirePositive("height_m", p.heightM);
    p.fovDeg = t->number("fov", p.fovDeg);
    t->requireRange("fov", p.fovDeg, 1, 179);
    p.pitchDeg = t->number("pitch", p.pitchDeg);
    t->requireRange("pitch", p.pitchDeg, -89, 89);
    if (auto target = t->optNumbers("target_lonlat", 2)) {
      const geo::LocalXY xy = scene.frame.toLocal((*target)[1], (*target)[0]);
      p.target = glm::dvec3(xy.x, xy.y, scene.surface().groundM(xy.x, xy.y) + 2.0);
    }
    if (auto start = t->optString("start")) {
      try {
        p.start = geo::parseIsoTime(*start, "start");
      } catch (const InputError&) {
        t->fail("start", "expected an ISO 8601 date and time with its zone, e.g. "
                         "\"2020-06-05T17:30+03:00\"");
      }
    }
    if (auto size = t->optString("size")) {
      if (std::sscanf(size->c_str(), "%dx%d", &p.width, &p.height) != 2 || p.width < 8 ||
          p.height < 8)
        t->fail("size", "expected WxH");
    }
    t->finish();
  }
  for (auto& w : top.tables("waypoints")) {
    Waypoint wp;
    if (w.has("lat") || w.has("lon")) {
      const double lat = w.number("lat"), lon = w.number("lon");
      const geo::LocalXY xy = scene.frame.toLocal(lat, lon);
      wp.x = xy.x, wp.y = xy.y;
    } else {
      wp.x = w.number("x");
      wp.y = w.number("y");
    }
    if (!scene.grid.contains(wp.x, wp.y))
      w.fail(w.has("lat") ? "lat" : "x", "this waypoint is outside the scene");
    wp.aglM = w.optNumber("height_m");
    wp.headingDeg = w.optNumber("heading");
    wp.timeS = w.optNumber("time_s");
    w.finish();
    p.waypoints.push_back(wp);
  }
  top.finish();
  if (p.waypoints.size() < 2) throw InputError(file + ": a walk needs at least two [[waypoints]]");
  // Times: on every waypoint or on none, increasing.
  const auto timed = std::count_if(p.waypoints.begin(), p.waypoints.end(),
                                   [](const Waypoint& w) { return w.timeS.has_value(); });
  if (timed != 0 && timed != long(p.waypoints.size()))
    throw InputError(file + ": time_s must be given on every waypoint or on none");
  for (std::size_t i = 1; timed && i < p.waypoints.size(); ++i)
    if (!(*p.waypoints[i].timeS > *p.waypoints[i - 1].timeS))
      throw InputError(file + ": waypoint " + std::to_string(i + 1) +
                       ": time_s must be later than the waypoint before");
  return p;
}

std::vector<CameraPose> walkPoses(const WalkPath& path, const SceneBundle& scene) {
  const auto& wp = path.waypoints;
  const std::size_t n = wp.size();
  auto pt = [&](long i) {
    i = std::clamp<long>(i, 0, long(n) - 1);
    return glm::dvec2(wp[std::size_t(i)].x, wp[std::size_t(i)].y);
  };
  // Dense samples of the spline with their arc length.
  struct Sample {
    glm::dvec2 p;
    double s, seg; // arc length; segment index + fraction
  };
  std::vector<Sample> samples;
  double s = 0;
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (int k = 0; k < 64; ++k) {
      const double t = k / 64.0;
      const glm::dvec2 q =
          catmullRom(pt(long(i) - 1), pt(long(i)), pt(long(i) + 1), pt(long(i) + 2), t);
      if (!samples.empty()) s += glm::length(q - samples.back().p);
      samples.push_back({q, s, double(i) + t});
    }
  s += glm::length(pt(long(n) - 1) - samples.back().p);
  samples.push_back({pt(long(n) - 1), s, double(n - 1)});
  const double total = s;
  // Time at each waypoint: given, or at constant speed.
  std::vector<double> wpTime(n), wpArc(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto it = std::lower_bound(samples.begin(), samples.end(), double(i),
                               [](const Sample& a, double v) { return a.seg < v; });
    wpArc[i] = it == samples.end() ? total : it->s;
    wpTime[i] = wp[i].timeS.value_or(wpArc[i] / path.speedMps);
  }
  const double duration = wpTime.back() - wpTime.front();
  // A day of video at 12 fps: more is a mistake (a waypoint's time, a pace),
  // not a walkthrough, and would run for days.
  constexpr double kMaxFrames = 1'000'000;
  if (!(duration * path.fps < kMaxFrames))
    throw InputError("walk: the path would take " + shownNumber(duration) + " s at " +
                     shownNumber(path.fps) + " fps, over " + shownNumber(kMaxFrames) +
                     " frames; raise --speed, lower --fps or check the waypoints' times");
  const std::size_t frames =
      std::max<std::size_t>(2, std::size_t(std::floor(duration * path.fps)) + 1);
  auto at = [&](double arc) {
    arc = std::clamp(arc, 0.0, total);
    auto it = std::lower_bound(samples.begin(), samples.end(), arc,
                               [](const Sample& a, double v) { return a.s < v; });
    if (it == samples.begin()) return *it;
    const Sample& b = *it;
    const Sample& a = *(it - 1);
    const double f = (arc - a.s) / std::max(b.s - a.s, 1e-9);
    return Sample{a.p + (b.p - a.p) * f, arc, a.seg + (b.seg - a.seg) * f};
  };
  auto ground = [&](glm::dvec2 q) { return scene.surface().groundM(q.x, q.y); };
  auto heightAt = [&](double seg) { // interpolated waypoint heights
    const std::size_t i = std::min<std::size_t>(std::size_t(seg), n - 1),
                      j = std::min(i + 1, n - 1);
    const double f = seg - double(i);
    const double a = wp[i].aglM.value_or(path.heightM), b = wp[j].aglM.value_or(path.heightM);
    return a + (b - a) * f;
  };
  // The ground under the path, smoothed so that a flight does not bob over every
  // 30 m cell, yet never below the ground: the mean over +-L of the max over +-L
  // is >= the ground at the centre (every window of the mean holds the centre).
  const double L = path.fly ? 120.0 : 0.0, ds = path.fly ? 5.0 : 1.0;
  const std::size_t m = std::size_t(std::ceil(total / ds)) + 1;
  std::vector<double> g(m), gmax(m), gsmooth(m);
  for (std::size_t i = 0; i < m; ++i)
    g[i] = ground(at(double(i) * ds).p);
  const long r = long(std::lround(L / ds));
  auto window = [&](long i, const std::vector<double>& v, bool takeMax) {
    double acc = takeMax ? -1e300 : 0;
    long count = 0;
    for (long k = std::max(0L, i - r); k <= std::min(long(m) - 1, i + r); ++k, ++count)
      acc = takeMax ? std::max(acc, v[std::size_t(k)]) : acc + v[std::size_t(k)];
    return takeMax ? acc : acc / double(count);
  };
  for (std::size_t i = 0; i < m; ++i)
    gmax[i] = window(long(i), g, true);
  for (std::size_t i = 0; i < m; ++i)
    gsmooth[i] = window(long(i), gmax, false);
  auto groundAlong = [&](double arc, glm::dvec2 q) {
    const double u = std::clamp(arc / ds, 0.0, double(m - 1));
    const std::size_t i = std::min(std::size_t(u), m - 1), j = std::min(i + 1, m - 1);
    const double smooth = gsmooth[i] + (gsmooth[j] - gsmooth[i]) * (u - double(i));
    // Linear interpolation between samples could still cut under a sharp crest.
    return std::max(smooth, ground(q));
  };
  auto eye = [&](double arc) {
    const Sample q = at(arc);
    return glm::dvec3(q.p, groundAlong(arc, q.p) + std::max(heightAt(q.seg), path.minClearanceM));
  };
  std::vector<CameraPose> poses;
  const double lookAhead = path.fly ? 80.0 : 8.0;
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = wpTime.front() + duration * double(f) / double(frames - 1);
    // Arc length at this time, piecewise linear in the waypoints' times.
    std::size_t i = 0;
    while (i + 2 < n && t > wpTime[i + 1])
      ++i;
    const double span = std::max(wpTime[i + 1] - wpTime[i], 1e-9);
    const double arc =
        wpArc[i] + (wpArc[i + 1] - wpArc[i]) * std::clamp((t - wpTime[i]) / span, 0.0, 1.0);
    CameraPose p;
    p.position = eye(arc);
    p.fovDeg = path.fovDeg;
    glm::dvec3 look = path.target ? *path.target : eye(arc + lookAhead);
    if (!path.target &&
        arc + lookAhead > total) { // the last metres: keep looking the way the path ends
      const glm::dvec3 back = eye(total - lookAhead);
      look = p.position + (eye(total) - back);
    }
    const glm::dvec3 d = look - p.position;
    // A heading from the frame's grid direction to true north.
    const double gridAz = std::atan2(d.x, d.y) * 180 / M_PI;
    p.headingDeg = gridAz + scene.frame.gridNorthToTrueDeg(p.position.x, p.position.y);
    p.pitchDeg = path.target ? std::atan2(d.z, glm::length(glm::dvec2(d))) * 180 / M_PI
                             : path.pitchDeg +
                                   0.5 * std::atan2(d.z, glm::length(glm::dvec2(d))) * 180 / M_PI;
    const Sample q = at(arc);
    const std::size_t wi = std::size_t(std::floor(q.seg + 0.5));
    if (wi < n && wp[wi].headingDeg && std::abs(q.seg - double(wi)) < 0.5)
      p.headingDeg = *wp[wi].headingDeg;
    poses.push_back(p);
  }
  return poses;
}

} // namespace macchia::bundle
