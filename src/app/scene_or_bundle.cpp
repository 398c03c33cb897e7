#include "app/scene_or_bundle.hpp"

#include "cache/hasher.hpp"
#include "geo/error.hpp"
#include "pipeline/build.hpp"
#include "scene/scene.hpp"

namespace macchia::app {

std::filesystem::path bundleFor(const std::string& sceneOrDir) {
  namespace fs = std::filesystem;
  if (fs::is_directory(sceneOrDir)) return sceneOrDir;
  if (!fs::exists(sceneOrDir)) throw InputError("no scene file or bundle at " + sceneOrDir);
  const Scene scene = loadScene(sceneOrDir);
  BuildOptions options;
  options.cache = cache::StageCache::defaultLocation();
  // One bundle per scene file, refreshed by every build (cached stages are reused).
  const fs::path base =
      options.cache.enabled() ? options.cache.dir() : fs::temp_directory_path() / "macchia";
  const fs::path dir = base / "bundles" /
                       cache::hex(cache::Hasher().str(fs::absolute(sceneOrDir).string()).digest());
  buildScene(scene, dir, options);
  return dir;
}

} // namespace macchia::app
