#include "scatter/grass_scatter.hpp"

#include "scatter/random.hpp"

#include <cmath>
#include <stdexcept>
#include <tbb/parallel_for.h>

namespace macchia::scatter {

GrassField scatterGrass(const CoverField& field, const std::vector<int>& grassSpecies,
                        const RegionGrid& regions, const GrassSettings& s, std::uint64_t seed) {
  GrassField out;
  out.regions = regions;
  out.perRegion.resize(std::size_t(regions.count()));
  out.species = grassSpecies;
  if (grassSpecies.empty()) return out;
  // The lattice is the island's, from its north-west corner: a window of it
  // (a tile) draws the same cells with the same streams.
  const double gx = regions.xMinM, gy = regions.yMaxM;
  const int nx = int(std::floor(regions.widthM / s.cellM)),
            ny = int(std::floor(regions.heightM / s.cellM));
  std::vector<std::size_t> candidates(std::size_t(regions.count()), 0);
  const int k = int(grassSpecies.size());
  if (k > 16) throw std::invalid_argument("scatterGrass: at most 16 grass species (4 bits)");
  tbb::parallel_for(0, regions.count(), [&](int region) {
    const int rc = region % regions.cols, rr = region / regions.cols;
    // The grass cells whose centres lie in this region.
    const double x0 = regions.x0(rc), y1 = regions.y1(rr);
    const int i0 = std::max(0, int(std::ceil((x0 - gx) / s.cellM - 0.5)));
    const int i1 = std::min(nx, int(std::ceil((x0 + regions.regionM - gx) / s.cellM - 0.5)));
    const int j0 = std::max(0, int(std::ceil((gy - y1) / s.cellM - 0.5)));
    const int j1 = std::min(ny, int(std::ceil((gy - y1 + regions.regionM) / s.cellM - 0.5)));
    Pcg32 rng(streamOf(seed, 0x4752415353ull /* GRASS */, regions.islandIndex(region)));
    std::vector<double> w(static_cast<std::size_t>(k));
    auto& dst = out.perRegion[std::size_t(region)];
    const double step = GrassInstance::kSteps / regions.regionM;
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) {
        const double x = gx + (i + rng.uniform()) * s.cellM;
        const double y = gy - (j + rng.uniform()) * s.cellM;
        const double u = rng.uniform();
        const std::uint32_t bits = rng.next();
        ++candidates[std::size_t(region)];
        if (!field.onLand(x, y)) continue;
        double total = 0;
        for (int q = 0; q < k; ++q)
          total += (w[q] = field.weight(grassSpecies[q], x, y));
        const double grow = std::min(1.0, s.density * total);
        if (!(u < grow)) continue;
        // Roulette: u / grow is uniform in [0, 1) given that grass grows.
        double pick = (u / grow) * total, acc = 0;
        int chosen = k - 1;
        for (int q = 0; q < k; ++q) {
          acc += w[q];
          if (pick < acc) {
            chosen = q;
            break;
          }
        }
        const int gu = int(std::clamp((x - x0) * step, 0.0, step * regions.regionM - 1));
        const int gv = int(std::clamp((y1 - y) * step, 0.0, step * regions.regionM - 1));
        const GrassInstance gi = GrassInstance::make(gu, gv, chosen, int(bits & 255u) >> 4);
        dst.push_back(gi);
      }
  });
  for (std::size_t c : candidates)
    out.candidates += c;
  return out;
}

} // namespace macchia::scatter
