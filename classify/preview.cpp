#include "classify/preview.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

namespace macchia::classify {

namespace {
cv::Mat toMat(const geo::Grid<geo::Rgb8>& g, const geo::Grid<std::uint8_t>* valid) {
  cv::Mat m(g.height(), g.width(), CV_8UC3);
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      const geo::Rgb8 v = g(c, r);
      const bool ok = !valid || (*valid)(c, r);
      m.at<cv::Vec3b>(r, c) = ok ? cv::Vec3b(v.r, v.g, v.b) : cv::Vec3b(0, 0, 0);
    }
  return m;
}

const cv::Scalar kInk(30, 30, 30), kPaper(245, 245, 240);
} // namespace

geo::Grid<geo::Rgb8> classPreview(const geo::Grid<std::uint8_t>& classMap, const ClassSet& set,
                                  const std::vector<double>& fractions, int scale) {
  // Drawn straight into the grid it returns (an OpenCV header over its
  // pixels): a large map is never copied, which on an 8192^2 image was a
  // gigabyte of intermediate pictures.
  static_assert(sizeof(geo::Rgb8) == 3);
  const int W = classMap.width() * scale, H = classMap.height() * scale;
  const int rowH = 22, legendW = 300;
  const int h = std::max(H, int(set.classes.size()) * rowH + 40);
  geo::Grid<geo::Rgb8> out(geo::GridSpec{W + legendW, h, 0, double(h), 1.0});
  cv::Mat canvas(h, W + legendW, CV_8UC3, out.values().data());
  // Each class's colour by lookup, rows in parallel (the map can be 67 MP);
  // the legend's paper only where the map does not reach.
  std::array<geo::Rgb8, 256> colourOf{};
  for (std::size_t k = 0; k < set.classes.size() && k < kNoClass; ++k)
    colourOf[k] = {set.classes[k].colour[0], set.classes[k].colour[1], set.classes[k].colour[2]};
  const geo::Rgb8 paper{std::uint8_t(kPaper[0]), std::uint8_t(kPaper[1]), std::uint8_t(kPaper[2])};
  tbb::parallel_for(0, h, [&](int y) {
    geo::Rgb8* row = out.row(y);
    const int r = y / scale;
    int x = 0;
    if (r < classMap.height()) {
      const std::uint8_t* cls = classMap.row(r);
      for (; x < W; ++x)
        row[x] = colourOf[cls[x / scale]];
    }
    std::fill(row + x, row + W + legendW, paper);
  });
  const int x0 = W + 12;
  cv::putText(canvas, "class  (cover)  share", {x0, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1,
              cv::LINE_AA);
  for (std::size_t k = 0; k < set.classes.size(); ++k) {
    const int y = 32 + int(k) * rowH;
    const auto& col = set.classes[k].colour;
    cv::rectangle(canvas, cv::Rect(x0, y, 16, 16), cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
    cv::rectangle(canvas, cv::Rect(x0, y, 16, 16), kInk, 1);
    char text[160];
    std::snprintf(text, sizeof text, "%s (%s) %.1f%%", set.classes[k].name.c_str(),
                  std::string(coverName(set.classes[k].cover)).c_str(),
                  k < fractions.size() ? 100.0 * fractions[k] : 0.0);
    cv::putText(canvas, text, {x0 + 24, y + 13}, cv::FONT_HERSHEY_SIMPLEX, 0.42, kInk, 1,
                cv::LINE_AA);
  }
  return out;
}

geo::Grid<geo::Rgb8> sideBySide(const geo::Grid<geo::Rgb8>& left, const std::string& leftCaption,
                                const geo::Grid<geo::Rgb8>& right, const std::string& rightCaption,
                                const geo::Grid<std::uint8_t>* valid, int scale) {
  cv::Mat a, b;
  cv::resize(toMat(left, valid), a, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::resize(toMat(right, valid), b, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const int top = 28, gap = 8;
  cv::Mat canvas(a.rows + top, a.cols + gap + b.cols, CV_8UC3, kPaper);
  a.copyTo(canvas(cv::Rect(0, top, a.cols, a.rows)));
  b.copyTo(canvas(cv::Rect(a.cols + gap, top, b.cols, b.rows)));
  cv::putText(canvas, leftCaption, {6, 19}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
  cv::putText(canvas, rightCaption, {a.cols + gap + 6, 19}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1,
              cv::LINE_AA);
  return gridFromMat(canvas);
}

namespace {

void drawRings(cv::Mat& m, const geo::GridSpec& spec, const std::vector<geo::RegionPolygon>& land,
               int scale) {
  const int shift = 4; // sub-pixel precision of cv::polylines
  auto px = [&](const geo::LocalXY& p) {
    return cv::Point(int(std::lround((p.x - spec.xMinM) / spec.cellM * scale * (1 << shift))),
                     int(std::lround((spec.yMaxM - p.y) / spec.cellM * scale * (1 << shift))));
  };
  auto draw = [&](const geo::Ring& ring) {
    const std::size_t n = ring.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const geo::LocalXY& a = ring.points[i];
      const geo::LocalXY& b = ring.points[(i + 1) % n];
      const bool edge = geo::onGridEdge(spec, a, b);
      cv::line(m, px(a), px(b), edge ? cv::Scalar(160, 160, 160) : cv::Scalar(255, 40, 40),
               edge ? 1 : 2, cv::LINE_AA, shift);
    }
  };
  for (const auto& p : land) {
    draw(p.outer);
    for (const auto& h : p.holes)
      draw(h);
  }
}

geo::Grid<geo::Rgb8> drawShorelineScaled(cv::Mat m, const geo::GridSpec& spec,
                                         const std::vector<geo::RegionPolygon>& land, int scale) {
  cv::resize(cv::Mat(m), m, cv::Size(), scale, scale, cv::INTER_NEAREST);
  drawRings(m, spec, land, scale);
  return gridFromMat(m);
}

} // namespace

geo::Grid<geo::Rgb8> drawShoreline(const geo::Grid<geo::Rgb8>& picture, const geo::GridSpec& spec,
                                   const std::vector<geo::RegionPolygon>& land, int scale) {
  if (scale != 1) return drawShorelineScaled(toMat(picture, nullptr), spec, land, scale);
  geo::Grid<geo::Rgb8> canvas = picture;
  return drawShoreline(std::move(canvas), spec, land, 1);
}

geo::Grid<geo::Rgb8> drawShoreline(geo::Grid<geo::Rgb8>&& picture, const geo::GridSpec& spec,
                                   const std::vector<geo::RegionPolygon>& land, int scale) {
  if (scale != 1) return drawShorelineScaled(toMat(picture, nullptr), spec, land, scale);
  // An OpenCV header over the picture's own pixels (RGB, as toMat copies them).
  cv::Mat m(picture.height(), picture.width(), CV_8UC3, picture.values().data());
  drawRings(m, spec, land, 1);
  return std::move(picture);
}

geo::Grid<geo::Rgb8> gridFromMat(const cv::Mat& m) {
  geo::Grid<geo::Rgb8> g(geo::GridSpec{m.cols, m.rows, 0, double(m.rows), 1.0});
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const cv::Vec3b v = m.at<cv::Vec3b>(r, c);
      g(c, r) = {v[0], v[1], v[2]};
    }
  return g;
}

} // namespace macchia::classify
