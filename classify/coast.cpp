#include "classify/coast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace macchia::classify {

namespace {

// Connected areas of `mask` (8-connected) smaller than minCells flip to the
// other side, so the mask and the traced rings agree.
void dropSmallAreas(cv::Mat& mask, std::uint8_t value, int minCells) {
  cv::Mat m = (mask == value), labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> flip(std::size_t(n), 0);
  bool any = false;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) < minCells) flip[i] = 1, any = true;
  if (!any) return;
  for (int r = 0; r < mask.rows; ++r) {
    const int* lab = labels.ptr<int>(r);
    std::uint8_t* p = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c)
      if (flip[lab[c]]) p[c] = std::uint8_t(1 - value);
  }
}

// The sea before clean-up: each connected area at or below sea level is sea
// when the image says it is water (where the image covers enough of it),
// else when it touches the scene edge and lies at the sea's surface;
// `knownSea` cells make their area sea. Its own function so that the labels
// (4 bytes a cell) are freed on return.
//
// "At the sea's surface": elevation models made from the air (SRTM,
// Copernicus GLO-30, ASTER) write open water as one flat level, so the real
// sea is mostly cells within kSurfaceM below sea_level_m. A low area on the
// scene edge that is not (the Jordan rift south of the Sea of Galilee, 200 m
// down, in the sample's two SRTM tiles) is a dry depression that runs on past
// the edge. Only when the DEM shows no flat sea at all, as a topo-bathymetric
// model's sloping sea floor does, is every low area on the edge sea.
cv::Mat seaOfLowAreas(const geo::Grid<float>& z, const std::optional<ImageWater>& image,
                      const SeaSettings& s, const geo::Grid<std::uint8_t>* knownSea,
                      const LakeCells& lakes) {
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  const bool hasLakes = lakes.ids && lakes.ids->spec() == g;
  cv::Mat low(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      low.at<std::uint8_t>(r, c) =
          z(c, r) <= s.seaLevelM && !(hasLakes && (*lakes.ids)(c, r)) ? 255 : 0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(low, labels, stats, centroids, 8, CV_32S);

  // Per low area: cells at the sea's surface, cells with image data, water
  // cells among them.
  constexpr double kSurfaceM = 1.0;
  std::vector<std::size_t> surface(std::size_t(n), 0), imaged(std::size_t(n), 0),
      water(std::size_t(n), 0);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      surface[std::size_t(labels.at<int>(r, c))] += z(c, r) >= s.seaLevelM - kSurfaceM;
  if (image && image->classMap) {
    const geo::Grid<std::uint8_t>& cm = *image->classMap;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const int lab = labels.at<int>(r, c);
        if (lab == 0) continue;
        const std::uint8_t k = classAtCell(cm, g, c, r);
        if (k == kNoClass) continue;
        ++imaged[lab];
        if (k < image->isWater.size() && image->isWater[k]) ++water[lab];
      }
  }
  std::vector<std::uint8_t> onEdge(std::size_t(n), 0), flat(std::size_t(n), 0);
  bool flatSea = false;
  for (int i = 1; i < n; ++i) {
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    onEdge[i] = x0 == 0 || y0 == 0 || x0 + stats.at<int>(i, cv::CC_STAT_WIDTH) == w ||
                y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT) == h;
    flat[i] = 2 * surface[i] >= std::size_t(stats.at<int>(i, cv::CC_STAT_AREA));
    flatSea = flatSea || (onEdge[i] && flat[i]);
  }
  std::vector<std::uint8_t> isSea(std::size_t(n), 0);
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (imaged[i] >= s.minImageShare * area)
      isSea[i] = water[i] >= s.waterShare * double(imaged[i]);
    else
      isSea[i] = onEdge[i] && (flat[i] || !flatSea);
  }
  if (knownSea && knownSea->spec() == g)
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        if ((*knownSea)(c, r)) isSea[labels.at<int>(r, c)] = 1;
  cv::Mat sea(h, w, CV_8U);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      sea.at<std::uint8_t>(r, c) = isSea[labels.at<int>(r, c)];
  return sea;
}

// Near the shore (within kExactCells) the signed distance is to the traced
// shoreline itself, not to the cells of the other side: the water's edge the
// renderer draws (this grid's bilinear zero) then follows the sub-pixel coast
// instead of the cells' staircase. The sign stays the sea mask's. Segments
// along the scene edge are no shore.
constexpr int kExactCells = 3;

void exactShoreDistance(const std::vector<geo::RegionPolygon>& land, geo::Grid<float>& dist) {
  const geo::GridSpec& g = dist.spec();
  const int w = g.width, h = g.height;
  const double reach = kExactCells * g.cellM;
  // The band's cells (no farther from the other side's cells than a segment
  // can reach) carry their distance transform plus kUntouched until a segment
  // gives them an exact distance: no second grid.
  constexpr float kUntouched = 1e7f;
  const float band = float(reach + 1.5 * g.cellM);
  for (float& d : dist.values())
    if (std::abs(d) <= band) d = d < 0 ? d - kUntouched : d + kUntouched;
  auto segment = [&](const geo::LocalXY& a, const geo::LocalXY& b) {
    if (geo::onGridEdge(g, a, b)) return;
    const int c0 = std::max(0, int(std::floor(g.colOf(std::min(a.x, b.x) - reach)))),
              c1 = std::min(w - 1, int(std::ceil(g.colOf(std::max(a.x, b.x) + reach))));
    const int r0 = std::max(0, int(std::floor(g.rowOf(std::max(a.y, b.y) + reach)))),
              r1 = std::min(h - 1, int(std::ceil(g.rowOf(std::min(a.y, b.y) - reach))));
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        float& v = dist(c, r);
        const float m = std::abs(v);
        if (m < kUntouched && m > reach) continue; // outside the band
        const double px = g.centreX(c) - a.x, py = g.centreY(r) - a.y;
        const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        const float d = float(std::hypot(px - t * dx, py - t * dy));
        if (d > reach) continue;
        const float now = m >= kUntouched ? std::numeric_limits<float>::infinity() : m;
        if (d < now) v = v < 0 ? -d : d;
      }
  };
  auto ring = [&](const geo::Ring& ring) {
    const std::size_t n = ring.points.size();
    for (std::size_t i = 0; i < n; ++i)
      segment(ring.points[i], ring.points[(i + 1) % n]);
  };
  for (const geo::RegionPolygon& p : land) {
    ring(p.outer);
    for (const geo::Ring& hole : p.holes)
      ring(hole);
  }
  for (float& d : dist.values()) // no segment came near: the transform's distance again
    if (std::abs(d) >= kUntouched) d = d < 0 ? d + kUntouched : d - kUntouched;
}

// Each lake's shore: the level of its water on the DEM, lake cells kept just
// below it and the rest just above (as the sea's), traced on the lake's
// bounding box and a cell round it. Also the lake ids and the water mask.
void traceLakes(const geo::Grid<float>& z, const LakeCells& lakes, Coast& out) {
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  out.lakeIds = *lakes.ids;
  out.water = out.sea;
  const std::size_t n = lakes.levelsM.size();
  std::vector<int> c0(n, w), c1(n, -1), r0(n, h), r1(n, -1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (const std::uint16_t id = out.lakeIds(c, r); id && id <= n) {
        out.water(c, r) = 1;
        const std::size_t k = id - 1u;
        c0[k] = std::min(c0[k], c), c1[k] = std::max(c1[k], c);
        r0[k] = std::min(r0[k], r), r1[k] = std::max(r1[k], r);
      }
  out.lakes.resize(n);
  const float eps = 1e-3f;
  for (std::size_t k = 0; k < n; ++k) {
    LakeShore& lake = out.lakes[k];
    lake.levelM = lakes.levelsM[k];
    if (c1[k] < 0) continue;
    const int x0 = std::max(0, c0[k] - 1), y0 = std::max(0, r0[k] - 1);
    const int x1 = std::min(w - 1, c1[k] + 1), y1 = std::min(h - 1, r1[k] + 1);
    const geo::GridSpec sub{x1 - x0 + 1, y1 - y0 + 1, g.xMinM + x0 * g.cellM,
                            g.yMaxM - y0 * g.cellM, g.cellM};
    // Above the level is water here: the field is the depth under the lake's
    // surface, negative on land.
    geo::Grid<float> field(sub);
    for (int r = 0; r < sub.height; ++r)
      for (int c = 0; c < sub.width; ++c) {
        const float depth = float(lake.levelM) - z(x0 + c, y0 + r);
        field(c, r) =
            out.lakeIds(x0 + c, y0 + r) == k + 1 ? std::max(depth, eps) : std::min(depth, -eps);
      }
    lake.water = geo::regionsAtOrAbove(field, 0.0);
    for (const geo::RegionPolygon& p : lake.water) {
      lake.areaM2 += p.outer.areaM2();
      for (const geo::Ring& hole : p.holes)
        lake.areaM2 -= hole.areaM2();
    }
  }
}

} // namespace

Coast reconstructCoast(const geo::Grid<float>& z, const std::optional<ImageWater>& image,
                       const SeaSettings& s, const geo::Grid<std::uint8_t>* knownSea,
                       const LakeCells& lakes) {
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  Coast out;
  out.sea = geo::Grid<std::uint8_t>(g, 0);

  cv::Mat sea = seaOfLowAreas(z, image, s, knownSea, lakes);
  const int minCells = std::max(1, int(std::ceil(s.minAreaM2 / (g.cellM * g.cellM))));
  dropSmallAreas(sea, 1, minCells); // sea pockets
  dropSmallAreas(sea, 0, minCells); // islets
  const bool hasLakes = lakes.ids && lakes.ids->spec() == g && !lakes.levelsM.empty();
  if (hasLakes) // an islet flipped to sea never takes a lake with it
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        if ((*lakes.ids)(c, r)) sea.at<std::uint8_t>(r, c) = 0;
  std::copy(sea.datastart, sea.dataend, out.sea.values().begin());

  // Signed distance to the shore (OpenCV's exact Euclidean transform), one
  // side at a time: each transform's float grid is dropped once copied.
  // Half a cell: the shore runs between the last land and the first sea centre.
  out.distanceToShoreM = geo::Grid<float>(g);
  for (const bool seaSide : {false, true}) {
    cv::Mat dist;
    cv::distanceTransform(seaSide ? sea : cv::Mat((sea == 0) / 255), dist, cv::DIST_L2,
                          cv::DIST_MASK_PRECISE);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        if (bool(sea.at<std::uint8_t>(r, c)) == seaSide)
          out.distanceToShoreM(c, r) = float(
              (seaSide ? -(dist.at<float>(r, c) - 0.5) : (dist.at<float>(r, c) - 0.5)) * g.cellM);
  }
  out.classInfluence = geo::Grid<float>(g);
  std::size_t seaCells = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const bool isSeaCell = sea.at<std::uint8_t>(r, c);
      seaCells += isSeaCell;
      double inf = 0.0;
      if (!isSeaCell) {
        // Below h_c class factors count as 1 exactly (influence 0); the ramp
        // that hides the seam lies above h_c.
        const double t = s.coastBlendM > 0 ? (z(c, r) - s.coastHeightM) / s.coastBlendM
                                           : (z(c, r) >= s.coastHeightM ? 1.0 : 0.0);
        const double u = std::clamp(t, 0.0, 1.0);
        inf = u * u * (3 - 2 * u);
      }
      out.classInfluence(c, r) = float(inf);
    }
  out.seaFraction = double(seaCells) / double(g.cells());

  // Shoreline rings: the level sea_level_m of the DEM, with sea cells kept just
  // below it and low land just above, so rings follow the sea mask exactly and
  // pass through the DEM's own sea-level crossings.
  geo::Grid<float> field(g);
  const float eps = 1e-3f;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float f = z(c, r) - float(s.seaLevelM);
      field(c, r) = sea.at<std::uint8_t>(r, c) ? std::min(f, -eps) : std::max(f, eps);
    }
  out.land = geo::regionsAtOrAbove(field, 0.0);
  exactShoreDistance(out.land, out.distanceToShoreM);
  for (const geo::RegionPolygon& p : out.land) {
    out.landAreaM2 += p.outer.areaM2();
    out.rings += 1 + p.holes.size();
    for (const auto& part : coastParts(p.outer, g))
      for (std::size_t i = 1; i < part.size(); ++i)
        out.coastLengthM += std::hypot(part[i].x - part[i - 1].x, part[i].y - part[i - 1].y);
    for (const geo::Ring& hole : p.holes) {
      out.landAreaM2 -= hole.areaM2();
      out.coastLengthM += hole.lengthM(); // holes are inside the grid: all coast
    }
  }
  if (hasLakes) traceLakes(z, lakes, out);
  return out;
}

std::vector<std::vector<geo::LocalXY>> coastParts(const geo::Ring& ring,
                                                  const geo::GridSpec& grid) {
  const std::size_t n = ring.points.size();
  std::vector<std::vector<geo::LocalXY>> parts;
  if (n < 2) return parts;
  // Start right after an edge segment so a coast run is never split at points[0].
  std::size_t start = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (geo::onGridEdge(grid, ring.points[i], ring.points[(i + 1) % n])) {
      start = (i + 1) % n;
      break;
    }
  std::vector<geo::LocalXY> cur;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (start + k) % n;
    const geo::LocalXY& a = ring.points[i];
    const geo::LocalXY& b = ring.points[(i + 1) % n];
    if (geo::onGridEdge(grid, a, b)) {
      if (cur.size() >= 2) parts.push_back(std::move(cur));
      cur.clear();
      continue;
    }
    if (cur.empty()) cur.push_back(a);
    cur.push_back(b);
  }
  if (cur.size() >= 2) parts.push_back(std::move(cur));
  return parts;
}

} // namespace macchia::classify
