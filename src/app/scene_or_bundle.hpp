#pragma once
#include <filesystem>
#include <string>

namespace macchia::app {

// A DIR bundle as given, or a scene file built through the stage cache into a
// bundle under the cache (stages already built are reused).
std::filesystem::path bundleFor(const std::string& sceneOrDir);

} // namespace macchia::app
