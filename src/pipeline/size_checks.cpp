#include "pipeline/size_checks.hpp"

#include "geo/error.hpp"
#include "stages/texturing.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace macchia {

namespace {

// Bytes a build holds per unit, measured roughly on the sample (peak RSS over
// its sizes) and rounded up: the DEM grid's layers (height, slope, aspect,
// masks, shore distance, class influence, mesh input), an image pixel (RGB,
// corrected copy, class map, smoothed class weights), a splat texel (weights
// and RGBA maps), a grass candidate (its instance and the grass files).
constexpr double kPerDemCell = 96.0;
constexpr double kPerImagePixel = 24.0;
constexpr double kPerImageClass = 4.0;
constexpr double kPerSplatTexel = 8.0;
constexpr double kPerTexture = 4.0;
constexpr double kPerGrassCandidate = 12.0;

std::string gib(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f GiB", bytes / double(1ull << 30));
  return b;
}

} // namespace

std::size_t physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || size <= 0) return 0;
  return std::size_t(pages) * std::size_t(size);
}

std::vector<MemoryPart> memoryParts(const Scene& scene, const GeorefPlan& plan) {
  std::vector<MemoryPart> parts;
  const geo::GridSpec& g = plan.demGrid;
  parts.push_back(
      {"frame.cell_m", double(g.cells()) * kPerDemCell,
       "a " + std::to_string(g.width) + " x " + std::to_string(g.height) + " DEM grid"});
  if (plan.imageGrid) {
    const double perPixel =
        kPerImagePixel + kPerImageClass * double(scene.classify.classes.classes.size());
    parts.push_back({"limits.max_image_pixels", double(plan.imageGrid->cells()) * perPixel,
                     "a " + std::to_string(plan.imageGrid->width) + " x " +
                         std::to_string(plan.imageGrid->height) + " image"});
  }
  if (!scene.texturing.textures.empty()) {
    const geo::GridSpec s = splatGrid(scene.texturing.cellM, g);
    const double per = kPerSplatTexel + kPerTexture * double(scene.texturing.textures.size());
    parts.push_back({"texturing.cell_m", double(s.cells()) * per,
                     "splat maps of " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                         " texels"});
  }
  bool grass = false;
  for (const SpeciesSpec& sp : scene.scatter.species)
    grass = grass || !sp.def.highCover();
  if (grass) {
    const double cells =
        g.widthM() / scene.scatter.grassCellM * g.heightM() / scene.scatter.grassCellM;
    parts.push_back({"scatter.grass_cell_m", cells * kPerGrassCandidate,
                     "a grass grid of " + shownNumber(cells) + " candidates"});
  }
  return parts;
}

double gridBytes(const Scene& scene, const GeorefPlan& plan) {
  double total = 0;
  for (const MemoryPart& p : memoryParts(scene, plan))
    total += p.bytes;
  return total;
}

void checkSizes(const Scene& scene, const GeorefPlan& plan, std::size_t budgetBytes) {
  if (budgetBytes == 0) budgetBytes = physicalMemoryBytes();
  if (budgetBytes == 0) return;
  const double budget = double(budgetBytes);
  const std::string file = scene.file.filename().string();
  const std::vector<MemoryPart> parts = memoryParts(scene, plan);
  double total = 0;
  for (const MemoryPart& p : parts)
    total += p.bytes;
  if (total <= budget) return;
  const MemoryPart& worst =
      *std::max_element(parts.begin(), parts.end(),
                        [](const MemoryPart& a, const MemoryPart& b) { return a.bytes < b.bytes; });
  throw InputError(file + " " + worst.key + ": the build would need about " + gib(total) +
                   " of memory (" + worst.what + " alone needs " + gib(worst.bytes) +
                   "), more than this machine's " + gib(budget) + "; raise " + worst.key +
                   " or narrow frame.extent_lonlat");
}

} // namespace macchia
