#pragma once
#include "scene/scene.hpp"

#include <cstdint>

namespace macchia {

// One key per stage: a hash of everything the stage reads — its scene keys
// (defaults included), the content of its input files, and the keys of the
// stages before it. Equal keys mean equal results.
struct StageKeys {
  std::uint64_t georeference = 0;
  std::uint64_t classify = 0;
  std::uint64_t coast = 0;
  std::uint64_t texture = 0;
  std::uint64_t scatter = 0;
  std::uint64_t mesh = 0;
};

StageKeys stageKeys(const Scene& scene);

} // namespace macchia
