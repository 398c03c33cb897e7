#include "stages/osm_shore.hpp"

#include "geo/rasterize.hpp"

#include <cmath>
#include <map>
#include <vector>

namespace macchia {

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
}

} // namespace macchia
