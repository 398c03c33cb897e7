#pragma once
// The DEM's holes (8-connected nodata inside its rectangle) measured and
// decided one by one: sea, or a void on land to fill (stages/dem_nodata.hpp
// applies the verdicts).
//
// What tells the sea from a void on any product, without a hint:
//  - the sea runs off the map: a sea hole touches the scene edge, and it is
//    large against the frame (it holds a share of the grid or runs along the
//    frame for long stretches), where a void touching the edge is compact;
//  - the lowest part of its rim is among the lowest land of the whole DEM
//    (beaches, river mouths), even where most of the rim is cliff or where
//    the product lifts its shore pixels a few metres (SRTM v4.1's water mask);
//  - the land rises away from it: a few hundred metres inland from the rim
//    the ground stands higher than the rim, where the surface around a void
//    runs on across it, as high on one side as it is low on the other.
// A hole is sea when it touches the edge and either most of its rim lies at or
// below coast_height_m (a low shore), or it is large and its rim is low, or it
// is very large and the land rises away from it; a hole the image calls water
// is sea too. When the evidence is split on a large hole, the verdict says it
// is unsure and the build warns, naming the hole (docs/scene.md [dem]).
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"
#include "scene/scene.hpp"
#include "stages/hole_verdict.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

// What the image says of each hole: cells it covers and cells it calls water.
struct HoleImageCounts {
  std::vector<std::size_t> imaged, water; // per label
};

// Measures the holes of `z` (NaN inside the DEM's rectangle where demCells is
// kDemNodata; `labels` are their 8-connected components, 1..count, 0 elsewhere)
// and decides each by `options` (nodata_is, and the auto rule above).
std::vector<HoleVerdict> decideHoles(const geo::Grid<float>& z,
                                     const geo::Grid<std::uint8_t>& demCells,
                                     const std::vector<std::int32_t>& labels, int count,
                                     const geo::LocalFrame& frame, const DemOptions& options,
                                     const std::optional<HoleImageCounts>& image);

// A warning for report.json about a hole decided without certainty: where it
// is, how large, what was decided and what nodata_is would change.
std::string unsureHoleWarning(const HoleVerdict& h);

} // namespace macchia
