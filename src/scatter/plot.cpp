#include "scatter/plot.hpp"

#include "classify/preview.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <set>

namespace macchia::scatter {

namespace {

cv::Mat ground(const PlotWindow& w, const geo::Grid<std::uint8_t>& sea) {
  cv::Mat m(w.pixels, w.pixels, CV_8UC3, cv::Scalar(238, 236, 226));
  const double mpp = w.sizeM / w.pixels;
  const auto& s = sea.spec();
  for (int r = 0; r < w.pixels; ++r)
    for (int c = 0; c < w.pixels; ++c) {
      const double x = w.x0 + (c + 0.5) * mpp, y = w.y1 - (r + 0.5) * mpp;
      const int sc = int(std::floor(s.colOf(x) + 0.5)), sr = int(std::floor(s.rowOf(y) + 0.5));
      if (sc < 0 || sr < 0 || sc >= s.width || sr >= s.height || sea(sc, sr))
        m.at<cv::Vec3b>(r, c) = cv::Vec3b(170, 200, 230);
    }
  return m;
}

cv::Point toPx(const PlotWindow& w, double x, double y, int shift) {
  const double s = w.pixels / w.sizeM * (1 << shift);
  return {int(std::lround((x - w.x0) * s)), int(std::lround((w.y1 - y) * s))};
}

void legend(cv::Mat& m, const std::vector<SpeciesDef>& species, const std::set<int>& used,
            const char* title) {
  const cv::Scalar ink(30, 30, 30);
  int y = 22;
  cv::rectangle(m, cv::Rect(0, 0, m.cols, 30), cv::Scalar(250, 250, 246), cv::FILLED);
  cv::putText(m, title, {8, y}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  const int rows = int(used.size());
  const int top = m.rows - 8 - rows * 18;
  cv::rectangle(m, cv::Rect(0, top - 6, 280, rows * 18 + 14), cv::Scalar(250, 250, 246),
                cv::FILLED);
  int i = 0;
  for (int s : used) {
    const auto& c = species[std::size_t(s)].colour;
    const int yy = top + i++ * 18;
    cv::circle(m, {14, yy + 6}, 6, cv::Scalar(c[0], c[1], c[2]), cv::FILLED, cv::LINE_AA);
    cv::putText(m, species[std::size_t(s)].name, {26, yy + 11}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink,
                1, cv::LINE_AA);
  }
}

} // namespace

geo::Grid<geo::Rgb8> plotPlants(const PlotWindow& w, const std::vector<Plant>& plants,
                                const std::vector<SpeciesDef>& species,
                                const geo::Grid<std::uint8_t>& sea, const char* title) {
  cv::Mat m = ground(w, sea);
  const int shift = 3;
  const double scale = w.pixels / w.sizeM * (1 << shift);
  std::set<int> used;
  for (const Plant& p : plants) {
    if (p.x < w.x0 - 10 || p.x > w.x0 + w.sizeM + 10 || p.y > w.y1 + 10 ||
        p.y < w.y1 - w.sizeM - 10)
      continue;
    const auto& c = species[p.species].colour;
    const int r = std::max(1, int(std::lround(p.radiusM * scale)));
    cv::circle(m, toPx(w, p.x, p.y, shift), r, cv::Scalar(c[0], c[1], c[2]), cv::FILLED,
               cv::LINE_AA, shift);
    cv::circle(m, toPx(w, p.x, p.y, shift), r, cv::Scalar(c[0] * 0.6, c[1] * 0.6, c[2] * 0.6), 1,
               cv::LINE_AA, shift);
    used.insert(p.species);
  }
  legend(m, species, used, title);
  return classify::gridFromMat(m);
}

geo::Grid<geo::Rgb8> plotGrass(const PlotWindow& w, const GrassField& grass, double cellM,
                               const std::vector<SpeciesDef>& species,
                               const geo::Grid<std::uint8_t>& sea, const char* title) {
  cv::Mat m = ground(w, sea);
  const int shift = 3;
  const int r = std::max(1, int(std::lround(0.35 * cellM * w.pixels / w.sizeM * (1 << shift))));
  std::set<int> used;
  for (int reg = 0; reg < grass.regions.count(); ++reg) {
    const int rc = reg % grass.regions.cols, rr = reg / grass.regions.cols;
    const double rx = grass.regions.x0(rc), ry = grass.regions.y1(rr);
    if (rx > w.x0 + w.sizeM || rx + grass.regions.regionM < w.x0 || ry < w.y1 - w.sizeM ||
        ry - grass.regions.regionM > w.y1)
      continue;
    for (const GrassInstance& g : grass.perRegion[std::size_t(reg)]) {
      const auto p = grass.position(reg, g);
      const int s = grass.speciesOf(g);
      if (s < 0) continue;
      const auto& c = species[std::size_t(s)].colour;
      cv::circle(m, toPx(w, p[0], p[1], shift), r, cv::Scalar(c[0], c[1], c[2]), cv::FILLED,
                 cv::LINE_AA, shift);
      used.insert(s);
    }
  }
  legend(m, species, used, title);
  return classify::gridFromMat(m);
}

} // namespace macchia::scatter
