#include "stages/lakes.hpp"

#include "classify/coast.hpp"

#include <algorithm>
#include <cmath>

namespace macchia {

namespace {

constexpr int kDc[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDr[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

// One height to the centimetre: an aerial DEM's water (after bilinear
// resampling, a flat stays exact inside).
constexpr float kFlatM = 0.01f;
// A basin: this share of the cells around the flat stand higher.
constexpr double kBasinShare = 0.85;
// The sea's surface: flats this close under sea_level_m (or below it and
// touching the scene edge) belong to the sea rule.
constexpr double kSurfaceM = 1.0;
// Image lakes lie on flat ground: their median slope at most this.
constexpr double kImageLakeSlopeDeg = 3.0;

struct Candidate {
  std::vector<std::size_t> cells;
  double levelM = 0.0;
  std::string source;
};

// The 8-connected cells from `seed` that `joins` accepts, marked `value` in
// `mark` (a cell already marked is never taken), into `cells`.
template <class Joins>
void flood(std::size_t seed, int w, int h, std::vector<std::uint8_t>& mark, std::uint8_t value,
           Joins joins, std::vector<std::size_t>& stack, std::vector<std::size_t>& cells) {
  cells.clear();
  stack.assign(1, seed);
  mark[seed] = value;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    cells.push_back(i);
    const int c = int(i % std::size_t(w)), r = int(i / std::size_t(w));
    for (int k = 0; k < 8; ++k) {
      const int cc = c + kDc[k], rr = r + kDr[k];
      if (cc < 0 || rr < 0 || cc >= w || rr >= h) continue;
      const std::size_t j = std::size_t(rr) * std::size_t(w) + std::size_t(cc);
      if (mark[j] || !joins(j)) continue;
      mark[j] = value;
      stack.push_back(j);
    }
  }
}

} // namespace

Lakes findLakes(const geo::Grid<float>& z, const geo::Grid<std::uint8_t>& demSea,
                const DemOptions& o, const std::optional<Classification>& classes,
                const geo::LocalFrame& frame, const OsmLayer* osm) {
  Lakes out;
  if (!o.lakes) return out;
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  const double cellAreaM2 = g.cellM * g.cellM;
  auto cellsOf = [&](double m2) {
    return std::max<std::size_t>(4, std::size_t(std::ceil(m2 / cellAreaM2)));
  };
  const std::size_t minCells = cellsOf(o.lakeMinAreaM2);
  auto isSea = [&](std::size_t i) { return !demSea.empty() && demSea.values()[i] != 0; };
  auto onEdge = [&](int c, int r) { return c == 0 || r == 0 || c == w - 1 || r == h - 1; };

  std::vector<Candidate> found;
  // 0 unseen, 1 seen, 2 in the flat being measured.
  std::vector<std::uint8_t> mark(g.cells(), 0);
  std::vector<std::size_t> stack, flat;
  for (std::size_t seed = 0; seed < g.cells(); ++seed) {
    if (mark[seed] || isSea(seed)) continue;
    const float level = z.values()[seed];
    // A flat at the sea's surface is the sea rule's whatever its size (SRTM's
    // sea, millions of cells at 0 m): never filled.
    if (level <= o.seaLevelM && level > o.seaLevelM - kSurfaceM) continue;
    flood(
        seed, w, h, mark, 2,
        [&](std::size_t j) { return !isSea(j) && std::abs(z.values()[j] - level) <= kFlatM; },
        stack, flat);
    bool keep = false;
    if (flat.size() >= minCells) {
      std::size_t rim = 0, higher = 0;
      bool edge = false;
      for (const std::size_t i : flat) {
        const int c = int(i % std::size_t(w)), r = int(i / std::size_t(w));
        edge = edge || onEdge(c, r);
        for (int k = 0; k < 8; ++k) {
          const int cc = c + kDc[k], rr = r + kDr[k];
          if (cc < 0 || rr < 0 || cc >= w || rr >= h) continue;
          const std::size_t j = std::size_t(rr) * std::size_t(w) + std::size_t(cc);
          if (mark[j] == 2) continue;
          ++rim;
          higher += !isSea(j) && z.values()[j] > level + kFlatM;
        }
      }
      const double basin = rim ? double(higher) / double(rim) : 0.0;
      // Low on the scene edge: the sea rule's (a lagoon open to the sea).
      const bool lowEdge = edge && level <= o.seaLevelM + o.coastHeightM;
      keep = basin >= kBasinShare && !lowEdge;
    }
    for (const std::size_t i : flat)
      mark[i] = 1;
    if (keep) found.push_back({flat, double(level), "dem"});
  }

  // Each connected patch of `wet` cells outside the lakes found so far, in
  // `flat` for `each`.
  auto eachPatch = [&](std::vector<std::uint8_t>& wet, auto&& each) {
    for (const Candidate& f : found)
      for (const std::size_t i : f.cells)
        wet[i] = 0;
    std::fill(mark.begin(), mark.end(), 0);
    for (std::size_t seed = 0; seed < g.cells(); ++seed) {
      if (!wet[seed] || mark[seed]) continue;
      flood(
          seed, w, h, mark, 1, [&](std::size_t j) { return wet[j] != 0; }, stack, flat);
      each();
    }
  };

  // The extract's tagged water where the DEM wrote no flat of it: each
  // connected patch of it of at least 4 cells a lake, at the DEM's median height under it (its
  // banks inside the outline are the water's too).
  if (osm && !osm->landuse.empty()) {
    std::vector<bool> waterTag;
    for (const std::string& t : osm->tags)
      waterTag.push_back(t == "natural=water" || t == "landuse=reservoir" || t == "landuse=basin" ||
                         t == "leisure=swimming_pool" || t.rfind("water=", 0) == 0);
    const geo::GridSpec& og = osm->landuse.spec();
    std::vector<std::uint8_t> wet(g.cells(), 0);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const std::size_t i = std::size_t(r) * std::size_t(w) + std::size_t(c);
        const int oc = int(std::floor((g.centreX(c) - og.xMinM) / og.cellM));
        const int orow = int(std::floor((og.yMaxM - g.centreY(r)) / og.cellM));
        if (oc < 0 || orow < 0 || oc >= og.width || orow >= og.height) continue;
        const float code = osm->landuse(oc, orow);
        const int k = std::isfinite(code) ? int(code) - 1 : -1;
        wet[i] = k >= 0 && std::size_t(k) < waterTag.size() && waterTag[std::size_t(k)] &&
                 !isSea(i) && std::isfinite(z.values()[i]);
      }
    eachPatch(wet, [&] {
      // A patch of a cell or three is a garden pond that a cell centre fell
      // in: as a lake it would be the cell's whole square, ten times the pond.
      if (flat.size() < cellsOf(0.0)) return;
      std::vector<float> heights;
      for (const std::size_t i : flat)
        heights.push_back(z.values()[i]);
      std::nth_element(heights.begin(), heights.begin() + std::ptrdiff_t(heights.size() / 2),
                       heights.end());
      const double level = heights[heights.size() / 2];
      if (level > o.seaLevelM) found.push_back({flat, level, "osm"});
    });
  }

  // The image's water on flat ground, well above the sea (lower water is the
  // sea rule's), where the DEM wrote no flat.
  if (classes && o.imageLakes) {
    std::vector<bool> isWater;
    for (const auto& k : classes->classes.classes)
      isWater.push_back(k.cover == classify::Cover::Water);
    std::vector<std::uint8_t> wet(g.cells(), 0);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const std::size_t i = std::size_t(r) * std::size_t(w) + std::size_t(c);
        const std::uint8_t k = classify::classAtCell(classes->classMap, g, c, r);
        wet[i] = k != classify::kNoClass && k < isWater.size() && isWater[k] && !isSea(i);
      }
    eachPatch(wet, [&] {
      if (flat.size() < cellsOf(o.imageLakeMinAreaM2)) return;
      std::vector<float> heights, slopes;
      for (const std::size_t i : flat) {
        const int c = int(i % std::size_t(w)), r = int(i / std::size_t(w));
        heights.push_back(z.values()[i]);
        const double gx = (z.clamped(c + 1, r) - z.clamped(c - 1, r)) / (2 * g.cellM);
        const double gy = (z.clamped(c, r + 1) - z.clamped(c, r - 1)) / (2 * g.cellM);
        slopes.push_back(float(std::atan(std::hypot(gx, gy)) * 180.0 / M_PI));
      }
      auto median = [](std::vector<float>& v) {
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        return double(v[v.size() / 2]);
      };
      const double level = median(heights), slope = median(slopes);
      const bool keep = slope <= kImageLakeSlopeDeg && level > o.seaLevelM + o.coastHeightM;
      if (keep) found.push_back({flat, level, "image"});
    });
  }

  if (found.empty()) return out;
  std::stable_sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    return a.cells.size() > b.cells.size();
  });
  if (found.size() > kMaxLakes) found.resize(kMaxLakes);
  out.ids = geo::Grid<std::uint16_t>(g, 0);
  for (std::size_t k = 0; k < found.size(); ++k) {
    const Candidate& f = found[k];
    Lake l;
    l.levelM = f.levelM;
    l.cells = f.cells.size();
    l.areaKm2 = double(l.cells) * cellAreaM2 / 1e6;
    l.source = f.source;
    double sc = 0, sr = 0;
    for (const std::size_t i : f.cells) {
      out.ids.values()[i] = std::uint16_t(k + 1);
      sc += double(i % std::size_t(w)), sr += double(i / std::size_t(w));
    }
    l.centre = frame.toLonLat(g.centreX(int(std::lround(sc / double(l.cells)))),
                              g.centreY(int(std::lround(sr / double(l.cells)))));
    out.lakes.push_back(l);
  }
  return out;
}

void carveLakeBeds(geo::Grid<float>& z, const Lakes& lakes) {
  if (lakes.ids.empty()) return;
  for (std::size_t i = 0; i < z.values().size(); ++i)
    if (const std::uint16_t id = lakes.ids.values()[i])
      z.values()[i] = std::min(z.values()[i], float(lakes.lakes[id - 1u].levelM - kLakeBedDepthM));
}

} // namespace macchia
