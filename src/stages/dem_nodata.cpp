#include "stages/dem_nodata.hpp"

#include "geo/terrain_params.hpp"
#include "geo/warp.hpp"
#include "stages/coast_fusion.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace macchia {

namespace {

// Per hole (8-connected component of non-data cells).
struct Hole {
  bool edge = false;               // touches the scene edge
  std::size_t rim = 0, lowRim = 0; // valid neighbours, and those at or below h_c
  std::size_t seaRim = 0;          // valid neighbours in the open sea
  std::size_t cells = 0, imaged = 0, water = 0;
  bool sea = false;
};

constexpr int kDc[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDr[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

// Image water per hole: the class map sampled at each hole cell's centre.
void countImageWater(const cv::Mat& labels, const geo::GridSpec& g, const Classification& c,
                     std::vector<Hole>& holes) {
  const geo::Grid<std::uint8_t>& cm = c.classMap;
  std::vector<bool> isWater;
  for (const auto& k : c.classes.classes)
    isWater.push_back(k.cover == classify::Cover::Water);
  for (int r = 0; r < g.height; ++r)
    for (int col = 0; col < g.width; ++col) {
      const int lab = labels.at<int>(r, col);
      if (lab == 0) continue;
      const std::uint8_t k = classify::classAtCell(cm, g, col, r);
      if (k == classify::kNoClass) continue;
      ++holes[lab].imaged;
      if (k < isWater.size() && isWater[k]) ++holes[lab].water;
    }
}

// The open sea so far: valid cells at or below sea level and holes already
// made sea, 8-connected, in areas that touch the scene edge or hold sea holes.
// Cells beyond the DEM count as open: they run off the map.
cv::Mat openSea(const geo::Grid<float>& z, const geo::Grid<std::uint8_t>& demCells,
                const cv::Mat& labels, const std::vector<Hole>& holes, double seaLevelM) {
  const int w = z.width(), h = z.height();
  cv::Mat low(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int lab = labels.at<int>(r, c);
      const bool isLow =
          lab ? holes[lab].sea : demCells(c, r) == kDemOutside || z(c, r) <= seaLevelM;
      low.at<std::uint8_t>(r, c) = isLow ? 255 : 0;
    }
  cv::Mat areas, stats, centroids;
  const int n = cv::connectedComponentsWithStats(low, areas, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> open(std::size_t(n), 0);
  for (int i = 1; i < n; ++i) {
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    open[i] = x0 == 0 || y0 == 0 || x0 + stats.at<int>(i, cv::CC_STAT_WIDTH) == w ||
              y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT) == h;
  }
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int lab = labels.at<int>(r, c);
      if (lab && holes[lab].sea) open[areas.at<int>(r, c)] = 1;
    }
  cv::Mat out(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      out.at<std::uint8_t>(r, c) = open[areas.at<int>(r, c)];
  return out;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * share);
  return buf;
}

} // namespace

std::vector<std::string> resolveDem(const DemOptions& o, Georeferenced& geo,
                                    const std::optional<Classification>& classes) {
  geo::Grid<float>& z = geo.elevationM;
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  if (geo.demCells.spec() != g) geo.demCells = geo::Grid<std::uint8_t>(g, kDemData);
  geo.demSea = geo::Grid<std::uint8_t>(g, 0);
  DemSummary& d = geo.dem;
  d.nodataSeaCells = d.nodataFilled = 0;
  std::vector<std::string> warnings;

  // Holes are the DEM's own nodata. Cells beyond its rectangle are no hole:
  // a strip of them can run along a whole edge and would join every hole there.
  // They are filled from their neighbours once the holes are decided, so they
  // continue the sea or the land beside them.
  auto outside = [&](int c, int r) { return geo.demCells(c, r) == kDemOutside; };
  cv::Mat holeMask(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      holeMask.at<std::uint8_t>(r, c) = std::isnan(z(c, r)) && !outside(c, r) ? 255 : 0;
  cv::Mat labels;
  std::vector<Hole> holes;
  if (cv::countNonZero(holeMask) > 0) {
    cv::Mat stats, centroids;
    const int n = cv::connectedComponentsWithStats(holeMask, labels, stats, centroids, 8, CV_32S);
    holes.resize(static_cast<std::size_t>(n));
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const int lab = labels.at<int>(r, c);
        if (lab == 0) continue;
        Hole& hole = holes[lab];
        ++hole.cells;
        if (c == 0 || r == 0 || c == w - 1 || r == h - 1) hole.edge = true;
        for (int k = 0; k < 8; ++k) {
          const int cc = c + kDc[k], rr = r + kDr[k];
          if (cc < 0 || rr < 0 || cc >= w || rr >= h) continue;
          if (outside(cc, rr)) hole.edge = true;
          if (std::isnan(z(cc, rr))) continue;
          ++hole.rim;
          hole.lowRim += z(cc, rr) <= o.coastHeightM;
        }
      }
    if (classes) countImageWater(labels, g, *classes, holes);

    auto imageSaysWater = [&](const Hole& hole) {
      return hole.imaged > 0 && double(hole.imaged) >= o.minImageShare * double(hole.cells) &&
             double(hole.water) >= o.waterShare * double(hole.imaged);
    };
    for (int i = 1; i < n; ++i) {
      Hole& hole = holes[i];
      switch (o.nodataIs) {
      case NodataIs::Sea:
        hole.sea = true;
        break;
      case NodataIs::Fill:
        break;
      case NodataIs::Auto:
        hole.sea = hole.edge && hole.rim > 0 && 2 * hole.lowRim >= hole.rim;
        if (hole.edge && imageSaysWater(hole)) hole.sea = true;
        break;
      }
    }
    if (o.nodataIs == NodataIs::Auto && classes) {
      // Interior holes the image calls water join the sea they touch.
      const cv::Mat open = openSea(z, geo.demCells, labels, holes, o.seaLevelM);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
          const int lab = labels.at<int>(r, c);
          if (lab == 0 || holes[lab].sea) continue;
          for (int k = 0; k < 8; ++k) {
            const int cc = c + kDc[k], rr = r + kDr[k];
            if (cc < 0 || rr < 0 || cc >= w || rr >= h || std::isnan(z(cc, rr))) continue;
            holes[lab].seaRim += open.at<std::uint8_t>(rr, cc);
          }
        }
      for (int i = 1; i < n; ++i)
        if (!holes[i].sea && holes[i].seaRim > 0 && imageSaysWater(holes[i])) holes[i].sea = true;
    }
  }

  const float floor = float(o.seaLevelM - kNodataSeaDepthM);
  bool anyFill = false;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if (!std::isnan(z(c, r))) continue;
      if (outside(c, r)) {
        anyFill = true;
        continue;
      }
      if (holes[labels.at<int>(r, c)].sea) {
        z(c, r) = floor;
        geo.demSea(c, r) = 1;
        ++d.nodataSeaCells;
      } else {
        ++d.nodataFilled, anyFill = true;
      }
    }
  if (anyFill) geo::fillHoles(z, (o.fileLabel + " dem").c_str());
  const std::size_t filled = d.nodataFilled + d.outsideCells;
  const double filledShare = double(filled) / double(g.cells());
  if (filledShare > kFillWarnShare)
    warnings.push_back(
        "dem: " + percent(filledShare) + " of the grid (" + std::to_string(filled) +
        " cells) had no DEM height and was filled as land by interpolation; if that is sea, set "
        "[dem] nodata_is = \"sea\" (or check [dem] nodata and the extent)");

  if (classes) {
    const CoastFusion f = fuseImageCoast(o, geo, *classes);
    d.fusedRaised = f.raised, d.fusedLowered = f.lowered, d.fusedEdge = f.edge;
  }
  d.minM = std::numeric_limits<double>::max();
  d.maxM = std::numeric_limits<double>::lowest();
  for (float v : z.values()) {
    d.minM = std::min(d.minM, double(v));
    d.maxM = std::max(d.maxM, double(v));
  }
  geo.terrain = geo::computeTerrainParams(z);
  geo::aspectToTrueNorth(geo.terrain.aspectDeg, geo.frame); // headings are from true north
  return warnings;
}

} // namespace macchia
