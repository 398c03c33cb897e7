#pragma once
// The class map's pictures, written as PNG through libpng only (the build's
// outputs and `macchia classify`, whose small program links no OpenImageIO).
#include "stages/classification.hpp"

#include <string>

namespace macchia {

// Previews of small scenes are scaled up so they can be read.
int previewScale(const geo::GridSpec& s);
// The class map PNG with its legend.
void writeClassPreview(const std::string& path, const Classification& c);
// The confusion matrices of c.accuracy (classes_accuracy.png).
void writeAccuracyPreview(const std::string& path, const Classification& c);

} // namespace macchia
