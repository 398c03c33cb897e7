#pragma once
// Sizes checked before any work: a request that would need more memory than
// the machine has is an InputError naming the key that asked for it (exit 2),
// never a std::bad_alloc part-way through a build.
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace macchia {

// Physical memory of this machine in bytes (sysconf), or 0 when unknown.
std::size_t physicalMemoryBytes();

// What the scene's grids hold, roughly: the DEM grid's layers, the image,
// the splat maps, the grass grid (pipeline/build_estimate.hpp adds the plants).
struct MemoryPart {
  const char* key; // the scene key that sizes it
  double bytes;
  std::string what;
};
std::vector<MemoryPart> memoryParts(const Scene& scene, const GeorefPlan& plan);
double gridBytes(const Scene& scene, const GeorefPlan& plan);

// Throws InputError when the scene's grids, splat maps or grass grid would
// need more than `budgetBytes` (default: the machine's physical memory).
void checkSizes(const Scene& scene, const GeorefPlan& plan, std::size_t budgetBytes = 0);

} // namespace macchia
