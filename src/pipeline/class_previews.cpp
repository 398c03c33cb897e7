#include "pipeline/class_previews.hpp"

#include "classify/accuracy_chart.hpp"
#include "classify/preview.hpp"
#include "io/png_file.hpp"

#include <algorithm>

namespace macchia {

namespace {
void writeRgb(const std::string& path, const geo::Grid<geo::Rgb8>& g) {
  // Straight from the grid's pixels (Rgb8 is packed RGB): no copy of a large map.
  static_assert(sizeof(geo::Rgb8) == 3);
  io::writePng(path, g.width(), g.height(), 3,
               reinterpret_cast<const std::uint8_t*>(g.values().data()));
}
} // namespace

int previewScale(const geo::GridSpec& s) {
  return std::max(1, 600 / std::max(s.width, s.height));
}

void writeClassPreview(const std::string& path, const Classification& c) {
  writeRgb(path, classify::classPreview(c.classMap, c.classes, c.fractions,
                                        previewScale(c.classMap.spec())));
}

void writeAccuracyPreview(const std::string& path, const Classification& c) {
  writeRgb(path, classify::accuracyChart(c.accuracy, c.classes));
}

} // namespace macchia
