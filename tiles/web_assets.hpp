#pragma once
// What the tileset's page needs besides the tiles (DIR/macchia.json and
// DIR/light/): where the local frame lies on the globe, the scene's light as
// the renderer computes it — the sun, its colour, the sky's ambient light,
// the exposure, and the sky and aerial-perspective tables (geo::SkyTables)
// at a ladder of camera heights — and the DEM-grid lookups the renderer's
// shaders sample (the sun seen, the sky seen, the shore distance), so that
// the page lights the island as `macchia render` does.
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "geo/globe.hpp"

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace macchia::tiles {

struct CameraPath {
  std::string name;
  double fps = 10;
  std::vector<bundle::CameraPose> poses;
};

// The frame on the globe: a grid of `samples` x `samples` points over the
// DEM grid with their ECEF position at sea level, up and east (the page
// interpolates a local camera's place and axes in it), and the page's world
// frame (east-north-up at the local origin).
nlohmann::ordered_json frameOnGlobe(const bundle::SceneBundle& scene,
                                    const geo::GlobePlacement& globe, int samples = 33);

// The light: writes light/*.bin (little-endian half floats) through
// `pathFor` and returns their description.
nlohmann::ordered_json writeLight(const bundle::SceneBundle& scene,
                                  const std::function<std::string(const std::string&)>& pathFor);

// Camera paths: local poses per frame (x, y, z, heading, pitch, fov).
nlohmann::ordered_json pathsJson(const std::vector<CameraPath>& paths);

// Copies the page (index.html, viewer.js) and its renderer (three.js and
// 3d-tiles-renderer, as installed by scripts/install-deps) into DIR.
// Throws InputError naming what is missing.
void copyViewer(const std::function<std::string(const std::string&)>& pathFor);

} // namespace macchia::tiles
