#pragma once
// report.json: the contract every stage extends (docs/report.md).
#include <nlohmann/json.hpp>
#include <vector>

#include "pipeline/build.hpp"
#include "stages/georeference.hpp"

namespace macchia {

// "seed", "scene", "frame", "dem", "image".
nlohmann::ordered_json georefReport(const Scene& scene, const Georeferenced& geo);
// "stages": per stage its seconds — the only place timings are written.
nlohmann::ordered_json stagesReport(const std::vector<StageRun>& runs);

} // namespace macchia
