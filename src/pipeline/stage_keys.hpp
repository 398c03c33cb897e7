#pragma once
#include "scene/scene.hpp"

#include <cstdint>

namespace macchia {

// One key per stage: a hash of everything the stage reads — every field of its
// options (scene/scene_fields.hpp, defaults included), the content of its input
// files, the keys of the stages before it, and (through the georeference key)
// the code hash. Equal keys mean equal results.
struct StageKeys {
  std::uint64_t georeference = 0;
  std::uint64_t classify = 0;
  std::uint64_t dem = 0; // not cached itself: the key later stages chain from
  std::uint64_t coast = 0;
  std::uint64_t sky = 0;
  std::uint64_t texture = 0;
  std::uint64_t scatter = 0;
  std::uint64_t mesh = 0;
};

StageKeys stageKeys(const Scene& scene);

// Each stage's key from its options and the keys it depends on.
std::uint64_t georeferenceKey(const GeoreferenceOptions& o);
std::uint64_t classifyKey(const ClassifyOptions& o, std::uint64_t georeference);
std::uint64_t demKey(const DemOptions& o, std::uint64_t georeference, std::uint64_t classify);
std::uint64_t coastKey(const CoastOptions& o, std::uint64_t dem, std::uint64_t classify);
std::uint64_t textureKey(const TextureOptions& o, std::uint64_t dem, std::uint64_t classify,
                         std::uint64_t coast);
std::uint64_t scatterKey(const ScatterOptions& o, std::uint64_t dem, std::uint64_t classify,
                         std::uint64_t coast);
std::uint64_t meshKey(const MeshOptions& o, std::uint64_t dem, std::uint64_t coast);

} // namespace macchia
