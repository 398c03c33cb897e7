#include "pipeline/report.hpp"

#include "geo/solar.hpp"
#include "models/plant_models.hpp"
#include "pipeline/canopy_check.hpp"

#include <cmath>

namespace macchia {

namespace {
// Rounded so reports stay readable and stable: 1e-9 degrees is 0.1 mm.
double r9(double v) {
  return std::round(v * 1e9) / 1e9;
}
double r3(double v) {
  return std::round(v * 1e3) / 1e3;
}
double r6(double v) {
  return std::round(v * 1e6) / 1e6;
}
} // namespace

nlohmann::ordered_json lightReport(const Scene& scene, const Georeferenced& geo) {
  const auto& moment = scene.light.moment();
  const double visibility = r3(scene.light.visibilityKm);
  if (!moment) return {{"source", "default"}, {"visibility_km", visibility}};
  const auto& g = geo.elevationM.spec();
  const geo::LonLat c =
      geo.frame.toLonLat(0.5 * (g.xMinM + g.xMaxM()), 0.5 * (g.yMinM() + g.yMaxM));
  const geo::SunPosition sun = geo::sunPosition(*moment, c.lat, c.lon);
  return {{"source", scene.light.datetime ? "light.datetime" : "image.acquired"},
          {"datetime_utc", moment->iso()},
          {"at_lon", r9(c.lon)},
          {"at_lat", r9(c.lat)},
          {"sun_azimuth_deg", r3(sun.azimuthDeg)},
          {"sun_elevation_deg", r3(sun.elevationDeg)},
          {"visibility_km", visibility}};
}

nlohmann::ordered_json georefReport(const Scene& scene, const Georeferenced& geo) {
  nlohmann::ordered_json j;
  j["scene"] = scene.name;
  j["seed"] = scene.seed;
  const auto& g = geo.elevationM.spec();
  j["frame"] = {
      {"origin_lat", r9(geo.frame.originLat())},
      {"origin_lon", r9(geo.frame.originLon())},
      {"projection", geo.frame.projection() == geo::Projection::Utm ? "utm" : "enu"},
      {"crs", geo.frame.crsName()},
      {"cell_m", g.cellM},
      {"width", g.width},
      {"height", g.height},
      {"x_min_m", r3(g.xMinM)},
      {"y_max_m", r3(g.yMaxM)},
      {"extent_lonlat",
       {r9(geo.extent.west), r9(geo.extent.south), r9(geo.extent.east), r9(geo.extent.north)}},
  };
  j["dem"] = {{"min_m", r3(geo.dem.minM)},
              {"max_m", r3(geo.dem.maxM)},
              {"nodata_sea_cells", geo.dem.nodataSeaCells},
              {"nodata_filled", geo.dem.nodataFilled},
              {"outside_cells", geo.dem.outsideCells},
              {"implausible_cells", geo.dem.implausibleCells},
              {"sources", geo.dem.sources}};
  // The holes as the nodata rule saw them, largest first (docs/report.md).
  nlohmann::ordered_json holes = nlohmann::ordered_json::array();
  for (const HoleVerdict& h : geo.dem.holes)
    holes.push_back({{"cells", h.cells},
                     {"area_km2", r6(h.areaKm2)},
                     {"lon", r6(h.centre.lon)},
                     {"lat", r6(h.centre.lat)},
                     {"edges", h.edges},
                     {"verdict", h.sea ? "sea" : "filled"},
                     {"sure", h.sure},
                     {"reason", h.reason},
                     {"grid_share", r6(h.gridShare)},
                     {"frame_share", r6(h.frameShare)},
                     {"rim_cells", h.rimCells},
                     {"rim_low_share", r6(h.lowRimShare)},
                     {"rim_low_m", r3(h.rimLowM)},
                     {"below_rim_share", r6(h.belowRimShare)},
                     {"rises_share", r6(h.risesShare)}});
  j["dem"]["holes"] = std::move(holes);
  if (geo.image) {
    const auto& s = geo.image->rgb.spec();
    j["image"] = {{"source", scene.georeference.image->pathsAsWritten[0]},
                  {"width", s.width},
                  {"height", s.height},
                  {"cell_m", s.cellM},
                  {"valid_fraction", r9(double(geo.image->validPixels) / double(s.cells()))}};
  }
  return j;
}

nlohmann::ordered_json classesReport(const Classification& c) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < c.classes.classes.size(); ++k)
    j[c.classes.classes[k].name] = r9(c.fractions[k]);
  return j;
}

nlohmann::ordered_json classifyReport(const Scene& scene, const Classification& c) {
  const auto& s = scene.classify;
  nlohmann::ordered_json j = {{"method", s.method == ClassifyMethod::Trained     ? "trained"
                                         : s.method == ClassifyMethod::Landcover ? "landcover"
                                         : s.method == ClassifyMethod::Osm       ? "osm"
                                                                                 : "hsv"}};
  if (s.landcover) {
    j["landcover"] = {{"path", scene.georeference.landcover->pathsAsWritten[0]},
                      {"codes", s.landcover->codes},
                      {"codes_mapped", s.landcover->classOf.size()}};
  }
  if (s.method == ClassifyMethod::Trained && s.trainingFrom != TrainingFrom::Labels) {
    j["training_from"] = s.trainingFrom == TrainingFrom::Osm ? "osm" : "landcover";
    j["landcover_interior_pixels"] = c.landcoverInterior;
    nlohmann::ordered_json per = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < c.trainingPerClass.size(); ++k)
      per[c.classes.classes[k].name] = c.trainingPerClass[k];
    j["training_pixels"] = per;
  } else if (s.training) {
    j["training"] = s.trainingAsWritten;
    nlohmann::ordered_json per = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < c.trainingPerClass.size(); ++k)
      per[c.classes.classes[k].name] = c.trainingPerClass[k];
    j["training_pixels"] = per;
  }
  if (c.accuracy.present()) j["accuracy"] = accuracyReport(c.accuracy, c.classes);
  return j;
}

nlohmann::ordered_json hazeReport(const Scene& scene, const Classification& c) {
  return {{"enabled", scene.classify.haze.enabled},
          {"dark_object", {c.haze.darkObject[0], c.haze.darkObject[1], c.haze.darkObject[2]}},
          {"subtracted", {r3(c.haze.haze[0]), r3(c.haze.haze[1]), r3(c.haze.haze[2])}},
          {"speckle_pixels_merged", c.speckleRemoved}};
}

nlohmann::ordered_json coastReport(const Scene& scene, const classify::Coast& coast) {
  return {{"sea_level_m", scene.sea.seaLevelM},
          {"coast_height_m", scene.sea.coastHeightM},
          {"rings", coast.rings},
          {"length_m", r3(coast.coastLengthM)},
          {"land_area_km2", r9(coast.landAreaM2 / 1e6)},
          {"sea_fraction", r9(coast.seaFraction)}};
}

nlohmann::ordered_json osmReport(const Scene& scene, const Georeferenced& geo) {
  const OsmLayer& o = *geo.osm;
  std::size_t tagged = 0;
  for (float v : o.landuse.values())
    tagged += std::isfinite(v);
  return {{"path", scene.georeference.osm->pathAsWritten},
          {"bounds_lonlat", {o.bounds.west, o.bounds.south, o.bounds.east, o.bounds.north}},
          {"extent", "the overlap of the DEM, the image (when given) and the extract's bounds"},
          {"areas", o.areas},
          {"lines", o.lines},
          {"nodes", o.nodes},
          {"landuse_areas", o.landuseAreas},
          {"landuse_tags", o.tags.size()},
          {"landuse_cell_share", o.landuse.values().empty()
                                     ? 0.0
                                     : r9(double(tagged) / double(o.landuse.values().size()))},
          {"coastline_ways", o.coastlineWays}};
}

nlohmann::ordered_json waterReport(const Georeferenced& geo, const classify::Coast& coast) {
  nlohmann::ordered_json items = nlohmann::ordered_json::array();
  double area = 0;
  for (std::size_t k = 0; k < geo.lakes.lakes.size(); ++k) {
    const Lake& l = geo.lakes.lakes[k];
    const double areaKm2 = k < coast.lakes.size() ? coast.lakes[k].areaM2 / 1e6 : l.areaKm2;
    area += areaKm2;
    items.push_back({{"id", k + 1},
                     {"level_m", r3(l.levelM)},
                     {"area_km2", r6(areaKm2)},
                     {"cells", l.cells},
                     {"lon", r6(l.centre.lon)},
                     {"lat", r6(l.centre.lat)},
                     {"source", l.source}});
  }
  return {
      {"lakes", {{"count", items.size()}, {"area_km2", r6(area)}, {"items", std::move(items)}}}};
}

nlohmann::ordered_json splatReport(const Scene& scene, const Texturing& t) {
  nlohmann::ordered_json j;
  j["cell_m"] = t.splat.grid.cellM;
  j["width"] = t.splat.grid.width;
  j["height"] = t.splat.grid.height;
  j["x_min_m"] = t.splat.grid.xMinM;
  j["y_max_m"] = t.splat.grid.yMaxM;
  j["maps"] = t.splat.maps.size();
  j["image_blend"] = scene.texturing.imageBlend;
  j["detail_tint"] = scene.texturing.detailTint;
  if (t.delit) {
    const auto& d = *t.delit;
    j["albedo"] = {{"file", "albedo.png"},
                   {"acquisition_sun_azimuth_deg", r3(d.sunAzimuthDeg)},
                   {"acquisition_sun_elevation_deg", r3(d.sunElevationDeg)},
                   {"image_hillshade_r", r3(d.imageHillshadeR)},
                   {"albedo_hillshade_r", r3(d.albedoHillshadeR)},
                   {"albedo_hillshade_r_within_class", r3(d.albedoHillshadeRWithinClass)}};
  }
  j["textures"] = nlohmann::ordered_json::array();
  nlohmann::ordered_json coverage = nlohmann::ordered_json::object();
  nlohmann::ordered_json zero = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < t.textures.size(); ++k) {
    const TextureDef& d = scene.texturing.textures[k];
    const auto& m = t.textures[k].meanSrgb;
    j["textures"].push_back(
        {{"name", d.name},
         {"file", "textures/" + d.name + ".png"},
         {"source", d.procedural ? "procedural:" + texturing::proceduralNames()[std::size_t(d.kind)]
                                 : d.pathAsWritten},
         {"tile_m", d.tileM},
         {"map", k / 4},
         {"channel", k % 4},
         {"mean_colour", {r3(m[0]), r3(m[1]), r3(m[2])}}});
    coverage[d.name] = r9(t.splat.coverage[k]);
    if (t.splat.everywhereZero[k]) zero.push_back(d.name);
  }
  j["coverage"] = coverage;
  j["zero_weight_textures"] = zero;
  j["fallback"] = scene.texturing.textures[std::size_t(scene.texturing.fallback)].name;
  j["uncovered_fraction"] = r9(t.splat.uncoveredFraction);
  return j;
}

nlohmann::ordered_json plantsReport(const Scene& scene, const Scattering& s) {
  std::vector<std::size_t> n(scene.scatter.species.size(), 0);
  for (const auto& p : s.plants)
    ++n[p.species];
  for (const auto& r : s.grass.perRegion)
    for (const auto& g : r)
      ++n[std::size_t(s.grass.speciesOf(g))];
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < scene.scatter.species.size(); ++i)
    j[scene.scatter.species[i].def.name] = n[i];
  return j;
}

nlohmann::ordered_json builtCoverReport(const Scene& scene, const Scattering& s,
                                        const Classification& classes) {
  const geo::Grid<std::uint8_t>& m = classes.classMap;
  const geo::GridSpec& g = m.spec();
  std::vector<std::size_t> n(scene.scatter.species.size(), 0), water(n.size(), 0);
  std::size_t builtCells = 0;
  for (std::uint8_t v : m.values())
    builtCells += v < classes.classes.classes.size() &&
                  classes.classes.classes[v].cover == classify::Cover::Built;
  for (const auto& p : s.plants) {
    const int c = int(std::floor((p.x - g.xMinM) / g.cellM)),
              r = int(std::floor((g.yMaxM - p.y) / g.cellM));
    if (c < 0 || r < 0 || c >= g.width || r >= g.height) continue;
    const std::uint8_t v = m(c, r);
    if (v >= classes.classes.classes.size()) continue;
    const classify::Cover cover = classes.classes.classes[v].cover;
    n[p.species] += cover == classify::Cover::Built;
    water[p.species] += cover == classify::Cover::Water;
  }
  nlohmann::ordered_json per = nlohmann::ordered_json::object(),
                         wet = nlohmann::ordered_json::object();
  std::size_t total = 0, totalWet = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!scene.scatter.species[i].def.highCover()) continue;
    per[scene.scatter.species[i].def.name] = n[i];
    wet[scene.scatter.species[i].def.name] = water[i];
    total += n[i], totalWet += water[i];
  }
  const double ha = double(builtCells) * g.cellM * g.cellM / 1e4;
  return {{"garden_share", scene.scatter.gardenShare},
          {"built_ha", std::round(ha * 100) / 100},
          {"plants_on_built", total},
          {"plants_on_built_per_ha", ha > 0 ? std::round(total / ha * 100) / 100 : 0.0},
          {"plants_on_built_by_species", per},
          {"plants_on_water", totalWet},
          {"plants_on_water_by_species", wet}};
}

nlohmann::ordered_json coverReport(const Scene& scene, const Scattering& s,
                                   const Classification& classes, const classify::Coast& coast) {
  std::vector<scatter::SpeciesDef> defs;
  std::vector<std::vector<std::array<float, 2>>> outlines;
  for (const auto& sp : scene.scatter.species) {
    defs.push_back(sp.def);
    outlines.emplace_back();
    if (sp.def.highCover())
      outlines.back() = models::crownOutline(models::makePlantModel(
          sp.def, models::archetypeOf(sp.model, sp.def), models::modelSeed(sp.def.name)));
  }
  std::vector<int> pixelCover(256, -1);
  for (std::size_t k = 0; k < classes.classes.classes.size() && k < 256; ++k)
    pixelCover[k] = int(classes.classes.classes[k].cover);
  const auto share =
      canopyByCover(s.plants, defs, outlines, classes.classMap, pixelCover, coast.sea);
  nlohmann::ordered_json canopy = nlohmann::ordered_json::object(),
                         area = nlohmann::ordered_json::object();
  for (int k = 0; k < classify::kCoverCount; ++k) {
    const CanopyShare& c = share[std::size_t(k)];
    if (c.pixels == 0) continue;
    const std::string name(classify::coverName(classify::Cover(k)));
    canopy[name] = std::round(c.fraction() * 1e4) / 1e4;
    area[name] = std::round(c.areaM2 / 1e4 * 100) / 100;
  }
  return {{"canopy", canopy}, {"canopy_land_ha", area}, {"canopy_raster_m", 0.5}};
}

nlohmann::ordered_json roadsReport(const OsmRoads& roads, const RoadsCleared& cleared) {
  const OsmRoadStats& s = roads.stats;
  nlohmann::ordered_json byClass = nlohmann::ordered_json::object(),
                         bySurface = nlohmann::ordered_json::object();
  for (const auto& [k, v] : s.lengthByClassM)
    byClass[k] = r3(v);
  for (const auto& [k, v] : s.lengthBySurfaceM)
    bySurface[k] = r3(v);
  return {{"count", s.drawn},
          {"ways", s.ways},
          {"tunnels_not_drawn", s.tunnels},
          {"bridges", s.bridges},
          {"bad_tags", s.badTags},
          {"length_km", r3(s.lengthM / 1e3)},
          {"length_m_by_class", byClass},
          {"length_m_by_surface", bySurface},
          {"plants_removed", cleared.plants},
          {"grass_removed", cleared.grass},
          {"generated_buildings_removed", cleared.buildings},
          {"seconds", r3(s.seconds)}};
}

nlohmann::ordered_json townReport(const Scene& scene, const Town& t, const CoverCleared& cleared,
                                  const OsmBuildings* osm, const CoverCleared& osmCleared) {
  nlohmann::ordered_json storeys = nlohmann::ordered_json::object();
  double sum = 0;
  for (std::size_t k = 0; k < t.storeys.size(); ++k) {
    storeys[std::to_string(k + 1)] = t.storeys[k];
    sum += double(k + 1) * double(t.storeys[k]);
  }
  const double n = double(t.buildings.size());
  const auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
  const auto ha = [](double m2) { return std::round(m2 / 1e4 * 100) / 100; };
  std::size_t osmDrawn = 0;
  nlohmann::ordered_json o;
  if (osm) {
    const OsmBuildingStats& s = osm->stats;
    for (const town::Footprint& f : osm->footprints)
      osmDrawn += f.drawn && !f.pool;
    o = {{"count", osmDrawn},
         {"polygons", s.shapes},
         {"parts", s.parts},
         {"outlines_with_parts", s.outlinesHidden},
         {"no_area", s.noArea},
         {"on_too_steep_ground", s.steepGround},
         {"footprint_ha", ha(s.footprintM2)},
         {"height_tagged", s.heightTagged},
         {"levels_tagged", s.levelsTagged},
         {"roof_tagged", s.roofTagged},
         {"colour_tagged", s.colourTagged},
         {"bad_tags", s.badTags},
         {"heights_clipped", s.heightsClipped},
         {"max_height_m", kMaxOsmBuildingM},
         {"roofs", {{"flat", s.roofs[0]}, {"hipped", s.roofs[1]}, {"gabled", s.roofs[2]}}},
         {"hipped_drawn_flat", s.skeletonFallbacks},
         {"plants_removed", osmCleared.plants},
         {"grass_removed", osmCleared.grass},
         {"seconds", r3(s.seconds)}};
  }
  return {{"count", t.buildings.size() + osmDrawn},
          {"osm", osm ? o : nlohmann::ordered_json(nullptr)},
          {"generated",
           {{"count", t.buildings.size()},
            {"footprint_ha", ha(t.footprintM2)},
            {"districts_left_to_osm", t.osmDistricts},
            {"dropped_on_osm", t.onOsm}}},
          {"built_ha", std::round(t.builtAreaM2 / 1e4 * 100) / 100},
          {"footprint_ha", std::round(t.footprintM2 / 1e4 * 100) / 100},
          {"footprint_fraction", t.builtAreaM2 > 0 ? r4(t.footprintM2 / t.builtAreaM2) : 0.0},
          {"on_built_fraction", t.footprintM2 > 0 ? r4(t.onBuiltM2 / t.footprintM2) : 0.0},
          {"storeys", storeys},
          {"mean_storeys", n > 0 ? r4(sum / n) : 0.0},
          {"tiled_roof_share", n > 0 ? r4(double(t.tiled) / n) : 0.0},
          {"storey_m", scene.town.storeyM},
          {"districts", t.districts},
          {"blocks", t.blocks},
          {"lots", t.lots},
          {"dropped_overlapping", t.overlapping},
          {"plants_removed", cleared.plants},
          {"grass_removed", cleared.grass},
          {"seconds", r3(t.seconds)}};
}

nlohmann::ordered_json scatterReport(const Scene& scene, const Scattering& s) {
  nlohmann::ordered_json j;
  j["region_m"] = scene.scatter.regionM;
  j["regions"] = {s.grass.regions.cols, s.grass.regions.rows};
  j["grid"] = {{"seconds", r3(s.gridSeconds)},
               {"cell_m", scene.scatter.grassCellM},
               {"candidates", s.grass.candidates},
               {"instances", s.grass.total()}};
  j["collision"] = {{"seconds", r3(s.collisionSeconds)},
                    {"target", s.collisionStats.target},
                    {"placed", s.collisionStats.placed},
                    {"attempts", s.collisionStats.attempts},
                    {"sorts_rejected_by_collision", s.collisionStats.rejectedByCollision}};
  if (scene.scatter.survival)
    j["survival"] = {{"seconds", r3(s.survivalSeconds)},
                     {"iterations", scene.scatter.survivalIterations},
                     {"plants", s.plants.size()},
                     {"seeds_dropped", s.survivalStats.seedsDropped},
                     {"seeds_off_area", s.survivalStats.seedsOffArea},
                     {"seeds_without_room", s.survivalStats.seedsWithoutRoom},
                     {"died_in_competition", s.survivalStats.diedInCompetition},
                     {"died_of_age", s.survivalStats.diedOfAge}};
  j["high_cover"] = scene.scatter.survival ? "survival" : "collision";
  // density_per_ha is the density at the end: what the weights ask for
  // against what stands.
  std::vector<std::size_t> placed = s.placedPerSpecies;
  placed.resize(scene.scatter.species.size(), 0);
  nlohmann::ordered_json density = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < scene.scatter.species.size(); ++i) {
    const auto& d = scene.scatter.species[i].def;
    if (!d.highCover() || scene.scatter.species[i].planted) continue; // scatter.crops has those
    const std::size_t want = i < s.expectedPerSpecies.size() ? s.expectedPerSpecies[i] : 0;
    density[d.name] = {{"density_per_ha", d.densityPerHa},
                       {"expected", want},
                       {"placed", placed[i]},
                       {"placed_over_expected",
                        want > 0 ? std::round(double(placed[i]) / double(want) * 1e4) / 1e4 : 0.0}};
  }
  j["density"] = density;
  return j;
}

nlohmann::ordered_json meshReport(const Meshing& m) {
  const auto& t = m.mesh;
  nlohmann::ordered_json lodTriangles = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < t.boundsM.size(); ++k)
    lodTriangles.push_back(t.triangles(int(k)));
  return {{"triangles", t.triangles()},
          {"vertices", t.vertices()},
          {"tiles", t.tiles.size()},
          {"tile_grid", {t.cols, t.rows}},
          {"tile_m", t.tileM},
          {"lods", t.boundsM.size()},
          {"lod_error_bounds_m", t.boundsM},
          {"lod_triangles", lodTriangles},
          {"error_bound_m", t.boundsM.empty() ? 0.0 : t.boundsM[0]},
          {"max_error_m", std::round(t.maxErrorM * 1e6) / 1e6},
          {"rms_error_m", std::round(t.rmsErrorM * 1e6) / 1e6},
          {"seconds", r3(m.seconds)}};
}

nlohmann::ordered_json stagesReport(const std::vector<StageRun>& runs) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const StageRun& r : runs) {
    j[r.name] = {{"seconds", r3(r.seconds)}, {"reused", r.reused}, {"peak_rss_mb", r.peakRssMb}};
    if (r.reused) j[r.name]["computed_seconds"] = r3(r.computedSeconds);
  }
  return j;
}

} // namespace macchia
