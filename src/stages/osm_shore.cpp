#include "stages/osm_shore.hpp"

#include "geo/rasterize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace macchia {

namespace {

// Sub-cell placement: the shore is traced where the DEM crosses sea level,
// linearly between cell centres; a sea cell next to land is set so that the
// crossing towards each land neighbour falls where the ways pass between them
// (its depth from the land's height and the two centres' distances to the
// ways, the median over its land neighbours). Land keeps its heights.
void placeShoreBetweenCells(const std::vector<std::vector<geo::LocalXY>>& lines, double seaLevel,
                            const std::vector<std::int8_t>& side, geo::Grid<float>& z) {
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  // Segments by cell, each in the cells within two of its box.
  std::map<std::pair<int, int>, std::vector<std::array<geo::LocalXY, 2>>> near;
  for (const auto& l : lines)
    for (std::size_t i = 0; i + 1 < l.size(); ++i) {
      const geo::LocalXY a = l[i], b = l[i + 1];
      const int c0 = std::max(0, int(std::floor((std::min(a.x, b.x) - g.xMinM) / g.cellM)) - 2),
                c1 = std::min(w - 1, int(std::floor((std::max(a.x, b.x) - g.xMinM) / g.cellM)) + 2),
                r0 = std::max(0, int(std::floor((g.yMaxM - std::max(a.y, b.y)) / g.cellM)) - 2),
                r1 = std::min(h - 1, int(std::floor((g.yMaxM - std::min(a.y, b.y)) / g.cellM)) + 2);
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c)
          near[{c, r}].push_back({a, b});
    }
  auto distance = [&](int c, int r) {
    const double x = g.centreX(c), y = g.centreY(r);
    double best = 1e300;
    const auto it = near.find({c, r});
    if (it == near.end()) return best;
    for (const auto& [a, b] : it->second) {
      const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
      const double t = l2 > 0 ? std::clamp(((x - a.x) * dx + (y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(a.x + t * dx - x, a.y + t * dy - y));
    }
    return best;
  };
  const geo::Grid<float> before = z;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const std::size_t i = std::size_t(r) * std::size_t(w) + std::size_t(c);
      if (side[i] != 0) continue;
      const double dS = distance(c, r);
      if (dS > 1.5 * g.cellM) continue;
      std::vector<double> want;
      for (auto [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nc = c + dc, nr = r + dr;
        if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
        const std::size_t j = std::size_t(nr) * std::size_t(w) + std::size_t(nc);
        if (side[j] != 1) continue;
        const double dL = distance(nc, nr), up = double(before.values()[j]) - seaLevel;
        // Only where the ways pass between the two centres.
        if (dL > g.cellM || dS > g.cellM || dL + dS < 0.9 * g.cellM || !(up > 0)) continue;
        want.push_back(seaLevel - up * dS / std::max(dL, 0.02 * g.cellM));
      }
      if (want.empty()) continue;
      std::nth_element(want.begin(), want.begin() + std::ptrdiff_t(want.size() / 2), want.end());
      z.values()[i] = float(std::clamp(want[want.size() / 2], seaLevel - 200.0, seaLevel - 1e-3));
    }
}

} // namespace

void applyOsmShore(const DemOptions& o, Georeferenced& geo) {
  if (!o.seaFromOsm || !geo.osm || geo.osm->coastline.empty()) return;
  geo::Grid<float>& z = geo.elevationM;
  const geo::GridSpec& g = z.spec();
  const int w = g.width, h = g.height;
  // The extract cut the coastline at its bounds: an end no other way shares
  // runs on straight out of the grid, so that land and sea cannot meet round it.
  std::vector<std::vector<geo::LocalXY>> lines = geo.osm->coastline;
  std::map<std::pair<long long, long long>, int> ends;
  auto keyOf = [](const geo::LocalXY& p) {
    return std::pair<long long, long long>{std::llround(p.x * 1000), std::llround(p.y * 1000)};
  };
  for (const auto& l : lines)
    if (l.size() >= 2) ++ends[keyOf(l.front())], ++ends[keyOf(l.back())];
  const double reach = 2.0 * (g.widthM() + g.heightM());
  auto extended = [&](const geo::LocalXY& from, const geo::LocalXY& end) {
    const double len = std::hypot(end.x - from.x, end.y - from.y);
    if (len <= 0) return end;
    return geo::LocalXY{end.x + (end.x - from.x) / len * reach,
                        end.y + (end.y - from.y) / len * reach};
  };
  for (auto& l : lines) {
    if (l.size() < 2 || keyOf(l.front()).first == keyOf(l.back()).first &&
                            keyOf(l.front()).second == keyOf(l.back()).second)
      continue; // closed: an island's ring
    const bool openStart = ends[keyOf(l.front())] == 1, openEnd = ends[keyOf(l.back())] == 1;
    if (openEnd) l.push_back(extended(l[l.size() - 2], l.back()));
    if (openStart) l.insert(l.begin(), extended(l[1], l.front()));
  }
  const geo::Grid<std::uint8_t> barrier = geo::rasterizeLines(g, lines);
  // Seeds: a cell and a half to each side of every segment, every half cell along it.
  std::vector<std::int32_t> landSeeds(g.cells(), 0), seaSeeds(g.cells(), 0);
  auto cellAt = [&](double x, double y) -> long {
    const int c = int(std::floor((x - g.xMinM) / g.cellM));
    const int r = int(std::floor((g.yMaxM - y) / g.cellM));
    if (c < 0 || r < 0 || c >= w || r >= h) return -1;
    return long(r) * w + c;
  };
  const double off = 1.5 * g.cellM;
  for (const auto& line : lines)
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const geo::LocalXY a = line[i], b = line[i + 1];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      if (len <= 0) continue;
      const double nx = -(b.y - a.y) / len, ny = (b.x - a.x) / len; // the left normal
      const int steps = std::max(1, int(std::ceil(len / (0.5 * g.cellM))));
      for (int k = 0; k <= steps; ++k) {
        const double f = double(k) / steps;
        const double x = a.x + f * (b.x - a.x), y = a.y + f * (b.y - a.y);
        if (const long l = cellAt(x + off * nx, y + off * ny); l >= 0 && !barrier.values()[l])
          ++landSeeds[std::size_t(l)];
        if (const long s = cellAt(x - off * nx, y - off * ny); s >= 0 && !barrier.values()[s])
          ++seaSeeds[std::size_t(s)];
      }
    }
  // Regions between the barriers (4-connected) and their majority side.
  std::vector<std::int32_t> region(g.cells(), -1);
  std::vector<std::int8_t> side; // 1 land, 0 sea, -1 undecided
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < g.cells(); ++seed) {
    if (barrier.values()[seed] || region[seed] >= 0) continue;
    const auto id = std::int32_t(side.size());
    long land = 0, sea = 0;
    stack.assign(1, seed);
    region[seed] = id;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      land += landSeeds[i], sea += seaSeeds[i];
      const int c = int(i % std::size_t(w)), r = int(i / std::size_t(w));
      const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int nc = c + dc[k], nr = r + dr[k];
        if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
        const std::size_t j = std::size_t(nr) * std::size_t(w) + std::size_t(nc);
        if (barrier.values()[j] || region[j] >= 0) continue;
        region[j] = id;
        stack.push_back(j);
      }
    }
    side.push_back(land > sea ? 1 : sea > land ? 0 : -1);
  }
  // A cell on a way: the side most of its 8 neighbours are on.
  std::vector<std::int8_t> cellSide(g.cells(), -1);
  for (std::size_t i = 0; i < g.cells(); ++i)
    if (region[i] >= 0) cellSide[i] = side[std::size_t(region[i])];
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const std::size_t i = std::size_t(r) * std::size_t(w) + std::size_t(c);
      if (!barrier.values()[i]) continue;
      int land = 0, sea = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int nc = c + dc, nr = r + dr;
          if ((!dc && !dr) || nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
          const std::size_t j = std::size_t(nr) * std::size_t(w) + std::size_t(nc);
          if (region[j] < 0) continue;
          land += side[std::size_t(region[j])] == 1, sea += side[std::size_t(region[j])] == 0;
        }
      cellSide[i] = land > sea ? 1 : sea > land ? 0 : -1;
    }
  // The DEM follows: sea under sea_level_m (as nodata sea lies), land above it.
  DemSummary& d = geo.dem;
  d.osmShore = true;
  if (geo.demSea.spec() != g) geo.demSea = geo::Grid<std::uint8_t>(g, 0);
  const float seaFloor = float(o.seaLevelM - 1.0);
  const float landFloor = float(o.seaLevelM + 0.5);
  for (std::size_t i = 0; i < g.cells(); ++i) {
    float& v = z.values()[i];
    if (cellSide[i] == 0) {
      ++d.osmSeaCells;
      if (v > seaFloor) v = seaFloor, ++d.osmLowered;
      geo.demSea.values()[i] = 1;
    } else if (cellSide[i] == 1) {
      ++d.osmLandCells;
      if (v < landFloor) v = landFloor, ++d.osmRaised;
      geo.demSea.values()[i] = 0;
    }
  }
  placeShoreBetweenCells(lines, o.seaLevelM, cellSide, z);
}

} // namespace macchia
