#pragma once
// Stage 3: the sea and the coastline (PIPELINE.md §3).
#include "classify/coast.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"

#include <optional>

namespace macchia {

classify::Coast reconstructCoastline(const CoastOptions& options, const Georeferenced& geo,
                                     const std::optional<Classification>& classes);

} // namespace macchia
