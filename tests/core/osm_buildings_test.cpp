// OpenStreetMap's buildings (issue 37). On Monaco, checked against the extract
// read apart (OGR straight from the file, GDAL's own configuration): the
// buildings whose centre is on land in the frame are in buildings.geojson with
// their OSM id and their footprint area. On a fixture, the tags Monaco lacks:
// heights in metres and feet, levels, roof shapes and colours, a courtyard,
// building:parts, a tower past 300 m, a height that is no number.
#include "geo/error.hpp"
#include "geo/terrain_surface.hpp"
#include "stages/osm_buildings.hpp"
#include "support/gltf_check.hpp"
#include "support/osm_support.hpp"
#include "support/test_support.hpp"
#include "town/footprints.hpp"
#include "town/roads.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>
#include <set>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

OGRSpatialReference wgs84() {
  OGRSpatialReference s;
  s.SetWellKnownGeogCS("WGS84");
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

// buildings.geojson's OSM features by "way 123" / "relation 45": their
// properties, and their area in `srs` (square metres).
struct Feature {
  nlohmann::json props;
  double areaM2 = 0;
};
std::map<std::string, std::vector<Feature>> osmFeatures(const fs::path& geojson,
                                                        const OGRSpatialReference& srs) {
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(geojson.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("cannot open " + geojson.string());
  const OGRSpatialReference ll = wgs84();
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&ll, &srs));
  std::map<std::string, std::vector<Feature>> out;
  for (auto& f : *ds->GetLayer(0)) {
    if (std::string(f->GetFieldAsString("source")) != "osm") continue;
    Feature x;
    for (const char* k : {"osm_type", "roof", "wall", "roof_colour"})
      x.props[k] = f->GetFieldAsString(k);
    for (const char* k : {"part", "drawn", "storeys", "height_tagged", "levels_tagged"})
      x.props[k] = f->GetFieldAsInteger64(k);
    for (const char* k : {"height_m", "base_m", "bottom_m", "eaves_m", "top_m", "area_m2"})
      x.props[k] = f->GetFieldAsDouble(k);
    std::unique_ptr<OGRGeometry> g(f->GetGeometryRef()->clone());
    g->transform(ct.get());
    x.areaM2 = g->toPolygon()->get_Area();
    out[x.props["osm_type"].get<std::string>() + " " + f->GetFieldAsString("osm_id")].push_back(
        std::move(x));
  }
  return out;
}

} // namespace

// >= 98 % of the extract's buildings whose centre is on land in the frame are
// in buildings.geojson with their OSM id, with >= 95 % of their footprint
// area; footprints.bin draws them.
TEST(OsmBuildings, monacosBuildingsAreInTheBundleWithTheirIdsAndArea) {
  const fs::path out = test::monacoBundle();
  const test::ByteRaster sea = test::readByteRaster(out / "sea_mask.tif");
  const auto ours = osmFeatures(out / "buildings.geojson", sea.srs);
  const std::unique_ptr<GDALDataset> ds = test::openExtract(test::monacoExtract());
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const OGRSpatialReference ll = wgs84();
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&ll, &sea.srs));
  std::size_t expected = 0, found = 0, all = 0;
  double area = 0, foundArea = 0;
  std::set<std::string> pools; // swimming pools on land in the frame
  std::set<std::string> ourPools;
  {
    std::unique_ptr<GDALDataset> p(
        GDALDataset::Open((out / "pools.geojson").c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    ASSERT_TRUE(p);
    ASSERT_TRUE(p->GetLayer(0)->GetSpatialRef());
    for (auto& f : *p->GetLayer(0))
      ourPools.insert(std::string(f->GetFieldAsString("osm_type")) + " " +
                      std::to_string(f->GetFieldAsInteger64("osm_id")));
  }
  for (auto& f : *ds->GetLayerByName("multipolygons")) {
    if (std::string(f->GetFieldAsString("leisure")) == "swimming_pool") {
      std::unique_ptr<OGRGeometry> g(f->GetGeometryRef()->clone());
      OGRPoint c;
      if (g->transform(ct.get()) == OGRERR_NONE && g->Centroid(&c) == OGRERR_NONE &&
          sea.at(c.getX(), c.getY()) == 0) {
        const bool way = f->IsFieldSetAndNotNull(f->GetFieldIndex("osm_way_id"));
        pools.insert(std::string(way ? "way " : "relation ") +
                     f->GetFieldAsString(way ? "osm_way_id" : "osm_id"));
      }
    }
    const int k = f->GetFieldIndex("building");
    if (k < 0 || !f->IsFieldSetAndNotNull(k)) continue;
    ++all;
    std::unique_ptr<OGRGeometry> g(f->GetGeometryRef()->clone());
    if (g->transform(ct.get()) != OGRERR_NONE) continue;
    OGRPoint c;
    if (g->Centroid(&c) != OGRERR_NONE || sea.at(c.getX(), c.getY()) != 0) continue;
    const bool way = f->IsFieldSetAndNotNull(f->GetFieldIndex("osm_way_id"));
    const std::string id = std::string(way ? "way " : "relation ") +
                           f->GetFieldAsString(way ? "osm_way_id" : "osm_id");
    ++expected;
    const double a = wkbFlatten(g->getGeometryType()) == wkbMultiPolygon
                         ? g->toMultiPolygon()->get_Area()
                         : g->toPolygon()->get_Area();
    area += a;
    const auto it = ours.find(id);
    if (it == ours.end()) continue;
    ++found;
    double mine = 0;
    for (const Feature& x : it->second)
      mine += x.areaM2;
    foundArea += std::min(mine, a);
  }
  CPLPopErrorHandler();
  std::printf("extract buildings %zu, on land in the frame %zu, in buildings.geojson %zu "
              "(%.2f %% of %.1f ha)\n",
              all, expected, found, 100 * foundArea / area, area / 1e4);
  EXPECT_GT(expected, 20000u);
  EXPECT_GE(double(found), 0.98 * double(expected));
  EXPECT_GE(foundArea, 0.95 * area);
  std::size_t poolsFound = 0;
  for (const std::string& id : pools)
    poolsFound += ourPools.count(id);
  std::printf("swimming pools on land in the frame %zu (pools.geojson: %zu), in it %zu\n",
              pools.size(), ourPools.size(), poolsFound);
  EXPECT_GT(pools.size(), 300u);
  EXPECT_GE(double(poolsFound), 0.95 * double(pools.size()));
  // Each drawn one has its mesh, standing on the ground: its walls from under
  // the lowest ground to over the highest.
  const auto fp = town::readFootprintsFile((out / "footprints.bin").string());
  const auto j = nlohmann::json::parse(test::readFile(out / "report.json"));
  std::size_t drawn = 0;
  std::size_t poolMeshes = 0;
  for (const auto& f : fp) {
    if (!f.drawn) continue;
    if (f.pool) {
      // Flat water at its level, over the ground round it.
      std::size_t water = 0;
      for (const auto& v : f.vertices)
        if (v.kind == town::FaceKind::Water) {
          ++water;
          EXPECT_NEAR(v.z, f.topM, 1e-4) << f.osmId;
        }
      poolMeshes += water > 0;
      continue;
    }
    ++drawn;
    ASSERT_FALSE(f.indices.empty()) << f.osmId;
    float lo = 1e30f, hi = -1e30f;
    for (const auto& v : f.vertices)
      lo = std::min(lo, v.z), hi = std::max(hi, v.z);
    EXPECT_NEAR(lo, f.bottomM, 1e-3) << f.osmId;
    EXPECT_NEAR(hi, f.topM, 1e-3) << f.osmId;
  }
  EXPECT_EQ(j["buildings"]["osm"]["count"], drawn);
  EXPECT_EQ(j["water"]["pools"]["count"], poolMeshes);
  EXPECT_EQ(j["export"]["osm_buildings"], drawn); // pools in the same mesh, not counted
  EXPECT_EQ(test::validateGltf(out / "scene.glb")["errors"], 0);
  // The generated town only where OSM has no building: none within a district of one.
  EXPECT_LT(j["buildings"]["generated"]["count"].get<double>(), 0.01 * double(drawn));
  EXPECT_GT(j["buildings"]["generated"]["districts_left_to_osm"].get<int>(), 100);
}

TEST(OsmBuildings, aFixturesTagsGiveHeightsRoofsColoursCourtyardsAndParts) {
  const fs::path dir = test::freshDir("osm_buildings_fixture");
  test::writeFile(dir / "s.toml",
                  "[dem]\npath = \"" + (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                      "\"\n[osm]\npath = \"" +
                      (test::sourceDir() / "tests/data/osm/buildings.osm").string() +
                      "\"\n[frame]\ncell_m = 10\n");
  const auto r =
      test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const test::ByteRaster sea = test::readByteRaster(dir / "out/sea_mask.tif");
  auto ours = osmFeatures(dir / "out/buildings.geojson", sea.srs);
  auto one = [&](const std::string& id) -> nlohmann::json {
    EXPECT_EQ(ours[id].size(), 1u) << id;
    return ours[id].empty() ? nlohmann::json() : ours[id][0].props;
  };
  // Heights count from the lowest ground (base_m + 0.3).
  auto ground = [](const nlohmann::json& p) { return p["base_m"].get<double>() + 0.3; };
  const auto flat = one("way 1001");
  EXPECT_NEAR(flat["top_m"].get<double>() - ground(flat), 25.0, 0.01);
  EXPECT_EQ(flat["roof"], "flat");
  EXPECT_EQ(flat["wall"], "#aabbcc");
  EXPECT_EQ(flat["height_tagged"], 1);
  const auto gabled = one("way 1002");
  EXPECT_EQ(gabled["roof"], "gabled");
  EXPECT_EQ(gabled["storeys"], 4);
  EXPECT_EQ(gabled["levels_tagged"], 1);
  EXPECT_NEAR(gabled["top_m"].get<double>() - gabled["eaves_m"].get<double>(), 3.0, 0.01);
  EXPECT_EQ(gabled["roof_colour"], "#b23c32"); // "red" in our table
  EXPECT_EQ(one("way 1003")["roof"], "hipped");
  // The courtyard: 40 x 30 m less 20 x 10 m.
  const auto court = one("relation 2001");
  EXPECT_NEAR(court["area_m2"].get<double>(), 1000.0, 10.0);
  EXPECT_NEAR(ours["relation 2001"][0].areaM2, 1000.0, 10.0);
  EXPECT_NEAR(court["top_m"].get<double>() - ground(court), 12.0, 0.01);
  // The outline with parts is not drawn; the part on columns starts 10 m up.
  EXPECT_EQ(one("way 1005")["drawn"], 0);
  const auto tower = one("way 1006");
  EXPECT_EQ(tower["part"], 1);
  EXPECT_EQ(tower["drawn"], 1);
  EXPECT_NEAR(tower["bottom_m"].get<double>() - ground(tower), 10.0, 0.01);
  EXPECT_NEAR(tower["top_m"].get<double>() - ground(tower), 40.0, 0.01);
  EXPECT_NEAR(one("way 1008")["top_m"].get<double>() - ground(one("way 1008")), 300.0, 0.01);
  EXPECT_NEAR(one("way 1010")["top_m"].get<double>() - ground(one("way 1010")), 30.48, 0.01);
  EXPECT_EQ(one("way 1009")["height_tagged"], 0);
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  const auto& o = j["buildings"]["osm"];
  EXPECT_EQ(o["polygons"], 10);
  EXPECT_EQ(o["count"], 9);
  EXPECT_EQ(o["parts"], 2);
  EXPECT_EQ(o["outlines_with_parts"], 1);
  EXPECT_EQ(o["heights_clipped"], 1);
  EXPECT_EQ(o["bad_tags"], 1);
  EXPECT_EQ(o["roofs"]["gabled"], 1);
  EXPECT_GE(o["roofs"]["hipped"].get<int>(), 1);

  // The meshes: each roof over its walls, the gable's ridge along the long
  // side at the top, the hip roof's apex at the top, walls facing out.
  const auto fp = town::readFootprintsFile((dir / "out/footprints.bin").string());
  std::map<std::int64_t, const town::Footprint*> byId;
  for (const auto& f : fp)
    byId[f.osmId] = &f;
  ASSERT_TRUE(byId.count(1002) && byId.count(1003) && byId.count(2001));
  for (const auto& f : fp) {
    if (!f.drawn) continue;
    const auto b = f.bounds();
    const double cx = 0.5 * (b[0] + b[2]), cy = 0.5 * (b[1] + b[3]);
    double roofArea = 0;
    for (std::size_t t = 0; t < f.indices.size(); t += 3) {
      const auto& a = f.vertices[f.indices[t]];
      const auto& p = f.vertices[f.indices[t + 1]];
      const auto& q = f.vertices[f.indices[t + 2]];
      if (a.kind == town::FaceKind::Wall) {
        // Outward: the normal points away from the centre (the fixture's are convex).
        if (f.rings.size() == 1) EXPECT_GT((a.x - cx) * a.nx + (a.y - cy) * a.ny, 0) << f.osmId;
        EXPECT_NEAR(a.nz, 0, 1e-5);
        continue;
      }
      EXPECT_GT(a.nz, 0.1) << f.osmId; // roofs face up
      roofArea += 0.5 * std::abs((p.x - a.x) * (q.y - a.y) - (p.y - a.y) * (q.x - a.x));
    }
    EXPECT_NEAR(roofArea, f.areaM2(), 0.01 * f.areaM2()) << f.osmId; // covers the footprint
  }
  const town::Footprint& g = *byId[1002];
  double along = 0, across = 0;
  for (const auto& v : g.vertices)
    if (std::abs(v.z - g.topM) < 1e-3) {
      along = std::max(along, std::abs(double(v.x) - 0.5 * (g.bounds()[0] + g.bounds()[2])));
      across = std::max(across, std::abs(double(v.y) - 0.5 * (g.bounds()[1] + g.bounds()[3])));
    }
  EXPECT_NEAR(along, 8.0, 0.3); // the ridge runs the 16 m side, east-west
  EXPECT_LT(across, 0.3);
  const town::Footprint& h = *byId[1003];
  EXPECT_GT(h.topM, h.eavesM + 1.0);
  std::size_t apex = 0;
  for (const auto& v : h.vertices)
    apex += std::abs(v.z - h.topM) < 1e-3;
  EXPECT_GT(apex, 0u); // the square's hip roof meets in a point at the top
}

// footprints.bin and roads.bin read back as written, and a damaged file —
// cut anywhere, a byte changed anywhere — is an InputError naming it, never a
// crash or a read past its end.
TEST(OsmBuildings, footprintsAndRoadsFilesRoundTripAndDamageIsAClearError) {
  const fs::path out = test::monacoBundle();
  const fs::path dir = test::freshDir("osm_files_damage");
  // Small files cut from Monaco's: its first 60 footprints and roads.
  {
    auto f = town::readFootprintsFile((out / "footprints.bin").string());
    EXPECT_GT(f.size(), 2000u);
    f.resize(60);
    town::writeFootprintsFile((dir / "small_footprints.bin").string(), f);
    auto r = town::readRoadsFile((out / "roads.bin").string());
    EXPECT_GT(r.size(), 2000u);
    r.resize(60);
    town::writeRoadsFile((dir / "small_roads.bin").string(), r);
  }
  for (const char* name : {"footprints.bin", "roads.bin"}) {
    const fs::path small = dir / (std::string("small_") + name);
    const std::string bytes = test::readFile(small);
    ASSERT_GT(bytes.size(), 1000u);
    auto read = [&](const fs::path& p) {
      return std::string(name) == "footprints.bin" ? town::readFootprintsFile(p.string()).size()
                                                   : town::readRoadsFile(p.string()).size();
    };
    EXPECT_EQ(read(small), 60u) << name;
    // Written again from what was read: the same bytes.
    if (std::string(name) == "footprints.bin") {
      town::writeFootprintsFile((dir / name).string(), town::readFootprintsFile(small.string()));
    } else {
      town::writeRoadsFile((dir / name).string(), town::readRoadsFile(small.string()));
    }
    EXPECT_EQ(test::readFile(dir / name), bytes) << name;
    auto errorOf = [&](const std::string& damaged) {
      test::writeFile(dir / "damaged.bin", damaged);
      try {
        read(dir / "damaged.bin");
        return std::string();
      } catch (const InputError& e) {
        return std::string(e.what());
      }
    };
    EXPECT_NE(errorOf(bytes.substr(0, 10)).find("truncated"), std::string::npos) << name;
    EXPECT_NE(errorOf("XX" + bytes.substr(2)).find("wrong magic"), std::string::npos) << name;
    EXPECT_NE(errorOf(bytes + "x").find("after its last"), std::string::npos) << name;
    // Cut at 200 places, and 200 bytes set to 0xff: an error or a file that reads.
    for (int k = 1; k <= 200; ++k) {
      const std::size_t at = bytes.size() * std::size_t(k) / 201;
      const std::string cut = errorOf(bytes.substr(0, at));
      EXPECT_NE(cut.find("damaged.bin"), std::string::npos) << name << " cut at " << at;
      std::string flipped = bytes;
      flipped[at] = char(0xff);
      const std::string e = errorOf(flipped);
      if (!e.empty()) EXPECT_NE(e.find("damaged.bin"), std::string::npos) << e;
    }
  }
}

// A polygon over more ground rise than a building stands on (200 m) is not
// drawn, so footprints.bin stays within its reader's limits; a building
// beside it on the same slope is.
TEST(OsmBuildings, aPolygonOverAHillsideIsNotDrawnAndTheFileStaysReadable) {
  struct Slope final : geo::TerrainSurface {
    Slope()
        : TerrainSurface(0.0) {}
    double terrainM(double x, double) const override { return 0.5 * x; } // 50 % grade
  };
  OsmLayer layer;
  auto square = [](double x0, double side) {
    return std::vector<geo::LocalXY>{{x0, 0}, {x0 + side, 0}, {x0 + side, side}, {x0, side}};
  };
  layer.buildings.push_back({1, false, false, {{{"building", "yes"}}}, {square(0, 20)}});
  layer.buildings.push_back({2, false, false, {{{"building", "yes"}}}, {square(100, 600)}});
  OsmBuildings b = osmBuildings(layer, {}, 30.0);
  ASSERT_EQ(b.footprints.size(), 2u);
  standFootprintsOnGround(b, Slope());
  ASSERT_EQ(b.footprints.size(), 1u);
  EXPECT_EQ(b.footprints[0].osmId, 1);
  EXPECT_EQ(b.stats.steepGround, 1u);
  const fs::path dir = test::freshDir("osm_steep");
  town::writeFootprintsFile((dir / "f.bin").string(), b.footprints);
  EXPECT_EQ(town::readFootprintsFile((dir / "f.bin").string()).size(), 1u);
}
