#pragma once
// report.json: the contract every stage extends (docs/report.md).
#include "classify/coast.hpp"
#include "pipeline/build.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/osm_buildings.hpp"
#include "stages/osm_roads.hpp"
#include "stages/scattering.hpp"
#include "stages/texturing.hpp"
#include "stages/town.hpp"

#include <nlohmann/json.hpp>
#include <vector>

namespace macchia {

// "seed", "scene", "frame", "dem", "image".
nlohmann::ordered_json georefReport(const Scene& scene, const Georeferenced& geo);
// "classes": share of the valid image per class name (sums to 1).
nlohmann::ordered_json classesReport(const Classification& c);
nlohmann::ordered_json hazeReport(const Scene& scene, const Classification& c);
// report.json "classify": method, training labels, accuracy (docs/report.md).
nlohmann::ordered_json classifyReport(const Scene& scene, const Classification& c);
nlohmann::ordered_json accuracyReport(const classify::Accuracy& a,
                                      const classify::ClassSet& classes);
// "coast": sea_level_m, coast_height_m, rings, length_m, land_area_km2, sea_fraction.
nlohmann::ordered_json coastReport(const Scene& scene, const classify::Coast& coast);
// Inland water: the lakes, their levels and areas (docs/report.md water).
nlohmann::ordered_json waterReport(const Georeferenced& geo, const classify::Coast& coast);
nlohmann::ordered_json osmReport(const Scene& scene, const Georeferenced& geo);
// The sun of the scene's moment at the grid's centre ("source": "default" when
// the scene names no moment: the renderer's fixed sun).
nlohmann::ordered_json lightReport(const Scene& scene, const Georeferenced& geo);
// "splat": textures (name, file, tile_m, map, channel, mean colour), maps, coverage.
nlohmann::ordered_json splatReport(const Scene& scene, const Texturing& t);
// "plants": count per species (high cover, and grass instances); "scatter": per algorithm.
nlohmann::ordered_json plantsReport(const Scene& scene, const Scattering& s);
nlohmann::ordered_json scatterReport(const Scene& scene, const Scattering& s);
// High cover on the cells the image classifies as built or water (class map
// cells), per species, against scatter.garden_share.
nlohmann::ordered_json builtCoverReport(const Scene& scene, const Scattering& s,
                                        const Classification& classes);
// "cover": the canopy cover per land cover (canopy_check.hpp) — the share of
// its land pixels' area under the crowns as drawn.
nlohmann::ordered_json coverReport(const Scene& scene, const Scattering& s,
                                   const Classification& classes, const classify::Coast& coast);
// "buildings": the town on built land (stages/town.hpp).
nlohmann::ordered_json roadsReport(const OsmRoads& roads, const RoadsCleared& cleared);
nlohmann::ordered_json townReport(const Scene& scene, const Town& town, const CoverCleared& cleared,
                                  const OsmBuildings* osm, const CoverCleared& osmCleared);
// "mesh": triangles, vertices, tiles, lods, error_bound_m, max_error_m, rms_error_m, seconds.
nlohmann::ordered_json meshReport(const Meshing& m);
// "stages": per stage its seconds — the only place timings are written.
nlohmann::ordered_json stagesReport(const std::vector<StageRun>& runs);

} // namespace macchia
