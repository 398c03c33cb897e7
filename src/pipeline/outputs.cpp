#include "pipeline/outputs.hpp"

#include "classify/accuracy_chart.hpp"
#include "classify/preview.hpp"
#include "export/plant_inventory.hpp"
#include "geo/geojson.hpp"
#include "geo/geotiff.hpp"
#include "geo/hillshade.hpp"
#include "io/image_file.hpp"
#include "io/png_file.hpp"
#include "mesh/gltf_writer.hpp"
#include "models/plant_models.hpp"
#include "pipeline/class_previews.hpp"
#include "pipeline/previews.hpp"
#include "scatter/cover_files.hpp"
#include "scatter/plot.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

namespace macchia {

namespace {
io::Image8 toImage(const geo::Grid<geo::Rgb8>& g) {
  return rgbImage(g, nullptr);
}

} // namespace

ConcurrentWrites::~ConcurrentWrites() {
  try {
    jobs_.wait();
  } catch (...) {
    // Only reached while another error unwinds the build: that one is reported.
  }
}

ReliefPictures::ReliefPictures(const Georeferenced& geo, const classify::Coast& coast)
    : geo_(geo)
    , coast_(coast) {}

ReliefPictures::~ReliefPictures() = default;

std::shared_ptr<const io::Image8> ReliefPictures::at(double seaLevelM) {
  for (const auto& [level, picture] : made_)
    if (level == seaLevelM) return picture;
  if (!shade_) shade_ = std::make_unique<geo::Grid<std::uint8_t>>(geo::hillshade(geo_.elevationM));
  auto picture = std::make_shared<const io::Image8>(
      reliefPreview(geo_.elevationM, *shade_, seaLevelM, &coast_.wet()));
  made_.emplace_back(seaLevelM, picture);
  return picture;
}

void writeGeorefOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                        const SkyView* sky, ConcurrentWrites& writes, ReliefPictures& relief) {
  auto tiff = [&](const char* name, const geo::Grid<float>& band, geo::GeoTiffOptions o) {
    writes.run([path = bundle.path(name), &band, &geo, o] {
      geo::writeGeoTiff(path, {&band}, geo.frame, o);
    });
  };
  geo::GeoTiffOptions demOpts;
  demOpts.description = "Macchia DEM in the local frame, metres above sea level";
  tiff("dem_local.tif", geo.elevationM, demOpts);
  geo::GeoTiffOptions slopeOpts;
  slopeOpts.description = "Macchia slope, degrees";
  tiff("slope.tif", geo.terrain.slopeDeg, slopeOpts);
  geo::GeoTiffOptions aspectOpts;
  aspectOpts.description = "Macchia aspect, degrees clockwise from true north (NaN: flat)";
  aspectOpts.nodata = std::numeric_limits<double>::quiet_NaN();
  tiff("aspect.tif", geo.terrain.aspectDeg, aspectOpts);
  // Computed once here, not each time a renderer opens the bundle (a second on an island).
  geo::GeoTiffOptions skyOpts;
  skyOpts.description =
      "Macchia sky-view factor: share of the sky the terrain leaves open, 255 = 1";
  if (sky) // a build stopped at the coast has none
    writes.run([path = bundle.path("sky_view.tif"), sky, &geo, skyOpts] {
      geo::writeGeoTiff(path, {&sky->open}, geo.frame, skyOpts);
    });
  if (geo.image) {
    writes.run([path = bundle.path("image_local.tif"), &geo] {
      geo::Grid<std::uint8_t> r(geo.image->rgb.spec()), g(r.spec()), b(r.spec()), a(r.spec());
      for (std::size_t i = 0; i < r.values().size(); ++i) {
        const geo::Rgb8 v = geo.image->rgb.values()[i];
        r.values()[i] = v.r, g.values()[i] = v.g, b.values()[i] = v.b;
        a.values()[i] = geo.image->valid.values()[i] ? 255 : 0;
      }
      geo::GeoTiffOptions imgOpts;
      imgOpts.alpha = true;
      geo::writeGeoTiff(path, {&r, &g, &b, &a}, geo.frame, imgOpts);
    });
    writes.run([path = bundle.path("image_local.png"), &geo] {
      io::writeImage(path, rgbImage(geo.image->rgb, &geo.image->valid));
    });
  }
  if (scene.output.hillshade) {
    // Sea in blue exactly where the one sea mask says so; land tinted by its
    // height above the sea.
    writes.run([path = bundle.path("hillshade.png"), picture = relief.at(scene.sea.seaLevelM)] {
      io::writeImage(path, *picture);
    });
  }
}

void writeTexturingOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Texturing& t) {
  for (const texturing::Texture& tex : t.textures)
    io::writeImage(bundle.path("textures/" + tex.name + ".png"), tex.width, tex.height, 3,
                   reinterpret_cast<const std::uint8_t*>(tex.pixels.data()));
  const geo::GridSpec& g = t.splat.grid;
  for (std::size_t m = 0; m < t.splat.maps.size(); ++m) {
    const auto& map = t.splat.maps[m];
    const std::string name = "splat_" + std::to_string(m);
    io::writeImage(bundle.path(name + ".png"), g.width, g.height, 4, map.data());
    std::vector<geo::Grid<std::uint8_t>> ch(4, geo::Grid<std::uint8_t>(g));
    for (std::size_t i = 0; i < g.cells(); ++i)
      for (int c = 0; c < 4; ++c)
        ch[std::size_t(c)].values()[i] = map[i * 4 + std::size_t(c)];
    geo::GeoTiffOptions o;
    o.description = "Macchia splat map " + std::to_string(m) + ": texture weights, 255 = 1";
    geo::writeGeoTiff(bundle.path(name + ".tif"), {&ch[0], &ch[1], &ch[2], &ch[3]}, geo.frame, o);
  }
  io::writeImage(bundle.path("colormap.png"), toImage(t.splat.colourMap));
  geo::Grid<std::uint8_t> r(g), gr(g), b(g);
  for (std::size_t i = 0; i < g.cells(); ++i) {
    const geo::Rgb8 v = t.splat.colourMap.values()[i];
    r.values()[i] = v.r, gr.values()[i] = v.g, b.values()[i] = v.b;
  }
  geo::GeoTiffOptions o;
  o.description = "Macchia colour map: weighted mean texture colours";
  geo::writeGeoTiff(bundle.path("colormap.tif"), {&r, &gr, &b}, geo.frame, o);
  if (t.delit) {
    const auto& a = t.delit->albedo;
    io::writeImage(bundle.path("albedo.png"), toImage(a));
    geo::Grid<std::uint8_t> ar(a.spec()), ag(a.spec()), ab(a.spec());
    for (std::size_t i = 0; i < a.spec().cells(); ++i) {
      const geo::Rgb8 v = a.values()[i];
      ar.values()[i] = v.r, ag.values()[i] = v.g, ab.values()[i] = v.b;
    }
    geo::GeoTiffOptions ao;
    ao.description = "Macchia de-lit albedo: the haze-corrected image over its acquisition "
                     "sun's shading (sRGB)";
    geo::writeGeoTiff(bundle.path("albedo.tif"), {&ar, &ag, &ab}, geo.frame, ao);
  }
}

void writeScatterOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                         const classify::Coast& coast, const Scattering& sc,
                         const geo::TerrainSurface& ground) {
  std::vector<scatter::SpeciesDef> defs;
  std::vector<std::string> names;
  for (const auto& s : scene.scatter.species)
    defs.push_back(s.def), names.push_back(s.def.name);
  static const char* kKinds[] = {"grass", "shrub", "tree", "rock"};

  // species.json: what the renderer and the exports need to draw each species.
  {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& sp : scene.scatter.species) {
      const auto& d = sp.def;
      j.push_back({{"name", d.name},
                   {"kind", kKinds[int(d.kind)]},
                   {"model", d.highCover() ? models::archetypeName(models::archetypeOf(sp.model, d))
                                           : "grass"},
                   {"height_m", {d.heightMinM, d.heightMaxM}},
                   {"radius_m", d.radiusM},
                   {"crown_radius_m", {d.crownMin(), d.crownMax()}},
                   {"colour", {d.colour[0], d.colour[1], d.colour[2]}}});
    }
    io::writeFileAtomic(bundle.path("species.json"), j.dump(2) + "\n");
  }
  // plants.bin: what the renderer draws, region by region, on the drawn ground.
  {
    const auto& rg = sc.grass.regions;
    std::vector<std::size_t> first(std::size_t(rg.count()) + 1, 0);
    for (const scatter::Plant& p : sc.plants)
      ++first[std::size_t(rg.indexOf(p.x, p.y)) + 1];
    for (std::size_t r = 1; r < first.size(); ++r)
      first[r] += first[r - 1];
    std::vector<std::vector<scatter::PlantInstance>> perRegion(std::size_t(rg.count()));
    for (std::size_t r = 0; r + 1 < first.size(); ++r)
      perRegion[r].resize(first[r + 1] - first[r]);
    std::vector<std::size_t> at(first.begin(), first.end() - 1);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> slot(sc.plants.size());
    for (std::size_t i = 0; i < sc.plants.size(); ++i) {
      const auto r = std::size_t(rg.indexOf(sc.plants[i].x, sc.plants[i].y));
      slot[i] = {std::uint32_t(r), std::uint32_t(at[r]++ - first[r])};
    }
    tbb::parallel_for(std::size_t(0), sc.plants.size(), [&](std::size_t i) {
      const scatter::Plant& p = sc.plants[i];
      const auto& d = defs[p.species];
      const double scale = p.radiusM / d.radiusM;
      perRegion[slot[i].first][slot[i].second] =
          scatter::plantInstance(rg, int(slot[i].first), p, ground.terrainM(p.x, p.y),
                                 p.heightM * scale, scatter::crownRadiusM(d, p));
    });
    scatter::writePlantsFile(bundle.path("plants.bin"), rg, perRegion, names);
  }
  // Grass: every instance in grass.bin; a per-region summary in grass_regions.csv.
  scatter::writeGrassFile(bundle.path("grass.bin"), sc.grass, names);
  {
    std::string f = "region,col,row,x_min_m,y_max_m,count";
    std::vector<int> grassSpecies;
    for (std::size_t i = 0; i < defs.size(); ++i)
      if (!defs[i].highCover()) grassSpecies.push_back(int(i)), f.append(",").append(defs[i].name);
    f += "\n";
    const auto& rg = sc.grass.regions;
    for (int r = 0; r < rg.count(); ++r) {
      std::vector<std::size_t> per(defs.size(), 0);
      for (const auto& g : sc.grass.perRegion[std::size_t(r)])
        ++per[std::size_t(sc.grass.speciesOf(g))];
      char buf[160];
      std::snprintf(buf, sizeof buf, "%d,%d,%d,%.3f,%.3f,%zu", r, r % rg.cols, r / rg.cols,
                    rg.x0(r % rg.cols), rg.y1(r / rg.cols),
                    sc.grass.perRegion[std::size_t(r)].size());
      f += buf;
      for (int s : grassSpecies)
        f.append(",").append(std::to_string(per[std::size_t(s)]));
      f += "\n";
    }
    io::writeFileAtomic(bundle.path("grass_regions.csv"), f);
  }
  // The paper's Fig. 4 on a window of the scene: centred on the region with the
  // most high cover (or the scene centre).
  scatter::PlotWindow w;
  w.sizeM = scene.output.plotWindowM;
  {
    const auto& rg = sc.grass.regions;
    std::vector<std::size_t> count(std::size_t(rg.count()), 0);
    for (const auto& p : sc.plants)
      ++count[std::size_t(rg.indexOf(p.x, p.y))];
    const auto best = std::max_element(count.begin(), count.end()) - count.begin();
    const geo::GridSpec& g = geo.elevationM.spec();
    double cx = 0.5 * (g.xMinM + g.xMaxM()), cy = 0.5 * (g.yMinM() + g.yMaxM);
    if (!sc.plants.empty()) {
      cx = rg.x0(int(best) % rg.cols) + 0.5 * rg.regionM;
      cy = rg.y1(int(best) / rg.cols) - 0.5 * rg.regionM;
    }
    w.x0 = cx - 0.5 * w.sizeM;
    w.y1 = cy + 0.5 * w.sizeM;
  }
  io::writeImage(bundle.path("scatter_grid.png"),
                 toImage(scatter::plotGrass(w, sc.grass, scene.scatter.grassCellM, defs,
                                            coast.wet(), "grass: jittered grid, roulette wheel")));
  io::writeImage(bundle.path("scatter_collision.png"),
                 toImage(scatter::plotPlants(w, sc.collisionOnly, defs, coast.wet(),
                                             "high cover: random placement with collisions")));
  io::writeImage(
      bundle.path("scatter_survival.png"),
      toImage(scatter::plotPlants(w, sc.plants, defs, coast.wet(),
                                  scene.scatter.survival ? "high cover: survival simulation"
                                                         : "high cover (survival off)")));
}

void writeTownOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Town& town,
                      double storeyM, const std::vector<town::Footprint>* osm) {
  town::writeBuildingsFile(bundle.path("buildings.bin"), town.buildings);
  if (osm) town::writeFootprintsFile(bundle.path("footprints.bin"), *osm);
  std::vector<geo::Feature> features;
  features.reserve(town.buildings.size() + (osm ? osm->size() : 0));
  const auto r2 = [](double v) { return std::round(v * 100.0) / 100.0; };
  const auto hex = [](const std::array<std::uint8_t, 3>& c) {
    char h[8];
    std::snprintf(h, sizeof h, "#%02x%02x%02x", c[0], c[1], c[2]);
    return std::string(h);
  };
  for (const town::Building& b : town.buildings) {
    geo::Feature f;
    f.kind = geo::Feature::Kind::Polygon;
    f.parts.emplace_back();
    for (const auto& c : b.corners())
      f.parts[0].push_back({c[0], c[1]});
    f.properties = {{"source", std::string("generated")},
                    {"storeys", std::int64_t(b.storeys)},
                    {"height_m", r2(b.storeys * storeyM + b.ridgeM())},
                    {"base_m", r2(b.baseM)},
                    {"eaves_m", r2(b.eavesM)},
                    {"roof", std::string(b.roof == town::Roof::Tiled ? "tiled" : "flat")},
                    {"wall", hex(town::kWallColours[b.wall])},
                    {"area_m2", r2(b.areaM2())}};
    features.push_back(std::move(f));
  }
  std::vector<geo::Feature> pools;
  for (const town::Footprint& b : osm ? *osm : std::vector<town::Footprint>{}) {
    geo::Feature f;
    f.kind = geo::Feature::Kind::Polygon;
    for (const town::Ring2& r : b.rings) {
      f.parts.emplace_back();
      for (const auto& p : r)
        f.parts.back().push_back({p[0], p[1]});
    }
    if (b.pool) {
      f.properties = {{"osm_id", b.osmId},
                      {"osm_type", std::string(b.relation ? "relation" : "way")},
                      {"level_m", r2(b.topM)},
                      {"area_m2", r2(b.areaM2())}};
      pools.push_back(std::move(f));
      continue;
    }
    f.properties = {{"source", std::string("osm")},
                    {"osm_id", b.osmId},
                    {"osm_type", std::string(b.relation ? "relation" : "way")},
                    {"part", std::int64_t(b.part)},
                    {"drawn", std::int64_t(b.drawn)},
                    {"storeys", std::int64_t(b.storeys)},
                    {"height_m", r2(b.topM - (b.baseM + 0.3))},
                    {"base_m", r2(b.baseM)},
                    {"bottom_m", r2(b.bottomM)},
                    {"eaves_m", r2(b.eavesM)},
                    {"top_m", r2(b.topM)},
                    {"roof", std::string(town::roofShapeName(b.roof))},
                    {"wall", hex(b.wall)},
                    {"roof_colour", hex(b.roofColour)},
                    {"height_tagged", std::int64_t(b.heightTagged)},
                    {"levels_tagged", std::int64_t(b.levelsTagged)},
                    {"area_m2", r2(b.areaM2())}};
    features.push_back(std::move(f));
  }
  geo::writeGeoJson(bundle.path("buildings.geojson"), features, geo.frame, "buildings");
  if (!pools.empty()) geo::writeGeoJson(bundle.path("pools.geojson"), pools, geo.frame, "pools");
}

void writeRoadOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                      const std::vector<town::Road>& roads) {
  town::writeRoadsFile(bundle.path("roads.bin"), roads);
  std::vector<geo::Feature> features;
  features.reserve(roads.size());
  const auto r2 = [](double v) { return std::round(v * 100.0) / 100.0; };
  for (const town::Road& r : roads) {
    geo::Feature f;
    f.kind = geo::Feature::Kind::LineString;
    f.parts.emplace_back();
    for (const auto& p : r.line)
      f.parts[0].push_back({p[0], p[1]});
    f.properties = {{"osm_id", r.osmId},
                    {"highway", r.highway},
                    {"width_m", r2(r.widthM)},
                    {"surface", std::string(town::surfaceName(r.surface))},
                    {"bridge", std::int64_t(r.bridge)},
                    {"length_m", r2(r.lengthM())}};
    features.push_back(std::move(f));
  }
  geo::writeGeoJson(bundle.path("roads.geojson"), features, geo.frame, "roads");
}

InventoryPaths claimInventory(io::OutputBundle& bundle, const InventoryFormats& formats) {
  return {bundle.path("plants.gpkg"), formats.csv ? bundle.path("plants.csv") : "",
          formats.geojson ? bundle.path("plants.geojson") : ""};
}

void writePlantInventory(const InventoryPaths& paths, const Scene& scene, const Georeferenced& geo,
                         const Scattering& sc, const geo::TerrainSurface& ground) {
  std::vector<scatter::SpeciesDef> defs;
  for (const auto& s : scene.scatter.species)
    defs.push_back(s.def);
  exporting::writePlantsGeoPackage(paths.gpkg, sc.plants, defs, geo.frame);
  if (!paths.csv.empty())
    exporting::writePlantsCsv(paths.csv, sc.plants, defs, geo.frame, geo.elevationM, ground);
  if (!paths.geojson.empty())
    exporting::writePlantsGeoJson(paths.geojson, sc.plants, defs, geo.frame);
}

void writeMeshOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Meshing& m,
                      const std::optional<Texturing>& texturing) {
  mesh::GltfOptions o;
  o.name = "terrain";
  if (texturing) o.baseColourPng = io::encodePng(toImage(texturing->splat.colourMap));
  o.frame = mesh::GltfFrame{geo.frame.originLat(), geo.frame.originLon(), geo.frame.crsName()};
  mesh::writeTerrainGlb(bundle.path("terrain.glb"), m.mesh, o);
}

void writeClassOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                       const Classification& c) {
  geo::GeoTiffOptions o;
  o.nodata = classify::kNoClass;
  o.description = "Macchia land-cover classes (see the category names)";
  o.colourTable.assign(256, {0, 0, 0, 0});
  for (std::size_t k = 0; k < c.classes.classes.size(); ++k) {
    const auto& col = c.classes.classes[k].colour;
    o.colourTable[k] = {col[0], col[1], col[2], 255};
    o.categoryNames.push_back(c.classes.classes[k].name);
  }
  geo::writeGeoTiff(bundle.path("classes.tif"), {&c.classMap}, geo.frame, o);
  bundle.path("classes.tif.aux.xml"); // GDAL wrote the class names there (PAM)
  writeClassPreview(bundle.path("classes.png"), c);
  if (c.accuracy.present()) writeAccuracyPreview(bundle.path("classes_accuracy.png"), c);
  if (!geo.image) return; // a land-cover map's classes alone: no haze to show
  char before[96], after[160];
  std::snprintf(before, sizeof before, "before: image as read");
  std::snprintf(after, sizeof after, "after: haze removed (R %.0f, G %.0f, B %.0f)", c.haze.haze[0],
                c.haze.haze[1], c.haze.haze[2]);
  io::writeImage(bundle.path("haze_before_after.png"),
                 toImage(classify::sideBySide(geo.image->rgb, before, c.corrected, after,
                                              &geo.image->valid, previewScale(c.classMap.spec()))));
}

void writeCoastOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                       const classify::Coast& coast, const std::optional<Classification>& classes,
                       ConcurrentWrites& writes, ReliefPictures& relief) {
  // The shoreline over the image (or the relief when there is none).
  if (geo.image) {
    writes.run([path = bundle.path("coast.png"), &geo, &coast, &classes] {
      const geo::Grid<geo::Rgb8>& base = classes ? classes->corrected : geo.image->rgb;
      const geo::Grid<geo::Rgb8> drawn =
          classify::drawShoreline(base, base.spec(), coast.land, previewScale(base.spec()));
      io::writePng(path, drawn.width(), drawn.height(), 3,
                   reinterpret_cast<const std::uint8_t*>(drawn.values().data()));
    });
  } else {
    writes.run([path = bundle.path("coast.png"), picture = relief.at(0.0), &geo, &coast] {
      const geo::GridSpec& spec = geo.elevationM.spec();
      geo::Grid<geo::Rgb8> base(spec);
      for (std::size_t i = 0; i < base.values().size(); ++i)
        base.values()[i] = {picture->pixels[3 * i], picture->pixels[3 * i + 1],
                            picture->pixels[3 * i + 2]};
      const geo::Grid<geo::Rgb8> drawn =
          classify::drawShoreline(std::move(base), spec, coast.land, previewScale(spec));
      io::writePng(path, drawn.width(), drawn.height(), 3,
                   reinterpret_cast<const std::uint8_t*>(drawn.values().data()));
    });
  }
  geo::GeoTiffOptions o;
  o.description = "Macchia sea mask: 1 sea, 0 land";
  writes.run([path = bundle.path("sea_mask.tif"), &coast, &geo, o] {
    geo::writeGeoTiff(path, {&coast.sea}, geo.frame, o);
  });
  // Every water cell: the sea, and each lake by number (report.json water.lakes);
  // bytes unless there are more lakes than a byte numbers.
  geo::GeoTiffOptions wm;
  wm.description = "Macchia water: 0 land, 1 sea, k + 1 lake k (report.json water.lakes)";
  writes.run([path = bundle.path("water_mask.tif"), &coast, &geo, wm] {
    auto waterOf = [&](std::size_t i) -> unsigned {
      return coast.sea.values()[i]                                 ? 1u
             : coast.lakeIds.empty() || !coast.lakeIds.values()[i] ? 0u
                                                                   : coast.lakeIds.values()[i] + 1u;
    };
    if (coast.lakes.size() <= 253) {
      geo::Grid<std::uint8_t> water(coast.sea.spec(), 0);
      for (std::size_t i = 0; i < water.values().size(); ++i)
        water.values()[i] = std::uint8_t(waterOf(i));
      geo::writeGeoTiff(path, {&water}, geo.frame, wm);
    } else {
      geo::Grid<std::uint16_t> water(coast.sea.spec(), 0);
      for (std::size_t i = 0; i < water.values().size(); ++i)
        water.values()[i] = std::uint16_t(waterOf(i));
      geo::writeGeoTiff(path, {&water}, geo.frame, wm);
    }
  });
  geo::GeoTiffOptions d;
  d.description = "Macchia distance to the shoreline, metres: > 0 on land, < 0 at sea";
  writes.run([path = bundle.path("shore_distance.tif"), &coast, &geo, d] {
    geo::writeGeoTiff(path, {&coast.distanceToShoreM}, geo.frame, d);
  });
  writes.run([path = bundle.path("coast.geojson"), &coast, &geo] {
    std::vector<geo::Feature> features;
    const geo::GridSpec& g = geo.elevationM.spec();
    for (std::size_t i = 0; i < coast.land.size(); ++i) {
      const geo::RegionPolygon& p = coast.land[i];
      geo::Feature f;
      f.kind = geo::Feature::Kind::Polygon;
      f.parts.push_back(p.outer.points);
      double area = p.outer.areaM2();
      for (const geo::Ring& h : p.holes) {
        f.parts.push_back(h.points);
        area -= h.areaM2();
      }
      f.properties = {
          {"kind", std::string("land")}, {"id", std::int64_t(i)}, {"area_km2", area / 1e6}};
      features.push_back(std::move(f));
    }
    geo::Feature line;
    line.kind = geo::Feature::Kind::MultiLineString;
    for (const geo::RegionPolygon& p : coast.land) {
      for (auto& part : classify::coastParts(p.outer, g))
        line.parts.push_back(std::move(part));
      for (const geo::Ring& h : p.holes) {
        auto pts = h.points;
        pts.push_back(pts.front());
        line.parts.push_back(std::move(pts));
      }
    }
    line.properties = {{"kind", std::string("coastline")}, {"length_km", coast.coastLengthM / 1e3}};
    if (!line.parts.empty()) features.push_back(std::move(line));
    // Each lake's water, at its level.
    for (std::size_t k = 0; k < coast.lakes.size(); ++k) {
      const classify::LakeShore& l = coast.lakes[k];
      for (const geo::RegionPolygon& p : l.water) {
        geo::Feature f;
        f.kind = geo::Feature::Kind::Polygon;
        f.parts.push_back(p.outer.points);
        for (const geo::Ring& h : p.holes)
          f.parts.push_back(h.points);
        f.properties = {{"kind", std::string("water")},
                        {"water", std::string("lake")},
                        {"lake", std::int64_t(k + 1)},
                        {"level_m", l.levelM},
                        {"area_km2", l.areaM2 / 1e6}};
        if (k < geo.lakes.lakes.size())
          f.properties.push_back({"source", geo.lakes.lakes[k].source});
        features.push_back(std::move(f));
      }
    }
    geo::writeGeoJson(path, features, geo.frame, "coast");
  });
}

} // namespace macchia
