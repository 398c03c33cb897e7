#include "stages/coast_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace macchia {

namespace {

// Heights the edge cells get: sea_level_m + (land share - 1/2) x this, so
// the contour crosses between two edge cells where the shares say.
constexpr double kEdgeSlopeM = 4.0;
// Cells pushed off sea level stay at least this far from it, so the sea
// surface never z-fights the terrain.
constexpr double kMinOffsetM = 0.25;
constexpr int kNearSeaCells = 4;

// fn(j) for each neighbour j of cell i inside the grid: 4 or 8 of them.
template <class Fn> void forNeighbours(const geo::GridSpec& g, std::size_t i, bool eight, Fn&& fn) {
  const int col = int(i % std::size_t(g.width)), r = int(i / std::size_t(g.width));
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      if ((dr == 0 && dc == 0) || (!eight && dr != 0 && dc != 0)) continue;
      const int nc = col + dc, nr = r + dr;
      if (nc < 0 || nr < 0 || nc >= g.width || nr >= g.height) continue;
      fn(std::size_t(nr) * std::size_t(g.width) + std::size_t(nc));
    }
}

// done(cells) for each 4- or 8-connected area of cells where inside(i).
template <class Inside, class Done>
void eachComponent(const geo::GridSpec& g, bool eight, Inside&& inside, Done&& done) {
  std::vector<std::uint8_t> seen(g.cells(), 0);
  std::vector<std::size_t> stack, part;
  for (std::size_t start = 0; start < g.cells(); ++start) {
    if (seen[start] || !inside(start)) continue;
    part.clear();
    stack.push_back(start);
    seen[start] = 1;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      part.push_back(i);
      forNeighbours(g, i, eight, [&](std::size_t j) {
        if (!seen[j] && inside(j)) seen[j] = 1, stack.push_back(j);
      });
    }
    done(std::as_const(part));
  }
}

// Per image pixel: 1 water, 0 land, NaN no data; a pixel on the water edge
// (a 4-neighbour of the other kind) gets the share of water its colour says,
// unmixed linearly between the mean colours of its water and its land
// neighbours: the edge falls inside the pixel, where a digitiser puts it.
geo::Grid<float> waterFraction(const Classification& c, const std::vector<bool>& isWater) {
  const geo::Grid<std::uint8_t>& cm = c.classMap;
  const geo::GridSpec& ig = cm.spec();
  const std::size_t n = isWater.size();
  geo::Grid<float> out(ig, std::nanf(""));
  auto kind = [&](int col, int r) { // 1 water, 0 land, -1 none
    const std::uint8_t k = cm(col, r);
    return k >= n ? -1 : isWater[k] ? 1 : 0;
  };
  const bool colours = c.corrected.spec() == ig;
  for (int r = 0; r < ig.height; ++r)
    for (int col = 0; col < ig.width; ++col) {
      const int here = kind(col, r);
      if (here < 0) continue;
      out(col, r) = float(here);
      if (!colours) continue;
      double sum[2][3] = {}, cnt[2] = {};
      const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int nc = col + dc[k], nr = r + dr[k];
        if (nc < 0 || nr < 0 || nc >= ig.width || nr >= ig.height) continue;
        const int there = kind(nc, nr);
        if (there < 0) continue;
        const geo::Rgb8 v = c.corrected(nc, nr);
        sum[there][0] += v.r, sum[there][1] += v.g, sum[there][2] += v.b, ++cnt[there];
      }
      if (cnt[0] == 0 || cnt[1] == 0) continue; // not on the edge, or no reference of its own kind
      const geo::Rgb8 v = c.corrected(col, r);
      double d[3], e[3], dd = 0, de = 0;
      for (int ch = 0; ch < 3; ++ch) {
        const double water = sum[1][ch] / cnt[1], land = sum[0][ch] / cnt[0];
        d[ch] = water - land;
        e[ch] = double(ch == 0 ? v.r : ch == 1 ? v.g : v.b) - land;
        dd += d[ch] * d[ch], de += d[ch] * e[ch];
      }
      if (dd < 100.0) continue; // water and land look alike here: keep the class
      out(col, r) = float(std::clamp(de / dd, 0.0, 1.0));
    }
  return out;
}

} // namespace

CoastFusion fuseImageCoast(const DemOptions& o, Georeferenced& geo, const Classification& c) {
  CoastFusion out;
  if (!o.fuseImage || !geo.image) return out;
  geo::Grid<float>& z = geo.elevationM;
  const geo::GridSpec& g = z.spec();
  const geo::Grid<std::uint8_t>& cm = c.classMap;
  const geo::GridSpec& ig = cm.spec();
  const std::size_t n = c.classes.classes.size();
  std::vector<bool> isWater(n);
  for (std::size_t k = 0; k < n; ++k)
    isWater[k] = c.classes.classes[k].cover == classify::Cover::Water;

  // Water share of the image pixels whose centres fall in each DEM cell
  // (NaN: no image data there). One pixel per cell when the grids match.
  const geo::Grid<float> pixelWater = waterFraction(c, isWater);
  geo::Grid<float> share(g, std::nanf(""));
  {
    geo::Grid<float> water(g, 0.0f), count(g, 0.0f);
    for (int r = 0; r < ig.height; ++r)
      for (int col = 0; col < ig.width; ++col) {
        const float w = pixelWater(col, r);
        if (std::isnan(w)) continue;
        const int dc = int(std::floor((ig.centreX(col) - g.xMinM) / g.cellM));
        const int dr = int(std::floor((g.yMaxM - ig.centreY(r)) / g.cellM));
        if (dc < 0 || dr < 0 || dc >= g.width || dr >= g.height) continue;
        count(dc, dr) += 1.0f;
        water(dc, dr) += w;
      }
    for (std::size_t i = 0; i < g.cells(); ++i)
      if (count.values()[i] > 0) share.values()[i] = water.values()[i] / count.values()[i];
  }

  // Image sea: 4-connected water areas that reach a DEM sea cell.
  const float seaLevel = float(o.seaLevelM);
  geo::Grid<std::uint8_t> imageSea(g, 0);
  eachComponent(
      g, false, [&](std::size_t i) { return share.values()[i] > 0.5f; },
      [&](const std::vector<std::size_t>& part) {
        if (std::any_of(part.begin(), part.end(),
                        [&](std::size_t i) { return z.values()[i] <= seaLevel; }))
          for (std::size_t i : part)
            imageSea.values()[i] = 1;
      });

  // DEM land the image sees as mostly sea (SRTM's bumps off the shore, a few
  // metres high and surrounded by water): an islet the image denies is
  // lowered whatever its height. A real islet shows as land.
  geo::Grid<std::uint8_t> deniedIslet(g, 0);
  eachComponent(
      g, true, [&](std::size_t i) { return z.values()[i] > seaLevel; },
      [&](const std::vector<std::size_t>& part) {
        std::size_t imaged = 0, sea = 0;
        for (std::size_t i : part) {
          imaged += !std::isnan(share.values()[i]);
          sea += imageSea.values()[i];
          const int col = int(i % std::size_t(g.width)), r = int(i / std::size_t(g.width));
          if (col == 0 || r == 0 || col == g.width - 1 || r == g.height - 1)
            return; // the scene edge
        }
        if (double(imaged) >= o.minImageShare * double(part.size()) &&
            double(sea) >= o.waterShare * double(imaged))
          for (std::size_t i : part)
            deniedIslet.values()[i] = 1;
      });

  // Cells within kNearSeaCells of the DEM's sea: there, image sea is sea at
  // any height (SRTM's radar bumps reach 10 m in the surf); farther inland
  // only low land is lowered (dark woods and shadows are no sea).
  geo::Grid<std::uint8_t> nearSea(g, 0);
  {
    std::vector<std::size_t> ring, next;
    for (std::size_t i = 0; i < g.cells(); ++i)
      if (z.values()[i] <= seaLevel) nearSea.values()[i] = 1, ring.push_back(i);
    for (int step = 0; step < kNearSeaCells; ++step) {
      next.clear();
      for (std::size_t i : ring)
        forNeighbours(g, i, true, [&](std::size_t j) {
          if (!nearSea.values()[j]) nearSea.values()[j] = 1, next.push_back(j);
        });
      ring.swap(next);
    }
  }

  // The image's say per cell: +1 land, -1 sea, 0 none (no data, or water
  // that is no sea: inland, or on land above coast_height_m).
  const float coastHeight = float(o.coastHeightM);
  geo::Grid<std::int8_t> say(g, 0);
  for (std::size_t i = 0; i < g.cells(); ++i) {
    const float s = share.values()[i];
    if (std::isnan(s)) continue;
    if (s < 0.5f) {
      say.values()[i] = 1;
    } else if (imageSea.values()[i] &&
               (z.values()[i] <= coastHeight || deniedIslet.values()[i] || nearSea.values()[i])) {
      say.values()[i] = -1;
    }
  }
  // Image land on DEM sea smaller than min_area_m2 (a ship, a bright wave)
  // stays sea: the coastline would merge it away, and its raised cells would
  // poke through the water. Joined to DEM land it is a quay on the shore.
  const double minCells = o.minAreaM2 / (g.cellM * g.cellM);
  auto imageLand = [&](std::size_t i) { return say.values()[i] == 1; };
  eachComponent(
      g, true, [&](std::size_t i) { return imageLand(i) && z.values()[i] <= seaLevel; },
      [&](const std::vector<std::size_t>& part) {
        if (double(part.size()) >= minCells) return;
        bool onLand = false;
        for (std::size_t i : part)
          forNeighbours(g, i, true, [&](std::size_t j) {
            onLand = onLand || (imageLand(j) && z.values()[j] > seaLevel);
          });
        if (!onLand)
          for (std::size_t i : part)
            say.values()[i] = 0;
      });
  const geo::Grid<float> before = z;
  for (int r = 0; r < g.height; ++r)
    for (int col = 0; col < g.width; ++col) {
      const std::int8_t here = say(col, r);
      if (here == 0) continue;
      // An edge cell: a 4-neighbour the image puts on the other side.
      bool edge = false;
      forNeighbours(g, std::size_t(r) * std::size_t(g.width) + std::size_t(col), false,
                    [&](std::size_t j) { edge = edge || say.values()[j] == -here; });
      const float z0 = before(col, r);
      const float land = 1.0f - share(col, r);
      const float target =
          seaLevel +
          float(here) * std::max(float(kMinOffsetM), std::abs(land - 0.5f) * float(kEdgeSlopeM));
      float& zz = z(col, r);
      if (edge) {
        // At the edge the image sets the height, so the contour falls between
        // the edge cells where their shares say; higher land (a cliff) keeps
        // its height, which moves the crossing less than half a cell seawards.
        zz = here > 0 ? std::max(z0, target) : std::min(z0, target);
        ++out.edge;
      } else if (here > 0 && z0 <= seaLevel) {
        zz = target;
      } else if (here < 0 && z0 > seaLevel) {
        zz = target;
      }
      if (z0 <= seaLevel && zz > seaLevel) ++out.raised;
      if (z0 > seaLevel && zz <= seaLevel) ++out.lowered;
    }
  return out;
}

} // namespace macchia
