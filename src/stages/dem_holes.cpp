#include "stages/dem_holes.hpp"

#include "stages/georeference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia {

namespace {

constexpr int kDc[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDr[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

// The auto rule's thresholds (dem_holes.hpp says what each measures).
constexpr double kLowRimShare = 0.5;     // most of the rim at or below h_c: a low shore
constexpr double kLargeGridShare = 0.02; // a large hole holds this share of the rectangle...
constexpr double kLargeFrameShare = 0.1; // ... or this share of its border
constexpr double kLowRank = 0.1;         // the rim's low part among the lowest tenth of the land
constexpr double kRises = 0.65;          // the land rises away from this share of the rim
constexpr double kInlandM = 250.0;       // how far inland "rises" looks
constexpr double kRiseM = 0.5;           // higher by more than this
constexpr double kRimPercentile = 0.05;  // the rim's "lowest part"
constexpr double kVeryLargeGridShare = 0.1, kVeryLargeFrameShare = 0.25; // sure with one sign
constexpr double kSurfaceM = 1.0;  // a rim lower than this under sea level is no shore
constexpr double kNearSeaM = 20.0; // a rim within this above h_c is near the sea's height

// A hole this large (of the rectangle) whose verdict is unsure is named in a warning.
constexpr double kWarnGridShare = 0.002;

struct Acc {
  std::size_t cells = 0, border = 0, rim = 0, lowRim = 0, risesSeen = 0, rises = 0;
  double sumC = 0, sumR = 0;
  unsigned sides = 0; // 1 north, 2 south, 4 east, 8 west
  std::vector<float> rimZ;
};

std::string sideNames(unsigned s) {
  std::string out;
  for (const auto& [bit, name] :
       {std::pair{1u, "north"}, {2u, "south"}, {4u, "east"}, {8u, "west"}})
    if (s & bit) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

void decide(HoleVerdict& h, const DemOptions& o, double cellAreaM2) {
  switch (o.nodataIs) {
  case NodataIs::Sea:
    h.sea = true, h.reason = "nodata_is = \"sea\"";
    return;
  case NodataIs::Fill:
    h.sea = false, h.reason = "nodata_is = \"fill\"";
    return;
  case NodataIs::Auto:
    break;
  }
  const bool imageWater = h.imageWaterShare >= o.waterShare;
  const bool imageLand = h.imageWaterShare >= 0 && !imageWater;
  if (h.edges.empty()) {
    // Interior holes: voids, unless the image calls them water (dem_nodata
    // then makes them sea where they touch the sea).
    h.sea = false, h.reason = "inside the DEM";
    return;
  }
  if (imageWater) {
    h.sea = true, h.reason = "the image calls it water";
    return;
  }
  if (double(h.cells) * cellAreaM2 < o.minAreaM2) {
    // Sea smaller than sea.min_area_m2 would merge into the land anyway.
    h.sea = false, h.reason = "smaller than sea.min_area_m2";
    return;
  }
  if (h.rimLowM < o.seaLevelM - kSurfaceM) {
    // The sea's shore stands above its surface: a hole whose rim dips below
    // it is a depression or a lake the DEM left out.
    h.sea = false, h.reason = "its rim dips below sea.sea_level_m";
    return;
  }
  const bool lowShore = h.lowRimShare >= kLowRimShare;
  const bool large = h.gridShare >= kLargeGridShare || h.frameShare >= kLargeFrameShare;
  const bool veryLarge = h.gridShare >= kVeryLargeGridShare || h.frameShare >= kVeryLargeFrameShare;
  const bool low = h.belowRimShare <= kLowRank;
  const bool rises = h.risesShare >= kRises;
  if (lowShore) {
    h.sea = true, h.reason = "most of its rim lies at or below sea.coast_height_m";
    // A compact hole on a low plain could be either.
    h.sure = large || low || rises;
  } else if (large && low) {
    h.sea = true;
    h.reason = rises ? "large, its rim among the lowest land, the land rising away from it"
                     : "large, its rim among the lowest land";
    // Sure with both signs where the rim is near the sea's height, or when
    // very large; a mid-sized hole between high rims may as well be a void.
    h.sure = (rises && h.rimLowM <= o.coastHeightM + kNearSeaM) || veryLarge;
  } else if (veryLarge && rises) {
    h.sea = true, h.sure = false;
    h.reason = "very large, the land rising away from it, but its rim high";
  } else {
    h.sea = false;
    h.reason = large ? "its rim high" : "compact, its rim high or the ground running on across it";
    // Unsure when a large hole shows a sign of the sea, or a compact one both.
    h.sure = large ? !rises : !(low && rises);
  }
  // The image, where it covers the hole and calls it land, does not overrule
  // the DEM (glint and turbid water fool it) but makes the verdict unsure.
  if (imageLand && h.sea) h.sure = false, h.reason += "; the image calls it land";
}

} // namespace

std::vector<HoleVerdict> decideHoles(const geo::Grid<float>& z,
                                     const geo::Grid<std::uint8_t>& demCells,
                                     const std::vector<std::int32_t>& labels, int count,
                                     const geo::LocalFrame& frame, const DemOptions& o,
                                     const std::optional<HoleImageCounts>& image) {
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  auto at = [&](int c, int r) { return std::size_t(r) * std::size_t(w) + std::size_t(c); };
  auto outside = [&](int c, int r) { return demCells(c, r) == kDemOutside; };
  auto valid = [&](int c, int r) { return !outside(c, r) && !std::isnan(z(c, r)); };
  std::vector<Acc> acc(std::size_t(std::max(count, 0)) + 1);

  // The DEM's rectangle and its border (cells on the grid edge or beside
  // cells beyond the DEM), and every hole cell's share of them.
  std::size_t rectCells = 0, borderCells = 0;
  std::vector<float> sample; // valid heights, every `stride`-th, for ranks
  std::size_t validCells = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if (outside(c, r)) continue;
      ++rectCells;
      // Which edges of the rectangle the cell lies on (beyond it: the grid's
      // edge or cells outside the DEM).
      unsigned sides = 0;
      if (r == 0 || outside(c, r - 1)) sides |= 1u;
      if (r == h - 1 || outside(c, r + 1)) sides |= 2u;
      if (c == w - 1 || outside(c + 1, r)) sides |= 4u;
      if (c == 0 || outside(c - 1, r)) sides |= 8u;
      borderCells += sides != 0;
      const std::int32_t lab = labels[at(c, r)];
      if (lab > 0) {
        Acc& a = acc[std::size_t(lab)];
        ++a.cells;
        a.sumC += c, a.sumR += r;
        a.sides |= sides;
        a.border += sides != 0;
      } else if (!std::isnan(z(c, r))) {
        ++validCells;
      }
    }
  const std::size_t stride = std::max<std::size_t>(1, validCells >> 20);
  {
    std::size_t i = 0;
    for (const float v : z.values())
      if (!std::isnan(v) && i++ % stride == 0) sample.push_back(v);
    std::sort(sample.begin(), sample.end());
  }

  // The rim: valid cells beside a hole. "Rises": from each rim cell, step
  // kInlandM away from the hole (the direction from the hole cells around it)
  // and compare the ground there.
  const int inland = std::clamp(int(std::lround(kInlandM / g.cellM)), 3, 50);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if (!valid(c, r)) continue;
      std::int32_t seen[8];
      int nSeen = 0;
      for (int k = 0; k < 8; ++k) {
        const int cc = c + kDc[k], rr = r + kDr[k];
        if (cc < 0 || rr < 0 || cc >= w || rr >= h) continue;
        const std::int32_t lab = labels[at(cc, rr)];
        if (lab > 0 && std::find(seen, seen + nSeen, lab) == seen + nSeen) seen[nSeen++] = lab;
      }
      const float zc = z(c, r);
      for (int i = 0; i < nSeen; ++i) {
        Acc& a = acc[std::size_t(seen[i])];
        ++a.rim;
        a.lowRim += zc <= o.coastHeightM;
        a.rimZ.push_back(zc);
        double nx = 0, ny = 0;
        for (int dr = -2; dr <= 2; ++dr)
          for (int dc = -2; dc <= 2; ++dc) {
            const int cc = c + dc, rr = r + dr;
            if ((dc == 0 && dr == 0) || cc < 0 || rr < 0 || cc >= w || rr >= h) continue;
            if (labels[at(cc, rr)] != seen[i]) continue;
            const double d2 = double(dc * dc + dr * dr);
            nx -= dc / d2, ny -= dr / d2;
          }
        const double len = std::hypot(nx, ny);
        if (len < 1e-9) continue;
        const int sc = c + int(std::lround(nx / len * inland)),
                  sr = r + int(std::lround(ny / len * inland));
        if (sc < 0 || sr < 0 || sc >= w || sr >= h || !valid(sc, sr)) continue;
        ++a.risesSeen;
        a.rises += z(sc, sr) > zc + kRiseM;
      }
    }

  const double cellAreaM2 = g.cellM * g.cellM;
  std::vector<HoleVerdict> out(acc.size());
  for (std::size_t i = 1; i < acc.size(); ++i) {
    Acc& a = acc[i];
    HoleVerdict& v = out[i];
    v.cells = a.cells;
    v.areaKm2 = double(a.cells) * cellAreaM2 / 1e6;
    if (a.cells)
      v.centre = frame.toLonLat(g.xMinM + (a.sumC / double(a.cells) + 0.5) * g.cellM,
                                g.yMaxM - (a.sumR / double(a.cells) + 0.5) * g.cellM);
    v.edges = sideNames(a.sides);
    v.gridShare = rectCells ? double(a.cells) / double(rectCells) : 0.0;
    v.frameShare = borderCells ? double(a.border) / double(borderCells) : 0.0;
    v.rimCells = a.rim;
    v.lowRimShare = a.rim ? double(a.lowRim) / double(a.rim) : 0.0;
    if (!a.rimZ.empty()) {
      auto nth = a.rimZ.begin() + std::ptrdiff_t(kRimPercentile * double(a.rimZ.size() - 1));
      std::nth_element(a.rimZ.begin(), nth, a.rimZ.end());
      v.rimLowM = *nth;
      v.belowRimShare =
          sample.empty()
              ? 0.0
              : double(std::lower_bound(sample.begin(), sample.end(), *nth) - sample.begin()) /
                    double(sample.size());
    } else {
      v.belowRimShare = 1.0; // no rim at all (a DEM of nodata): nothing says sea
    }
    v.risesShare = a.risesSeen ? double(a.rises) / double(a.risesSeen) : 0.0;
    a.rimZ = {};
    if (image && i < image->imaged.size() && image->imaged[i] > 0 &&
        double(image->imaged[i]) >= o.minImageShare * double(a.cells))
      v.imageWaterShare = double(image->water[i]) / double(image->imaged[i]);
    decide(v, o, cellAreaM2);
    if (!v.sure && v.gridShare < kWarnGridShare) v.sure = true; // too small to matter
  }
  return out;
}

std::string unsureHoleWarning(const HoleVerdict& h) {
  char buf[640];
  std::snprintf(
      buf, sizeof buf,
      "dem: a hole of %zu cells (%.3g km², %.1f %% of the DEM) at %.5f°%c %.5f°%c, "
      "touching the scene's %s %s, was %s (%s; rim %.0f %% at or below "
      "sea.coast_height_m, its low part at %.1f m); set [dem] nodata_is = \"%s\" if it is %s",
      h.cells, h.areaKm2, 100.0 * h.gridShare, std::abs(h.centre.lat),
      h.centre.lat >= 0 ? 'N' : 'S', std::abs(h.centre.lon), h.centre.lon >= 0 ? 'E' : 'W',
      h.edges.c_str(), h.edges.find(',') == std::string::npos ? "edge" : "edges",
      h.sea ? "taken as sea" : "filled as land", h.reason.c_str(), 100.0 * h.lowRimShare, h.rimLowM,
      h.sea ? "fill" : "sea",
      h.sea ? "a void on land (every hole is then filled)" : "sea (every hole is then sea)");
  return buf;
}

} // namespace macchia
