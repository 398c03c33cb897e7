#include "stages/town.hpp"

#include "geo/error.hpp"
#include "scatter/random.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <tbb/parallel_for.h>

namespace macchia {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polygon = CGAL::Polygon_2<Kernel>;

Polygon polygonOf(const town::Building& b) {
  Polygon p;
  for (const auto& c : b.corners())
    p.push_back(Kernel::Point_2(c[0], c[1]));
  return p;
}

// The distance to the shoreline's segments (not along the scene edge), exact,
// up to `reach`: segments bucketed on a grid of `reach`-sized squares.
class ShoreReach {
public:
  ShoreReach(const std::vector<geo::RegionPolygon>& land, const geo::GridSpec& g, double reach)
      : g_(g)
      , reach_(reach)
      , bucketM_(std::max(reach, 256.0)) // an island's grid of reach-sized buckets is large
      , cols_(std::max(1, int(std::ceil(g.widthM() / bucketM_))))
      , rows_(std::max(1, int(std::ceil(g.heightM() / bucketM_))))
      , buckets_(std::size_t(cols_) * std::size_t(rows_)) {
    auto ring = [&](const geo::Ring& r) {
      for (std::size_t i = 0; i < r.points.size(); ++i) {
        const geo::LocalXY a = r.points[i], b = r.points[(i + 1) % r.points.size()];
        if (geo::onGridEdge(g_, a, b)) continue;
        const std::uint32_t k = std::uint32_t(segments_.size());
        segments_.push_back({a, b});
        const int c0 = col(std::min(a.x, b.x)), c1 = col(std::max(a.x, b.x));
        const int r0 = row(std::max(a.y, b.y)), r1 = row(std::min(a.y, b.y));
        for (int rr = r0; rr <= r1; ++rr)
          for (int cc = c0; cc <= c1; ++cc)
            buckets_[std::size_t(rr) * std::size_t(cols_) + std::size_t(cc)].push_back(k);
      }
    };
    for (const geo::RegionPolygon& p : land) {
      ring(p.outer);
      for (const geo::Ring& h : p.holes)
        ring(h);
    }
  }
  double operator()(double x, double y) const {
    double best = reach_;
    const int c = col(x), r = row(y);
    for (int rr = std::max(0, r - 1); rr <= std::min(rows_ - 1, r + 1); ++rr)
      for (int cc = std::max(0, c - 1); cc <= std::min(cols_ - 1, c + 1); ++cc)
        for (const std::uint32_t k :
             buckets_[std::size_t(rr) * std::size_t(cols_) + std::size_t(cc)]) {
          const auto& [a, b] = segments_[k];
          const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
          const double t =
              l2 > 0 ? std::clamp(((x - a.x) * dx + (y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
          best = std::min(best, std::hypot(x - a.x - t * dx, y - a.y - t * dy));
        }
    return best;
  }

private:
  int col(double x) const { return std::clamp(int((x - g_.xMinM) / bucketM_), 0, cols_ - 1); }
  int row(double y) const { return std::clamp(int((g_.yMaxM - y) / bucketM_), 0, rows_ - 1); }
  geo::GridSpec g_;
  double reach_, bucketM_;
  int cols_, rows_;
  std::vector<std::array<geo::LocalXY, 2>> segments_;
  std::vector<std::vector<std::uint32_t>> buckets_;
};

// Whether (x, y) lies on land at least `widthM` wide: some disc of half that
// width within that distance of it lies on land (the morphological opening of
// the land by the disc), its centre tried on rings round the point.
bool onWideLand(const ShoreReach& shore, const geo::Grid<float>& shoreDistanceM, double widthM,
                double x, double y) {
  const double radius = 0.5 * widthM;
  auto centreFits = [&](double cx, double cy) {
    return geo::sampleBilinear(shoreDistanceM, cx, cy) > 0 && shore(cx, cy) >= radius - 1e-6;
  };
  if (centreFits(x, y)) return true;
  for (int ring = 1; ring <= 4; ++ring) {
    const double rr = radius * ring / 4.0;
    const int n = 8 * ring;
    for (int k = 0; k < n; ++k)
      if (centreFits(x + rr * std::cos(2 * M_PI * k / n), y + rr * std::sin(2 * M_PI * k / n)))
        return true;
  }
  return false;
}

// Built land on the class map's grid: a built class on a pixel whose centre
// is not sea (nor, with the coast, on a strip narrower than kMinTownLandWidthM).
cv::Mat builtMask(const Classification& classes, const geo::Grid<std::uint8_t>& sea,
                  const classify::Coast* coast) {
  // The traced coast places each side of a strip to within half a DEM cell
  // (SRTM's 30 m cells show a 40 m breakwater 65-85 m wide, image-fused): a
  // strip must measure a cell more to be surely kMinTownLandWidthM wide.
  const double widthM = kMinTownLandWidthM + (coast ? coast->sea.spec().cellM : 0.0);
  std::optional<ShoreReach> shore;
  if (coast) shore.emplace(coast->land, coast->sea.spec(), 0.5 * widthM + 1.0);
  const geo::GridSpec& g = classes.classMap.spec();
  const geo::GridSpec& s = sea.spec();
  cv::Mat m(g.height, g.width, CV_8U, cv::Scalar(0));
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const std::uint8_t v = classes.classMap(c, r);
      if (v >= classes.classes.classes.size() ||
          classes.classes.classes[v].cover != classify::Cover::Built)
        continue;
      const int sc = int(std::floor(s.colOf(g.centreX(c)) + 0.5)),
                sr = int(std::floor(s.rowOf(g.centreY(r)) + 0.5));
      if (sc < 0 || sr < 0 || sc >= s.width || sr >= s.height || sea(sc, sr)) continue;
      if (shore && !onWideLand(*shore, coast->distanceToShoreM, widthM, g.centreX(c), g.centreY(r)))
        continue;
      m.at<std::uint8_t>(r, c) = 1;
    }
  return m;
}

struct Candidate {
  town::Building b;
  double onBuilt = 0; // share of the footprint on built pixels
};
} // namespace

Town layOutTown(const TownOptions& o, const geo::Grid<float>& elevationM,
                const Classification& classes, const geo::Grid<std::uint8_t>& sea,
                const classify::Coast* coast, const std::vector<town::Footprint>* osm) {
  const auto t0 = std::chrono::steady_clock::now();
  Town out;
  if (!o.enabled || classes.classMap.empty()) return out;
  const geo::GridSpec& g = classes.classMap.spec();
  const cv::Mat built = builtMask(classes, sea, coast);
  const int builtPixels = cv::countNonZero(built);
  out.builtAreaM2 = double(builtPixels) * g.cellM * g.cellM;
  if (builtPixels == 0) return out;
  // How far inside the built land a point is, metres (towns grow taller inwards).
  cv::Mat inside;
  cv::distanceTransform(built, inside, cv::DIST_L2, 3);
  const auto builtAt = [&](double x, double y) {
    const int c = int(std::floor((x - g.xMinM) / g.cellM)),
              r = int(std::floor((g.yMaxM - y) / g.cellM));
    return c >= 0 && r >= 0 && c < g.width && r < g.height && built.at<std::uint8_t>(r, c) != 0;
  };
  const auto depthAt = [&](double x, double y) {
    const int c = std::clamp(int(std::floor((x - g.xMinM) / g.cellM)), 0, g.width - 1),
              r = std::clamp(int(std::floor((g.yMaxM - y) / g.cellM)), 0, g.height - 1);
    return double(inside.at<float>(r, c)) * g.cellM;
  };
  const auto height = [&](double x, double y) { return geo::sampleBilinear(elevationM, x, y); };
  // The share of a footprint on built land, from n x n points over it.
  const auto onBuilt = [&](const town::Building& b, int n) {
    const double c = std::cos(b.headingRad), s = std::sin(b.headingRad);
    int hits = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double u = ((i + 0.5) / n - 0.5) * b.widthM, v = ((j + 0.5) / n - 0.5) * b.depthM;
        hits += builtAt(b.x + c * u - s * v, b.y + s * u + c * v);
      }
    return double(hits) / (n * n);
  };

  const int dc = std::max(1, int(std::ceil(g.widthM() / o.districtM))),
            dr = std::max(1, int(std::ceil(g.heightM() / o.districtM)));
  std::vector<std::vector<Candidate>> perDistrict(std::size_t(dc) * std::size_t(dr));
  std::vector<std::array<std::size_t, 2>> counts(perDistrict.size()); // blocks, lots
  // Buildings laid out so far, over all districts: past town.max_buildings the
  // layout stops (tiny lots over a whole island would fill the memory).
  std::atomic<std::size_t> laidOut{0};
  std::atomic<bool> tooMany{false};
  // Districts where OSM has buildings are OSM's.
  std::vector<char> osmDistrict(std::size_t(dc) * std::size_t(dr), 0);
  constexpr double kCell = 32.0;
  std::map<std::pair<int, int>, std::vector<std::size_t>> osmCells;
  if (osm)
    for (std::size_t i = 0; i < osm->size(); ++i) {
      if ((*osm)[i].pool) continue; // a garden's pool leaves its district to the town
      const auto b = (*osm)[i].bounds();
      const int c = int(std::floor((0.5 * (b[0] + b[2]) - g.xMinM) / o.districtM)),
                r = int(std::floor((g.yMaxM - 0.5 * (b[1] + b[3])) / o.districtM));
      if (c >= 0 && r >= 0 && c < dc && r < dr) osmDistrict[std::size_t(r * dc + c)] = 1;
      for (int cr = int(std::floor(b[1] / kCell)); cr <= int(std::floor(b[3] / kCell)); ++cr)
        for (int cc = int(std::floor(b[0] / kCell)); cc <= int(std::floor(b[2] / kCell)); ++cc)
          osmCells[{cc, cr}].push_back(i);
    }
  for (char k : osmDistrict)
    out.osmDistricts += std::size_t(k);
  tbb::parallel_for(0, dc * dr, [&](int d) {
    if (tooMany || osmDistrict[std::size_t(d)]) return;
    const double x0 = g.xMinM + (d % dc) * o.districtM, y1 = g.yMaxM - (d / dc) * o.districtM;
    const double x1 = std::min(g.xMaxM(), x0 + o.districtM),
                 y0 = std::max(g.yMinM(), y1 - o.districtM);
    // The district's built pixels: where they are, which way the ground falls.
    std::vector<cv::Point2f> pts;
    double c2 = 0, s2 = 0, slope = 0;
    for (int r = std::max(0, int((g.yMaxM - y1) / g.cellM));
         r < std::min(g.height, int(std::ceil((g.yMaxM - y0) / g.cellM))); ++r)
      for (int c = std::max(0, int((x0 - g.xMinM) / g.cellM));
           c < std::min(g.width, int(std::ceil((x1 - g.xMinM) / g.cellM))); ++c) {
        const double x = g.centreX(c), y = g.centreY(r);
        if (!built.at<std::uint8_t>(r, c) || x < x0 || x >= x1 || y < y0 || y >= y1) continue;
        pts.emplace_back(float(x - x0), float(y - y0));
        const double h = 0.5 * g.cellM;
        const double gx = (height(x + h, y) - height(x - h, y)) / (2 * h),
                     gy = (height(x, y + h) - height(x, y - h)) / (2 * h);
        const double m = std::hypot(gx, gy), phi = std::atan2(gy, gx);
        c2 += m * std::cos(2 * phi), s2 += m * std::sin(2 * phi), slope += m;
      }
    if (pts.empty()) return;
    slope /= double(pts.size());
    double heading; // the streets' long axis, counter-clockwise from east
    if (slope > 0.03 && std::hypot(c2, s2) > 1e-9) {
      heading = 0.5 * std::atan2(s2, c2) + 0.5 * M_PI; // along the contours
    } else if (pts.size() >= 3) {
      const cv::RotatedRect box = cv::minAreaRect(pts);
      heading = box.angle * M_PI / 180.0 + (box.size.width < box.size.height ? 0.5 * M_PI : 0.0);
    } else {
      heading = 0;
    }
    scatter::Pcg32 rng(scatter::streamOf(o.seed, 0x544f574e /* TOWN */, std::uint64_t(d)));
    heading += rng.uniform(-0.06, 0.06);
    const double cu = std::cos(heading), su = std::sin(heading);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double reach = 0.75 * o.districtM;
    auto& mine = perDistrict[std::size_t(d)];
    std::size_t blocks = 0, lots = 0;
    const double lotBand = o.lotMaxM - o.lotMinM;
    for (double v = -reach - rng.uniform(0, o.blockDepthM); v < reach;) {
      const double depth = o.blockDepthM * rng.uniform(0.85, 1.15);
      for (double u = -reach - rng.uniform(0, o.blockLengthM); u < reach;) {
        const double length = o.blockLengthM * rng.uniform(0.75, 1.25);
        const double bu = u + 0.5 * length, bv = v + 0.5 * depth;
        const double bx = cx + cu * bu - su * bv, by = cy + su * bu + cu * bv;
        u += length + o.streetM;
        // Each block belongs to the district its centre is in.
        if (bx < x0 || bx >= x1 || by < y0 || by >= y1) continue;
        ++blocks;
        // Two rows of lots back to back, each fronting its street.
        for (int side = 0; side < 2; ++side) {
          const double half = 0.5 * depth;
          for (double lu = 0; lu + o.lotMinM <= length;) {
            double w = o.lotMinM + lotBand * rng.uniform();
            if (length - (lu + w) < o.lotMinM) w = length - lu; // the last lot takes the rest
            const double lotU = u - length - o.streetM + lu;
            lu += w;
            ++lots;
            const double r0 = rng.uniform(), r1 = rng.uniform(), r2 = rng.uniform(),
                         r3 = rng.uniform(), r4 = rng.uniform(), r5 = rng.uniform();
            if (r0 < o.emptyLotShare) continue;
            // Setbacks: row houses often share walls; yards behind.
            const double left = r1 < 0.5 ? 0.0 : 1.2 * r1, right = r2 < 0.5 ? 0.0 : 1.2 * r2;
            const double front = 3.0 * r3, back = 1.5 + 3.5 * r4;
            const double bw = w - left - right, bd = half - front - back;
            if (bw < 5.0 || bd < 5.0) continue;
            const double mu = lotU + left + 0.5 * bw;
            const double mv = side == 0 ? v + front + 0.5 * bd : v + depth - front - 0.5 * bd;
            town::Building b;
            b.x = float(cx + cu * mu - su * mv);
            b.y = float(cy + su * mu + cu * mv);
            b.widthM = float(bw);
            b.depthM = float(bd);
            b.headingRad = float(heading);
            const double share = onBuilt(b, 5);
            if (share < o.minOnBuilt) continue;
            double lo = 1e30, hi = -1e30;
            for (const auto& k : b.corners()) {
              const double h = height(k[0], k[1]);
              lo = std::min(lo, h), hi = std::max(hi, h);
            }
            if (hi - lo > 6.0) continue; // too steep for a house on one floor level
            // Storeys: the scene's weights, leaning taller deeper in the town.
            const double t = std::min(1.0, depthAt(b.x, b.y) / 300.0);
            std::array<double, 6> w6{};
            double sum = 0;
            for (int k = 0; k < 6; ++k)
              sum += w6[std::size_t(k)] = o.storeyWeights[std::size_t(k)] *
                                          (0.6 + 0.8 * t * k / 5.0 + 0.4 * (1 - t) * (5 - k) / 5.0);
            double pick = r5 * sum;
            int storeys = 6;
            for (int k = 0; k < 6; ++k)
              if ((pick -= w6[std::size_t(k)]) < 0) {
                storeys = k + 1;
                break;
              }
            b.storeys = std::uint8_t(storeys);
            const double tiled = std::min(1.0, o.tiledRoofShare * (storeys <= 2 ? 1.6 : 0.6));
            b.roof = rng.uniform() < tiled ? town::Roof::Tiled : town::Roof::Flat;
            b.wall = std::uint8_t(rng.next() % town::kWallColours.size());
            if (++laidOut > o.maxBuildings) {
              tooMany = true;
              return;
            }
            mine.push_back({b, onBuilt(b, 8)});
          }
        }
      }
      v += depth + o.streetM;
    }
    counts[std::size_t(d)] = {blocks, lots};
  });

  if (tooMany)
    throw InputError("town: the built land would hold more than town.max_buildings = " +
                     std::to_string(o.maxBuildings) +
                     " buildings; widen town.lot_width_m or town.block_m, or raise the limit");
  // Across district borders grids of different headings meet: the first
  // building placed keeps its ground (districts in order, so it is the same one
  // on any run).
  std::map<std::pair<int, int>, std::vector<std::size_t>> cells;
  for (std::size_t d = 0; d < perDistrict.size(); ++d) {
    out.blocks += counts[d][0];
    out.lots += counts[d][1];
    if (!perDistrict[d].empty()) ++out.districts;
    for (const Candidate& cand : perDistrict[d]) {
      const town::Building& b = cand.b;
      const auto corners = b.corners();
      double xlo = 1e30, xhi = -1e30, ylo = 1e30, yhi = -1e30;
      for (const auto& k : corners)
        xlo = std::min(xlo, k[0]), xhi = std::max(xhi, k[0]), ylo = std::min(ylo, k[1]),
        yhi = std::max(yhi, k[1]);
      const int c0 = int(std::floor(xlo / kCell)), c1 = int(std::floor(xhi / kCell)),
                r0 = int(std::floor(ylo / kCell)), r1 = int(std::floor(yhi / kCell));
      const Polygon mine = polygonOf(b);
      bool clash = false;
      // An OSM building: a corner or the centre inside it, or one of its points inside this one.
      for (int r = r0; r <= r1 && !clash && osm; ++r)
        for (int c = c0; c <= c1 && !clash; ++c) {
          const auto it = osmCells.find({c, r});
          if (it == osmCells.end()) continue;
          for (std::size_t k : it->second) {
            const town::Footprint& f = (*osm)[k];
            bool touch = town::footprintNear(f, b.x, b.y, 0);
            for (const auto& q : corners)
              touch = touch || town::footprintNear(f, q[0], q[1], 0);
            for (const auto& q : f.rings[0])
              touch = touch || b.near(q[0], q[1], 0);
            if (touch) {
              clash = true;
              break;
            }
          }
        }
      if (clash) {
        ++out.onOsm;
        continue;
      }
      for (int r = r0; r <= r1 && !clash; ++r)
        for (int c = c0; c <= c1 && !clash; ++c) {
          const auto it = cells.find({c, r});
          if (it == cells.end()) continue;
          for (std::size_t k : it->second)
            if (CGAL::do_intersect(mine, polygonOf(out.buildings[k]))) {
              clash = true;
              break;
            }
        }
      if (clash) {
        ++out.overlapping;
        continue;
      }
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c)
          cells[{c, r}].push_back(out.buildings.size());
      out.buildings.push_back(b);
      out.footprintM2 += CGAL::to_double(mine.area());
      out.onBuiltM2 += cand.onBuilt * b.areaM2();
      ++out.storeys[std::size_t(b.storeys - 1)];
      out.tiled += b.roof == town::Roof::Tiled;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void standOnGround(std::vector<town::Building>& buildings, const geo::TerrainSurface& ground,
                   double storeyM) {
  tbb::parallel_for(std::size_t(0), buildings.size(), [&](std::size_t i) {
    town::Building& b = buildings[i];
    double lo = ground.terrainM(b.x, b.y), hi = lo;
    for (const auto& k : b.corners()) {
      const double h = ground.terrainM(k[0], k[1]);
      lo = std::min(lo, h), hi = std::max(hi, h);
    }
    b.storeyDm = std::uint8_t(std::lround(storeyM * 10));
    b.baseM = float(lo - 0.3); // into the ground a little: no gap under a wall
    b.eavesM = float(hi + b.storeys * storeyM);
  });
}

CoverCleared clearBuildingsOfCover(Scattering& cover,
                                   const std::vector<town::Building>& buildings) {
  return clearCover(
      cover, buildings.size(),
      [&](std::size_t i) {
        std::array<double, 4> b{1e30, 1e30, -1e30, -1e30};
        for (const auto& k : buildings[i].corners())
          b = {std::min(b[0], k[0]), std::min(b[1], k[1]), std::max(b[2], k[0]),
               std::max(b[3], k[1])};
        return b;
      },
      [&](std::size_t i, double x, double y, double margin) {
        return buildings[i].near(x, y, margin);
      });
}

CoverCleared clearCover(Scattering& cover, std::size_t count,
                        const std::function<std::array<double, 4>(std::size_t)>& bounds,
                        const std::function<bool(std::size_t, double, double, double)>& near) {
  CoverCleared out;
  if (count == 0) return out;
  const scatter::RegionGrid& rg = cover.grass.regions;
  std::vector<std::vector<std::uint32_t>> inRegion(std::size_t(rg.count()));
  double reach = 0; // the widest collision disc
  for (const auto& p : cover.plants)
    reach = std::max(reach, double(p.radiusM));
  for (std::size_t i = 0; i < count; ++i) {
    const auto [xlo, ylo, xhi, yhi] = bounds(i);
    // As RegionGrid::indexOf: a tile's window starts inside the island.
    const auto col = [&](double x) {
      return std::clamp(int(std::floor((x - rg.xMinM) / rg.regionM)) - rg.col0, 0, rg.cols - 1);
    };
    const auto row = [&](double y) {
      return std::clamp(int(std::floor((rg.yMaxM - y) / rg.regionM)) - rg.row0, 0, rg.rows - 1);
    };
    const int c0 = col(xlo - reach), c1 = col(xhi + reach), r0 = row(yhi + reach),
              r1 = row(ylo - reach);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        inRegion[std::size_t(r * rg.cols + c)].push_back(std::uint32_t(i));
  }
  const auto hit = [&](int region, double x, double y, double margin) {
    for (std::uint32_t k : inRegion[std::size_t(region)])
      if (near(k, x, y, margin)) return true;
    return false;
  };
  const std::size_t before = cover.plants.size();
  std::erase_if(cover.plants, [&](const scatter::Plant& p) {
    return hit(rg.indexOf(p.x, p.y), p.x, p.y, p.radiusM);
  });
  out.plants = before - cover.plants.size();
  std::vector<std::size_t> removed(std::size_t(rg.count()), 0);
  tbb::parallel_for(0, rg.count(), [&](int r) {
    auto& list = cover.grass.perRegion[std::size_t(r)];
    if (inRegion[std::size_t(r)].empty()) return;
    const std::size_t n = list.size();
    std::erase_if(list, [&](const scatter::GrassInstance& gi) {
      const auto xy = cover.grass.position(r, gi);
      return hit(r, xy[0], xy[1], 0.0);
    });
    removed[std::size_t(r)] = n - list.size();
  });
  for (std::size_t n : removed)
    out.grass += n;
  return out;
}

} // namespace macchia
