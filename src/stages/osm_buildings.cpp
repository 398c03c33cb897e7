#include "stages/osm_buildings.hpp"

#include "scatter/random.hpp"
#include "stages/footprint_mesh.hpp"
#include "stages/osm_values.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string_view>
#include <tbb/parallel_for.h>

namespace macchia {

namespace {
using Rgb = std::array<std::uint8_t, 3>;

std::optional<double> levels(const std::string& s) {
  std::string rest;
  const auto v = leadingNumber(s, rest);
  if (!v || !rest.empty() || *v < 0 || *v > 200) return std::nullopt;
  return *v;
}

// CSS colour names OSM's colour tags use most, and #rgb / #rrggbb.
std::optional<Rgb> colour(const std::string& value) {
  static const std::map<std::string, Rgb> named{
      {"white", {245, 245, 240}},      {"black", {40, 40, 40}},
      {"grey", {150, 150, 150}},       {"gray", {150, 150, 150}},
      {"lightgrey", {211, 211, 211}},  {"lightgray", {211, 211, 211}},
      {"darkgrey", {110, 110, 110}},   {"darkgray", {110, 110, 110}},
      {"silver", {192, 192, 192}},     {"red", {178, 60, 50}},
      {"darkred", {120, 30, 30}},      {"maroon", {128, 40, 30}},
      {"brown", {130, 82, 50}},        {"tan", {210, 180, 140}},
      {"beige", {232, 220, 190}},      {"cream", {240, 230, 200}},
      {"ivory", {245, 240, 220}},      {"yellow", {230, 200, 80}},
      {"orange", {220, 130, 60}},      {"pink", {230, 170, 170}},
      {"salmon", {240, 150, 120}},     {"green", {90, 130, 80}},
      {"darkgreen", {50, 90, 50}},     {"olive", {128, 128, 60}},
      {"blue", {70, 100, 170}},        {"lightblue", {170, 200, 225}},
      {"navy", {40, 50, 100}},         {"terracotta", {168, 84, 56}},
      {"sandybrown", {230, 165, 100}}, {"khaki", {220, 210, 150}}};
  std::string v = lower(trim(value));
  if (const auto it = named.find(v); it != named.end()) return it->second;
  if (!v.empty() && v[0] == '#' && (v.size() == 4 || v.size() == 7)) {
    auto hex = [](char c) -> int {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      return -1;
    };
    Rgb out{};
    for (std::size_t k = 0; k < 3; ++k) {
      const int hi = hex(v[v.size() == 4 ? 1 + k : 1 + 2 * k]),
                lo = hex(v[v.size() == 4 ? 1 + k : 2 + 2 * k]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out[k] = std::uint8_t(hi * 16 + lo);
    }
    return out;
  }
  return std::nullopt;
}

// A tag value (any case, spaces round it) in a material's colour table.
std::optional<Rgb> lookUp(const std::map<std::string, Rgb>& table, const std::string& value) {
  const auto it = table.find(lower(trim(value)));
  return it == table.end() ? std::nullopt : std::optional(it->second);
}

std::optional<Rgb> wallMaterial(const std::string& m) {
  static const std::map<std::string, Rgb> table{
      {"brick", {160, 82, 60}},       {"stone", {214, 202, 178}},    {"limestone", {222, 210, 182}},
      {"sandstone", {212, 180, 130}}, {"concrete", {190, 188, 182}}, {"plaster", {236, 232, 222}},
      {"wood", {150, 110, 70}},       {"glass", {120, 150, 165}},    {"metal", {170, 172, 175}},
      {"steel", {170, 172, 175}},     {"marble", {235, 232, 226}}};
  return lookUp(table, m);
}

std::optional<Rgb> roofMaterial(const std::string& m) {
  static const std::map<std::string, Rgb> table{
      {"roof_tiles", {168, 84, 56}}, {"tile", {168, 84, 56}},       {"slate", {80, 84, 90}},
      {"metal", {160, 164, 168}},    {"concrete", {200, 196, 188}}, {"tar_paper", {70, 70, 72}},
      {"glass", {130, 160, 175}},    {"stone", {180, 170, 150}},    {"copper", {110, 160, 130}},
      {"gravel", {180, 176, 168}},   {"grass", {110, 140, 80}}};
  return lookUp(table, m);
}

std::optional<town::RoofShape> roofShape(const std::string& s) {
  const std::string v = lower(trim(s));
  if (v == "flat") return town::RoofShape::Flat;
  for (const char* g : {"gabled", "gambrel", "saltbox", "round", "skillion", "double_saltbox"})
    if (v == g) return town::RoofShape::Gabled;
  for (const char* h : {"hipped", "half-hipped", "side_hipped", "pyramidal", "mansard", "dome",
                        "onion", "cone", "side_half-hipped"})
    if (v == h) return town::RoofShape::Hipped;
  return std::nullopt;
}

double perimeterM(const town::Ring2& r) {
  double l = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    l += std::hypot(double(r[(i + 1) % r.size()][0]) - r[i][0],
                    double(r[(i + 1) % r.size()][1]) - r[i][1]);
  return l;
}
} // namespace

OsmBuildings osmBuildings(const OsmLayer& osm, const TownOptions& o, double demCellM) {
  const auto t0 = std::chrono::steady_clock::now();
  OsmBuildings out;
  OsmBuildingStats& st = out.stats;
  for (const OsmShape& s : osm.buildings) {
    ++st.shapes;
    st.parts += s.part;
    town::Footprint f;
    f.osmId = s.id, f.relation = s.relation, f.part = s.part;
    for (const auto& r : s.rings) {
      town::Ring2 ring;
      for (const geo::LocalXY& p : r)
        ring.push_back({float(p.x), float(p.y)});
      f.rings.push_back(std::move(ring));
    }
    f.rings = town::cleanRings(f.rings);
    if (f.rings.empty()) {
      ++st.noArea;
      continue;
    }
    scatter::Pcg32 rng(
        scatter::streamOf(o.seed, 0x4f534d42 /* OSMB */, std::uint64_t(s.id), s.relation ? 1 : 0));
    auto tag = [&](const char* k) { return s.tags.get(k); };
    bool bad = false;
    auto read = [&](const char* k, auto parse) {
      const std::string* v = tag(k);
      if (!v) return decltype(parse(std::string()))();
      auto r = parse(*v);
      if (!r) bad = true;
      return r;
    };
    const auto height = read("height", metres), minHeight = read("min_height", metres),
               roofHeight = read("roof:height", metres);
    const auto lv = read("building:levels", levels), minLevel = read("building:min_level", levels),
               roofLevels = read("roof:levels", levels);
    const auto shape = read("roof:shape", roofShape);
    const auto wallColour = read("building:colour", colour),
               roofColourTag = read("roof:colour", colour);
    const auto wallMat = read("building:material", wallMaterial),
               roofMat = read("roof:material", roofMaterial);
    st.badTags += bad;

    const double storeyM = o.storeyM;
    f.storeyDm = std::uint8_t(std::lround(storeyM * 10));
    // Storeys: the tag, else [town]'s weights.
    int storeys;
    if (lv && *lv >= 1) {
      storeys = int(std::lround(*lv));
      f.levelsTagged = true;
    } else {
      double sum = 0;
      for (double w : o.storeyWeights)
        sum += w;
      double pick = rng.uniform() * sum;
      storeys = 6;
      for (int k = 0; k < 6; ++k)
        if ((pick -= o.storeyWeights[std::size_t(k)]) < 0) {
          storeys = k + 1;
          break;
        }
    }
    const double area = f.areaM2();
    // The roof: the tag, else a tiled hip roof on some low, small houses.
    if (shape) {
      f.roof = *shape;
      f.roofTagged = true;
    } else {
      const double tiled = std::min(1.0, o.tiledRoofShare * (storeys <= 2 ? 1.6 : 0.6));
      f.roof =
          rng.uniform() < tiled && area <= 400 ? town::RoofShape::Hipped : town::RoofShape::Flat;
    }
    double roofM = 0;
    if (f.roof != town::RoofShape::Flat) {
      if (roofHeight)
        roofM = *roofHeight;
      else if (roofLevels)
        roofM = *roofLevels * storeyM;
      else // about 25 degrees over the half depth (area / perimeter is near it)
        roofM = std::clamp(0.8 * area / std::max(1.0, perimeterM(f.rings[0])), 1.0, 8.0);
    }
    double total = height ? *height : storeys * storeyM + roofM;
    f.heightTagged = bool(height);
    if (total > kMaxOsmBuildingM) total = kMaxOsmBuildingM, ++st.heightsClipped;
    double bottom = minHeight ? *minHeight : minLevel ? *minLevel * storeyM : 0.0;
    if (bottom > total - 1.0) bottom = std::max(0.0, total - 1.0);
    // The walls keep at least 1 m under a roof taller than the tag allows.
    roofM = std::min(roofM, std::max(0.0, total - bottom - 1.0));
    f.storeys = std::uint8_t(std::clamp(storeys, 1, 255));
    f.bottomM = float(bottom);
    f.eavesM = float(total - roofM);
    f.topM = float(total);
    // Colours: tags, materials, else the palette (walls) and the roof's own.
    const auto& palette = town::kWallColours;
    f.wall = wallColour ? *wallColour
             : wallMat  ? *wallMat
                        : palette[std::size_t(rng.next() % palette.size())];
    f.roofColour = roofColourTag                     ? *roofColourTag
                   : roofMat                         ? *roofMat
                   : f.roof == town::RoofShape::Flat ? town::kTerrace
                                                     : town::kTerracotta;
    f.colourTagged = wallColour || roofColourTag || wallMat || roofMat;
    st.heightTagged += f.heightTagged, st.levelsTagged += f.levelsTagged,
        st.roofTagged += f.roofTagged, st.colourTagged += f.colourTagged;
    out.footprints.push_back(std::move(f));
  }
  // Pools and ponds under 4 DEM cells (the lakes take the larger ones).
  constexpr double kRimM = 0.25;
  for (const OsmShape& s : osm.water) {
    town::Footprint f;
    f.osmId = s.id, f.relation = s.relation, f.pool = true;
    for (const auto& r : s.rings) {
      town::Ring2 ring;
      for (const geo::LocalXY& p : r)
        ring.push_back({float(p.x), float(p.y)});
      f.rings.push_back(std::move(ring));
    }
    f.rings = town::cleanRings(f.rings);
    if (f.rings.empty() || f.areaM2() >= 4.0 * demCellM * demCellM) continue;
    f.storeys = 1;
    f.storeyDm = std::uint8_t(std::lround(o.storeyM * 10));
    f.bottomM = 0, f.eavesM = float(kRimM), f.topM = float(kRimM);
    f.wall = {226, 222, 210};      // the coping stones
    f.roofColour = {64, 176, 206}; // the water, its tiles showing through
    out.footprints.push_back(std::move(f));
  }
  // Outlines with parts: the parts are drawn instead (a part's centre inside).
  constexpr double kCell = 64.0;
  std::map<std::pair<int, int>, std::vector<std::size_t>> parts;
  for (std::size_t i = 0; i < out.footprints.size(); ++i)
    if (out.footprints[i].part) {
      const auto b = out.footprints[i].bounds();
      const double cx = 0.5 * (b[0] + b[2]), cy = 0.5 * (b[1] + b[3]);
      parts[{int(std::floor(cx / kCell)), int(std::floor(cy / kCell))}].push_back(i);
    }
  if (!parts.empty())
    for (town::Footprint& f : out.footprints) {
      if (f.part || f.pool) continue;
      const auto b = f.bounds();
      bool has = false;
      for (int r = int(std::floor(b[1] / kCell)); r <= int(std::floor(b[3] / kCell)) && !has; ++r)
        for (int c = int(std::floor(b[0] / kCell)); c <= int(std::floor(b[2] / kCell)) && !has; ++c)
          if (const auto it = parts.find({c, r}); it != parts.end())
            for (std::size_t k : it->second) {
              const auto pb = out.footprints[k].bounds();
              if (town::footprintNear(f, 0.5 * (pb[0] + pb[2]), 0.5 * (pb[1] + pb[3]), 0)) {
                has = true;
                break;
              }
            }
      if (has) f.drawn = false, ++st.outlinesHidden;
    }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void standFootprintsOnGround(OsmBuildings& b, const geo::TerrainSurface& ground) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<char> meshed(b.footprints.size(), 0), fellBack(b.footprints.size(), 0),
      steep(b.footprints.size(), 0);
  tbb::parallel_for(std::size_t(0), b.footprints.size(), [&](std::size_t i) {
    town::Footprint& f = b.footprints[i];
    double lo = 1e30, hi = -1e30;
    for (const auto& p : f.rings[0]) {
      const double h = ground.terrainM(p[0], p[1]);
      lo = std::min(lo, h), hi = std::max(hi, h);
    }
    // A polygon over more ground than a building stands on (a mistagged
    // district over a hillside) is not drawn: its walls would be cliffs.
    if (hi - lo > kMaxOsmGroundSpanM) {
      steep[i] = 1;
      return;
    }
    // A tagged height counts from the lowest ground (OSM's definition); drawn
    // ones from the highest, as the generated town's, so every wall shows.
    const double from = f.heightTagged ? lo : hi;
    f.baseM = float(lo - 0.3); // into the ground a little: no gap under a wall
    const float bottom = f.bottomM, eaves = f.eavesM, top = f.topM;
    f.bottomM = f.bottomM > 0 ? float(from + bottom) : f.baseM;
    f.eavesM = float(from + eaves);
    f.topM = float(from + top);
    if (f.bottomM >= f.eavesM) f.bottomM = f.baseM;
    const town::RoofShape asked = f.roof;
    meshed[i] = f.drawn && town::meshFootprint(f);
    fellBack[i] = asked == town::RoofShape::Hipped && f.roof == town::RoofShape::Flat;
  });
  OsmBuildingStats& st = b.stats;
  std::vector<town::Footprint> kept;
  kept.reserve(b.footprints.size());
  for (std::size_t i = 0; i < b.footprints.size(); ++i) {
    town::Footprint& f = b.footprints[i];
    st.skeletonFallbacks += std::size_t(fellBack[i]);
    if (steep[i]) {
      ++st.steepGround;
      continue;
    }
    if (f.drawn && !meshed[i]) {
      ++st.noArea;
      continue;
    }
    if (f.pool) {
      ++st.pools, st.poolM2 += f.areaM2();
    } else if (f.drawn) {
      ++st.roofs[std::size_t(f.roof)];
      st.footprintM2 += f.areaM2();
    }
    kept.push_back(std::move(f));
  }
  b.footprints = std::move(kept);
  st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

CoverCleared clearFootprintsOfCover(Scattering& cover, const std::vector<town::Footprint>& fs) {
  return clearCover(
      cover, fs.size(),
      [&](std::size_t i) {
        const auto b = fs[i].bounds();
        return std::array<double, 4>{b[0], b[1], b[2], b[3]};
      },
      [&](std::size_t i, double x, double y, double margin) {
        return fs[i].drawn && town::footprintNear(fs[i], x, y, margin);
      });
}

} // namespace macchia
