#pragma once
// What a build will take, known before its first stage: the grids' sizes,
// the plants and grass its species ask for, its peak memory and its time on
// this machine. Every limit a build can hit is checked from it up front
// (docs/scene.md "Limits"), naming the key, the estimate and the limit.
//
// The plants and grass come from the scene itself run on a coarse grid (at
// most kEstimateCells a side, the image resampled onto it): georeference,
// classes, the DEM's holes and lakes, the coast, the species' weights, and
// the scatter's own targets from them. Densities are per hectare, so the
// counts do not depend on the grid; the coarse grid smooths the weights, which
// moves a count by a few per cent (the sample: see the test).
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace macchia {

constexpr int kEstimateCells = 256;

struct BuildEstimate {
  std::size_t demCells = 0, imagePixels = 0, splatTexels = 0, grassCandidates = 0;
  double landKm2 = 0;              // above water, on the coarse grid
  std::size_t highCoverPlants = 0; // what the scatter's targets ask for
  std::size_t grassInstances = 0;
  std::vector<std::size_t> plantsPerSpecies; // per scene species (grass: instances)
  double memoryBytes = 0;                    // the build's peak, roughly
  double seconds = 0;                        // on a 2-core machine of this project's kind
  bool coarse = false; // plants and grass from the coarse run (else none asked)
};

// The estimate (runs the coarse scene: ~0.5 s). Throws InputError as a build would.
BuildEstimate estimateBuild(const Scene& scene, const GeorefPlan& plan);

// A part of the island's estimate: `cellShare` of its cells and `landShare` of
// its land (a tile of a tiled build: docs/tiling.md). The plants and grass
// follow the land, the grids the cells; densities vary over an island, so a
// tile's plants are the island's average for its land.
BuildEstimate estimatePart(const Scene& scene, const GeorefPlan& plan, const BuildEstimate& island,
                           double cellShare, double landShare);

// Throws InputError when the estimate is over a limit: scatter.max_plants, the
// machine's memory (`budgetBytes`, default its physical memory). Cheap upper
// bounds first: a scene they clear is not run coarse at all.
void checkBuildLimits(const Scene& scene, const GeorefPlan& plan, std::size_t budgetBytes = 0);

} // namespace macchia
