#include "scatter/crop_rows.hpp"

#include "geo/noise.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

namespace macchia::scatter {

namespace {
double unitHash(std::uint64_t seed, double x, double y, std::uint64_t salt) {
  const auto q = [](double v) { return std::uint64_t(std::int64_t(std::llround(v * 100.0))); };
  const std::uint64_t h = geo::mix64(seed ^ geo::mix64(q(x) * 0x9E3779B97F4A7C15ull ^ q(y)) ^ salt);
  return double(h >> 11) / double(1ull << 53);
}
} // namespace

CropRowsResult placeCropRows(std::vector<Plant>& plants, const geo::Grid<std::uint8_t>& classMap,
                             const std::vector<bool>& isCrops, const std::vector<CropRows>& crops,
                             const std::vector<SpeciesDef>& species, std::uint64_t seed) {
  CropRowsResult out;
  const geo::GridSpec& g = classMap.spec();
  auto pixel = [&](double x, double y, int& c, int& r) {
    c = int(std::floor((x - g.xMinM) / g.cellM));
    r = int(std::floor((g.yMaxM - y) / g.cellM));
    return c >= 0 && r >= 0 && c < g.width && r < g.height;
  };
  const std::size_t before = plants.size();
  std::erase_if(plants, [&](const Plant& p) {
    int c, r;
    if (!pixel(p.x, p.y, c, r)) return false;
    const std::uint8_t k = classMap(c, r);
    return k < isCrops.size() && isCrops[k];
  });
  out.cleared = before - plants.size();
  for (const CropRows& crop : crops) {
    CropRowStats st;
    st.classIndex = crop.classIndex;
    if (crop.species < 0 || std::size_t(crop.species) >= species.size()) {
      out.perClass.push_back(st);
      continue;
    }
    const SpeciesDef& def = species[std::size_t(crop.species)];
    cv::Mat mask(g.height, g.width, CV_8U, cv::Scalar(0));
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c)
        if (classMap(c, r) == crop.classIndex) mask.at<std::uint8_t>(r, c) = 1;
    cv::Mat labels;
    const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
    std::vector<std::vector<cv::Point2f>> pts(std::size_t(std::max(0, n)));
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c)
        if (const int l = labels.at<int>(r, c); l > 0)
          pts[std::size_t(l)].emplace_back(float(g.centreX(c) - g.xMinM),
                                           float(g.centreY(r) - g.yMaxM));
    for (int l = 1; l < n; ++l) {
      const auto& p = pts[std::size_t(l)];
      if (p.size() < 2) continue;
      ++st.fields;
      const cv::RotatedRect box = cv::minAreaRect(p);
      const bool wide = box.size.width >= box.size.height;
      const double theta = (box.angle + (wide ? 0.0 : 90.0)) * M_PI / 180.0;
      const double ux = std::cos(theta), uy = std::sin(theta), vx = -uy, vy = ux;
      const double cx = g.xMinM + box.center.x, cy = g.yMaxM + box.center.y;
      // Half the field's length and depth, to the pixels' outer edges.
      const double halfL = 0.5 * std::max(box.size.width, box.size.height) + g.cellM,
                   halfD = 0.5 * std::min(box.size.width, box.size.height) + g.cellM;
      const int rows = std::max(1, int(std::floor(2 * halfD / crop.rowM)));
      const int along = std::max(1, int(std::floor(2 * halfL / crop.spacingM)));
      for (int i = 0; i < rows; ++i) {
        const double b = -0.5 * (rows - 1) * crop.rowM + i * crop.rowM;
        bool any = false;
        for (int j = 0; j < along; ++j) {
          const double a = -0.5 * (along - 1) * crop.spacingM + j * crop.spacingM;
          const double x = cx + a * ux + b * vx, y = cy + a * uy + b * vy;
          int c, r;
          if (!pixel(x, y, c, r) || labels.at<int>(r, c) != l) continue;
          Plant q;
          q.x = float(x), q.y = float(y);
          q.species = std::uint16_t(crop.species);
          q.radiusM = float(def.radiusM);
          q.heightM = float(def.heightMinM + (def.heightMaxM - def.heightMinM) *
                                                 unitHash(seed, x, y, 0x524f5753 /* ROWS */));
          q.age = std::uint8_t(std::clamp(def.maturityAge + 1, 1, 250));
          q.rotation = std::uint8_t(unitHash(seed, x, y, 0x54555246) * 256.0);
          plants.push_back(q);
          ++st.plants;
          any = true;
        }
        st.rows += any;
      }
    }
    out.perClass.push_back(st);
  }
  return out;
}

} // namespace macchia::scatter
