#pragma once
// How well a class map agrees with reference labels: the confusion matrix and
// what follows from it, at class and at cover-type level.
#include "classify/hsv_classes.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace macchia::classify {

struct Accuracy {
  std::string method;  // "spatial_cv" (trained) or "agreement" (HSV map vs labels)
  int folds = 0;       // spatial_cv only
  double blockM = 0.0; // spatial_cv only
  int classCount = 0;
  // confusion[ref * classCount + predicted]: reference labels in rows.
  std::vector<std::int64_t> confusion;
  std::int64_t samplesOutside = 0; // labels off the image or on nodata, not counted
  bool present() const { return classCount > 0; }
  std::int64_t samples() const;
  double overall() const;
};

// Rows and columns summed by cover type (kCoverCount x kCoverCount).
std::vector<std::int64_t> coverConfusion(const Accuracy& a, const ClassSet& classes);

// The same for only the cover types the class table uses, in cover order.
struct CoverConfusion {
  std::vector<std::string> names;
  std::vector<std::int64_t> confusion; // names.size() squared
  int count() const { return int(names.size()); }
};
CoverConfusion usedCoverConfusion(const Accuracy& a, const ClassSet& classes);
double overallOf(const std::vector<std::int64_t>& confusion, int n);
// Recall and precision of row/column k; NaN when nothing is in it.
double recallOf(const std::vector<std::int64_t>& confusion, int n, int k);
double precisionOf(const std::vector<std::int64_t>& confusion, int n, int k);

// Agreement of a finished class map with labelled pixels (the HSV method's
// accuracy: it is not trained on them).
struct LabelledPixel {
  std::size_t pixel = 0;
  int cls = 0;
};
Accuracy agreement(const std::vector<std::uint8_t>& classMap,
                   const std::vector<LabelledPixel>& labels, int classCount);

} // namespace macchia::classify
