#pragma once
// Golden-image comparison: max and mean channel difference plus the share of
// pixels differing by more than a threshold. On failure the actual image and
// a diff image are written beside the test's scratch folder. Set
// MACCHIA_UPDATE_GOLDENS=1 to (re)write the goldens instead (then review them).
#include "io/image_file.hpp"

#include <filesystem>
#include <string>

namespace macchia::test {

struct CompareLimits {
  int maxDiff = 64;        // any channel of any pixel
  double meanDiff = 1.5;   // mean over all channels
  int pixelThreshold = 24; // a pixel "fails" above this
  double failingFraction = 0.01;
};

// Returns "" when the image matches the golden, else what differed.
std::string compareToGolden(const io::Image8& actual, const std::string& goldenName,
                            const CompareLimits& limits = {});

} // namespace macchia::test
