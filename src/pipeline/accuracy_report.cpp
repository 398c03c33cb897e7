// report.json's "accuracy" (also `macchia classify --json`), apart from the
// rest of the report so the classify program links nothing else of it.
#include "pipeline/report.hpp"

#include <cmath>

namespace macchia {

namespace {
// Rounded as the rest of the report: stable and readable.
double r9(double v) {
  return std::round(v * 1e9) / 1e9;
}
} // namespace

namespace {

nlohmann::ordered_json shareOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(r9(v)) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json matrixJson(const std::vector<std::int64_t>& m, int n) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < n; ++i)
    rows.push_back(std::vector<std::int64_t>(m.begin() + std::ptrdiff_t(i) * n,
                                             m.begin() + std::ptrdiff_t(i + 1) * n));
  return rows;
}

nlohmann::ordered_json perRow(const std::vector<std::int64_t>& m, int n,
                              const std::vector<std::string>& names) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int k = 0; k < n; ++k) {
    std::int64_t row = 0;
    for (int c = 0; c < n; ++c)
      row += m[std::size_t(k) * n + c];
    j[names[std::size_t(k)]] = {{"samples", row},
                                {"recall", shareOrNull(classify::recallOf(m, n, k))},
                                {"precision", shareOrNull(classify::precisionOf(m, n, k))}};
  }
  return j;
}

} // namespace

nlohmann::ordered_json accuracyReport(const classify::Accuracy& a,
                                      const classify::ClassSet& classes) {
  std::vector<std::string> names;
  for (const auto& c : classes.classes)
    names.push_back(c.name);
  const classify::CoverConfusion cover = classify::usedCoverConfusion(a, classes);
  const int nc = cover.count();
  nlohmann::ordered_json j = {{"method", a.method}};
  if (a.method == "spatial_cv") {
    j["folds"] = a.folds;
    j["block_m"] = a.blockM;
  }
  j["samples"] = a.samples();
  j["samples_outside"] = a.samplesOutside;
  j["overall"] = shareOrNull(a.overall());
  j["overall_cover"] = shareOrNull(classify::overallOf(cover.confusion, nc));
  j["per_class"] = perRow(a.confusion, a.classCount, names);
  j["per_cover"] = perRow(cover.confusion, nc, cover.names);
  j["classes"] = names;
  j["confusion"] = matrixJson(a.confusion, a.classCount);
  j["covers"] = cover.names;
  j["cover_confusion"] = matrixJson(cover.confusion, nc);
  return j;
}

} // namespace macchia
