#include "tiles/web_assets.hpp"

#include "geo/atmosphere.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/horizon.hpp"
#include "geo/solar.hpp"
#include "texturing/light_model.hpp"

#include <cmath>
#include <filesystem>
#include <glm/gtc/packing.hpp>

#ifndef MACCHIA_WEB_DIR
#error "MACCHIA_WEB_DIR (the page's sources) must be defined"
#endif
#ifndef MACCHIA_WEB_MODULES
#error "MACCHIA_WEB_MODULES (tools/web-viewer/node_modules) must be defined"
#endif

namespace macchia::tiles {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

json frameOnGlobe(const bundle::SceneBundle& scene, const geo::GlobePlacement& globe, int samples) {
  const geo::GridSpec& g = scene.grid;
  json pts = json::array();
  for (int j = 0; j < samples; ++j)
    for (int i = 0; i < samples; ++i) {
      const double x = g.xMinM + g.widthM() * i / (samples - 1);
      const double y = g.yMaxM - g.heightM() * j / (samples - 1);
      const auto p = globe.toEcef(x, y, 0.0);
      const auto a = globe.enuAt(x, y);
      pts.push_back({p[0], p[1], p[2], a.up[0], a.up[1], a.up[2], a.east[0], a.east[1], a.east[2]});
    }
  const auto o = globe.toEcef(0, 0, 0);
  const auto a = globe.enuAt(0, 0);
  return {{"origin_lat", scene.frame.originLat()},
          {"origin_lon", scene.frame.originLon()},
          {"crs", scene.frame.crsName()},
          {"grid",
           {{"x_min_m", g.xMinM},
            {"y_max_m", g.yMaxM},
            {"width_m", g.widthM()},
            {"height_m", g.heightM()},
            {"cells", {g.width, g.height}}}},
          {"sea_level_m", scene.seaLevelM},
          {"geoid_at_origin_m", globe.geoidM(0, 0)},
          {"world",
           {{"origin_ecef", {o[0], o[1], o[2]}},
            {"east", {a.east[0], a.east[1], a.east[2]}},
            {"north", {a.north[0], a.north[1], a.north[2]}},
            {"up", {a.up[0], a.up[1], a.up[2]}}}},
          {"samples", samples},
          {"points", pts}};
}

namespace {

void writeHalf(const std::string& path, const std::vector<float>& v) {
  std::vector<std::uint16_t> h(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    h[i] = glm::packHalf1x16(v[i]);
  geo::writeWholeFile(path, h.data(), h.size() * 2);
}

void appendRgba(std::vector<float>& out, const std::vector<std::array<float, 3>>& rgb) {
  for (const auto& c : rgb)
    out.insert(out.end(), {c[0], c[1], c[2], 1.0f});
}

// The renderer's camera-height ladder (render/renderer.cpp): 5 m steps to
// 250 m, then 2 % steps.
double onLadder(double h) {
  h = std::max(1.0, h);
  return h < 250 ? std::max(1.0, 5 * std::round(h / 5))
                 : 250 * std::pow(1.02, std::round(std::log(h / 250) / std::log(1.02)));
}

} // namespace

json writeLight(const bundle::SceneBundle& scene,
                const std::function<std::string(const std::string&)>& pathFor) {
  // The scene's own light (render::sceneLighting): its moment's sun, else a
  // Mediterranean summer afternoon.
  const double az = scene.sun ? scene.sun->azimuthDeg : 235.0,
               el = scene.sun ? scene.sun->elevationDeg : 47.0;
  const texturing::SunAndSky light = texturing::lightAt(el);
  const auto overhead = geo::sunTransmittance(90.0);
  const double sa = az * M_PI / 180, se = el * M_PI / 180;
  json j = {{"sun_azimuth_deg", az},
            {"sun_elevation_deg", el},
            {"visibility_m", scene.visibilityM},
            {"sun_dir", {std::sin(sa) * std::cos(se), std::cos(sa) * std::cos(se), std::sin(se)}},
            {"sun_colour", {light.sun[0], light.sun[1], light.sun[2]}},
            {"sky_ambient", {light.sky[0], light.sky[1], light.sky[2]}},
            {"exposure", texturing::exposureAt(el)},
            {"sun_scale",
             {M_PI * texturing::kSunColour[0] / overhead[0],
              M_PI * texturing::kSunColour[1] / overhead[1],
              M_PI * texturing::kSunColour[2] / overhead[2]}}};
  // The DEM-grid lookups, one half float per cell, rows north first.
  const auto& elev = scene.elevationM;
  const geo::Grid<std::uint8_t> seen = geo::sunVisibility(elev, az, el);
  std::vector<float> v;
  for (auto s : seen.values())
    v.push_back(s / 255.0f);
  writeHalf(pathFor("light/sun_seen.bin"), v);
  v.clear();
  for (std::size_t i = 0; i < elev.values().size(); ++i)
    v.push_back(scene.skyView.values().empty() ? 1.0f : scene.skyView.values()[i] / 255.0f);
  writeHalf(pathFor("light/sky_seen.bin"), v);
  v.clear();
  for (auto s : scene.shoreDistanceM.values())
    v.push_back(std::clamp(s, -60000.0f, 60000.0f)); // half floats end at 65504
  writeHalf(pathFor("light/shore.bin"), v);
  j["grids"] = {{"width", elev.width()},
                {"height", elev.height()},
                {"sun_seen", "light/sun_seen.bin"},
                {"sky_seen", "light/sky_seen.bin"},
                {"shore", "light/shore.bin"}};
  // The air at a ladder of camera heights; the page takes the nearest.
  const geo::Atmosphere air(scene.visibilityM);
  json tables = json::array();
  for (double h :
       {2.0, 10.0, 30.0, 80.0, 150.0, 250.0, 400.0, 600.0, 900.0, 1400.0, 2200.0, 3500.0, 6000.0}) {
    const double alt = onLadder(h);
    const geo::SkyTables t = geo::bakeSkyTables(air, alt, az, el);
    std::vector<float> data;
    appendRgba(data, t.sky);
    appendRgba(data, t.inscatter);
    appendRgba(data, t.transmittance);
    const std::string file = "light/air_" + std::to_string(int(std::lround(alt))) + ".bin";
    writeHalf(pathFor(file), data);
    tables.push_back({{"altitude_m", alt},
                      {"file", file},
                      {"sky", {t.skyU, t.skyV}},
                      {"air", {t.airU, t.airV, t.airW}},
                      {"max_distance_m", t.maxDistanceM}});
  }
  j["air"] = tables;
  return j;
}

json pathsJson(const std::vector<CameraPath>& paths) {
  json out = json::array();
  for (const auto& p : paths) {
    json poses = json::array();
    for (const auto& c : p.poses)
      poses.push_back(
          {c.position.x, c.position.y, c.position.z, c.headingDeg, c.pitchDeg, c.fovDeg});
    out.push_back({{"name", p.name}, {"fps", p.fps}, {"poses", poses}});
  }
  return out;
}

void copyViewer(const std::function<std::string(const std::string&)>& pathFor) {
  const fs::path web(MACCHIA_WEB_DIR), modules(MACCHIA_WEB_MODULES);
  auto copy = [&](const fs::path& from, const std::string& to) {
    std::error_code ec;
    if (!fs::is_regular_file(from, ec))
      throw InputError("export-tiles: " + from.string() +
                       " is missing: the page's renderer (three.js, 3d-tiles-renderer) is "
                       "installed by scripts/install-deps (npm ci in tools/web-viewer)");
    const std::string bytes = geo::readRegularFile(from.string(), 64u << 20, "viewer file");
    geo::writeWholeFile(pathFor(to), bytes.data(), bytes.size());
  };
  copy(web / "index.html", "index.html");
  copy(web / "viewer.js", "viewer.js");
  copy(web / "shaders.js", "shaders.js");
  const fs::path three = modules / "three";
  for (const char* f :
       {"build/three.module.js", "build/three.core.js", "LICENSE",
        "examples/jsm/loaders/GLTFLoader.js", "examples/jsm/utils/BufferGeometryUtils.js",
        "examples/jsm/utils/SkeletonUtils.js"})
    copy(three / f, std::string("lib/three/") + f);
  const fs::path tiles = modules / "3d-tiles-renderer";
  copy(tiles / "LICENSE", "lib/3d-tiles-renderer/LICENSE");
  std::error_code ec;
  std::vector<fs::path> builds;
  for (const auto& e : fs::directory_iterator(tiles / "build", ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".js" &&
        (name == "index.three.js" || name.rfind("renderer-", 0) == 0))
      builds.push_back(e.path());
  }
  if (builds.empty())
    copy(tiles / "build/index.three.js", "lib/3d-tiles-renderer/build/index.three.js");
  for (const auto& b : builds)
    copy(b, "lib/3d-tiles-renderer/build/" + b.filename().string());
}

} // namespace macchia::tiles
