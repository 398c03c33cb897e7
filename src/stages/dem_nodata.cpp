#include "stages/dem_nodata.hpp"

#include "geo/terrain_params.hpp"
#include "geo/warp.hpp"
#include "stages/coast_fusion.hpp"
#include "stages/dem_holes.hpp"
#include "stages/lakes.hpp"
#include "stages/osm_shore.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace macchia {

namespace {

constexpr int kDc[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDr[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

// Image water per hole: the class map sampled at each hole cell's centre.
HoleImageCounts countImageWater(const std::vector<std::int32_t>& labels, int count,
                                const geo::GridSpec& g, const Classification& c) {
  const geo::Grid<std::uint8_t>& cm = c.classMap;
  std::vector<bool> isWater;
  for (const auto& k : c.classes.classes)
    isWater.push_back(k.cover == classify::Cover::Water);
  HoleImageCounts out;
  out.imaged.assign(std::size_t(count) + 1, 0);
  out.water.assign(std::size_t(count) + 1, 0);
  for (int r = 0; r < g.height; ++r)
    for (int col = 0; col < g.width; ++col) {
      const std::int32_t lab = labels[std::size_t(r) * std::size_t(g.width) + std::size_t(col)];
      if (lab == 0) continue;
      const std::uint8_t k = classify::classAtCell(cm, g, col, r);
      if (k == classify::kNoClass) continue;
      ++out.imaged[std::size_t(lab)];
      if (k < isWater.size() && isWater[k]) ++out.water[std::size_t(lab)];
    }
  return out;
}

// The open sea so far: valid cells at or below sea level and holes already
// made sea, 8-connected, in areas that touch the scene edge or hold sea holes.
// Cells beyond the DEM count as open: they run off the map.
cv::Mat openSea(const geo::Grid<float>& z, const geo::Grid<std::uint8_t>& demCells,
                const std::vector<std::int32_t>& labels, const std::vector<HoleVerdict>& holes,
                double seaLevelM) {
  const int w = z.width(), h = z.height();
  auto lab = [&](int c, int r) { return labels[std::size_t(r) * std::size_t(w) + std::size_t(c)]; };
  cv::Mat low(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int l = lab(c, r);
      const bool isLow =
          l ? holes[std::size_t(l)].sea : demCells(c, r) == kDemOutside || z(c, r) <= seaLevelM;
      low.at<std::uint8_t>(r, c) = isLow ? 255 : 0;
    }
  cv::Mat areas, stats, centroids;
  const int n = cv::connectedComponentsWithStats(low, areas, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> open(std::size_t(n), 0);
  for (int i = 1; i < n; ++i) {
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    open[std::size_t(i)] = x0 == 0 || y0 == 0 || x0 + stats.at<int>(i, cv::CC_STAT_WIDTH) == w ||
                           y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT) == h;
  }
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int l = lab(c, r);
      if (l && holes[std::size_t(l)].sea) open[std::size_t(areas.at<int>(r, c))] = 1;
    }
  cv::Mat out(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      out.at<std::uint8_t>(r, c) = open[std::size_t(areas.at<int>(r, c))];
  return out;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * share);
  return buf;
}

} // namespace

std::vector<std::string> resolveDem(const DemOptions& o, Georeferenced& geo,
                                    const std::optional<Classification>& given) {
  // Classes from the terrain itself are no evidence of water: as if none.
  static const std::optional<Classification> none;
  const std::optional<Classification>& classes = given && given->fromTerrain ? none : given;
  geo::Grid<float>& z = geo.elevationM;
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  if (geo.demCells.spec() != g) geo.demCells = geo::Grid<std::uint8_t>(g, kDemData);
  geo.demSea = geo::Grid<std::uint8_t>(g, 0);
  DemSummary& d = geo.dem;
  d.nodataSeaCells = d.nodataFilled = 0;
  d.holes.clear();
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
  // The labels live in a vector of ours (OpenCV writes into it: same size and type).
  std::vector<std::int32_t> labels;
  std::vector<HoleVerdict> holes;
  if (cv::countNonZero(holeMask) > 0) {
    labels.assign(g.cells(), 0);
    cv::Mat labelMat(h, w, CV_32S, labels.data());
    const int n = cv::connectedComponents(holeMask, labelMat, 8, CV_32S) - 1;
    holeMask.release();
    std::optional<HoleImageCounts> image;
    if (classes) image = countImageWater(labels, n, g, *classes);
    holes = decideHoles(z, geo.demCells, labels, n, geo.frame, o, image);
    if (o.nodataIs == NodataIs::Auto && classes) {
      // Interior holes the image calls water join the sea they touch.
      const cv::Mat open = openSea(z, geo.demCells, labels, holes, o.seaLevelM);
      std::vector<std::size_t> seaRim(holes.size(), 0);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
          const std::int32_t lab = labels[std::size_t(r) * std::size_t(w) + std::size_t(c)];
          if (lab == 0 || holes[std::size_t(lab)].sea) continue;
          for (int k = 0; k < 8; ++k) {
            const int cc = c + kDc[k], rr = r + kDr[k];
            if (cc < 0 || rr < 0 || cc >= w || rr >= h || std::isnan(z(cc, rr))) continue;
            seaRim[std::size_t(lab)] += open.at<std::uint8_t>(rr, cc);
          }
        }
      for (std::size_t i = 1; i < holes.size(); ++i)
        if (!holes[i].sea && seaRim[i] > 0 && holes[i].imageWaterShare >= o.waterShare) {
          holes[i].sea = true;
          holes[i].reason = "the image calls it water, beside the sea";
        }
    }
    for (std::size_t i = 1; i < holes.size(); ++i)
      if (!holes[i].sure) warnings.push_back(unsureHoleWarning(holes[i]));
    d.holes.assign(holes.begin() + 1, holes.end());
    std::stable_sort(d.holes.begin(), d.holes.end(),
                     [](const HoleVerdict& a, const HoleVerdict& b) { return a.cells > b.cells; });
    if (d.holes.size() > kReportedHoles) d.holes.resize(kReportedHoles);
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
      if (holes[std::size_t(labels[std::size_t(r) * std::size_t(w) + std::size_t(c)])].sea) {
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
  applyOsmShore(o, geo); // the extract's coastline over the DEM's and the image's
  geo.lakes = findLakes(z, geo.demSea, o, classes, geo.frame, geo.osm ? &*geo.osm : nullptr);
  carveLakeBeds(z, geo.lakes);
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
