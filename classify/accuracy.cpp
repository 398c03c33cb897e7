#include "classify/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace macchia::classify {

std::int64_t Accuracy::samples() const {
  return std::accumulate(confusion.begin(), confusion.end(), std::int64_t(0));
}

double Accuracy::overall() const {
  return overallOf(confusion, classCount);
}

double overallOf(const std::vector<std::int64_t>& confusion, int n) {
  std::int64_t all = 0, right = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      all += confusion[std::size_t(i) * n + j];
      if (i == j) right += confusion[std::size_t(i) * n + j];
    }
  return all ? double(right) / double(all) : std::nan("");
}

double recallOf(const std::vector<std::int64_t>& confusion, int n, int k) {
  std::int64_t row = 0;
  for (int j = 0; j < n; ++j)
    row += confusion[std::size_t(k) * n + j];
  return row ? double(confusion[std::size_t(k) * n + k]) / double(row) : std::nan("");
}

double precisionOf(const std::vector<std::int64_t>& confusion, int n, int k) {
  std::int64_t col = 0;
  for (int i = 0; i < n; ++i)
    col += confusion[std::size_t(i) * n + k];
  return col ? double(confusion[std::size_t(k) * n + k]) / double(col) : std::nan("");
}

std::vector<std::int64_t> coverConfusion(const Accuracy& a, const ClassSet& classes) {
  std::vector<std::int64_t> out(std::size_t(kCoverCount) * kCoverCount, 0);
  const int n = a.classCount;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int ci = int(classes.classes[std::size_t(i)].cover);
      const int cj = int(classes.classes[std::size_t(j)].cover);
      out[std::size_t(ci) * kCoverCount + cj] += a.confusion[std::size_t(i) * n + j];
    }
  return out;
}

CoverConfusion usedCoverConfusion(const Accuracy& a, const ClassSet& classes) {
  const std::vector<std::int64_t> full = coverConfusion(a, classes);
  std::vector<int> used;
  for (int k = 0; k < kCoverCount; ++k)
    if (std::any_of(classes.classes.begin(), classes.classes.end(),
                    [k](const ClassDef& c) { return int(c.cover) == k; }))
      used.push_back(k);
  CoverConfusion out;
  for (int i : used) {
    out.names.emplace_back(coverName(Cover(i)));
    for (int j : used)
      out.confusion.push_back(full[std::size_t(i) * kCoverCount + std::size_t(j)]);
  }
  return out;
}

Accuracy agreement(const std::vector<std::uint8_t>& classMap,
                   const std::vector<LabelledPixel>& labels, int classCount) {
  Accuracy a;
  a.method = "agreement";
  a.classCount = classCount;
  a.confusion.assign(std::size_t(classCount) * classCount, 0);
  for (const LabelledPixel& l : labels) {
    const int p = classMap[l.pixel];
    if (p >= classCount) {
      ++a.samplesOutside;
      continue;
    }
    ++a.confusion[std::size_t(l.cls) * classCount + p];
  }
  return a;
}

} // namespace macchia::classify
