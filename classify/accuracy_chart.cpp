#include "classify/accuracy_chart.hpp"

#include "classify/preview.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace macchia::classify {

namespace {

const cv::Scalar kInk(20, 20, 20);

std::string percent(double v) {
  if (!std::isfinite(v)) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.0f", 100.0 * v);
  return b;
}

// One matrix at (x0, y0): reference in rows, map in columns, cells shaded by
// the row share; recall at the row end, precision under each column.
int drawMatrix(cv::Mat& m, int x0, int y0, const std::string& title,
               const std::vector<std::string>& names, const std::vector<std::int64_t>& conf) {
  const int n = int(names.size()), cell = 34, label = 150;
  cv::putText(m, title, {x0, y0}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
  const int top = y0 + 14 + 90;
  for (int j = 0; j < n; ++j) {
    // Column names written upwards.
    cv::Mat text(cell, 90, CV_8UC3, cv::Scalar(255, 255, 255)), rot;
    cv::putText(text, names[j].substr(0, 14), {2, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.38, kInk, 1,
                cv::LINE_AA);
    cv::rotate(text, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    rot.copyTo(m(cv::Rect(x0 + label + j * cell, top - 90, cell, 90)));
  }
  for (int i = 0; i < n; ++i) {
    std::int64_t row = 0;
    for (int j = 0; j < n; ++j)
      row += conf[std::size_t(i) * n + j];
    const int y = top + i * cell;
    cv::putText(m, names[i].substr(0, 20), {x0, y + 21}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1,
                cv::LINE_AA);
    for (int j = 0; j < n; ++j) {
      const std::int64_t v = conf[std::size_t(i) * n + j];
      const double share = row ? double(v) / double(row) : 0.0;
      const cv::Scalar fill =
          i == j ? cv::Scalar(255 - 160 * share, 255 - 60 * share, 255 - 160 * share)
                 : cv::Scalar(255 - 30 * share, 255 - 170 * share, 255 - 170 * share);
      const cv::Rect r(x0 + label + j * cell, y, cell, cell);
      cv::rectangle(m, r, fill, cv::FILLED);
      cv::rectangle(m, r, cv::Scalar(200, 200, 200), 1);
      if (v)
        cv::putText(m, std::to_string(v), {r.x + 4, r.y + 21}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk,
                    1, cv::LINE_AA);
    }
    cv::putText(m, percent(recallOf(conf, n, i)) + "%", {x0 + label + n * cell + 6, y + 21},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  }
  const int yb = top + n * cell;
  cv::putText(m, "precision %", {x0, yb + 21}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  for (int j = 0; j < n; ++j)
    cv::putText(m, percent(precisionOf(conf, n, j)), {x0 + label + j * cell + 4, yb + 21},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  cv::putText(m, "recall", {x0 + label + n * cell + 2, top - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              kInk, 1, cv::LINE_AA);
  return yb + cell + 10;
}

} // namespace

geo::Grid<geo::Rgb8> accuracyChart(const Accuracy& a, const ClassSet& classes) {
  const int n = a.classCount;
  std::vector<std::string> names;
  for (const auto& c : classes.classes)
    names.push_back(c.name);
  const CoverConfusion cover = usedCoverConfusion(a, classes);
  const int width = 150 + 34 * std::max(n, 1) + 70;
  const int height = 2 * (160 + 34 * (n + 1)) + 90;
  cv::Mat m(height, std::max(width, 640), CV_8UC3, cv::Scalar(255, 255, 255));
  char head[200];
  std::snprintf(head, sizeof head,
                "%s: %lld labelled pixels, overall %s%% (classes), %s%% (covers)",
                a.method == "spatial_cv" ? "spatial cross-validation" : "map vs labels",
                static_cast<long long>(a.samples()), percent(a.overall()).c_str(),
                percent(overallOf(cover.confusion, cover.count())).c_str());
  cv::putText(m, head, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1, cv::LINE_AA);
  if (a.method == "spatial_cv") {
    std::snprintf(head, sizeof head, "%d folds of %.0f m blocks; rows: reference, columns: map",
                  a.folds, a.blockM);
    cv::putText(m, head, {8, 40}, cv::FONT_HERSHEY_SIMPLEX, 0.42, kInk, 1, cv::LINE_AA);
  }
  const int y = drawMatrix(m, 8, 70, "classes", names, a.confusion);
  const int bottom = drawMatrix(m, 8, y + 10, "cover types", cover.names, cover.confusion);
  // Drawn in RGB order, as every preview; cut below the last matrix.
  return gridFromMat(m(cv::Rect(0, 0, m.cols, std::min(m.rows, bottom))).clone());
}

} // namespace macchia::classify
