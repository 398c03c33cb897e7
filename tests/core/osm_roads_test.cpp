// OpenStreetMap's streets and paths (issue 37). On Monaco, against the
// extract read apart (OGR straight from the file, GDAL's own configuration):
// every highway in the frame but tunnels and covered ways is in
// roads.geojson, their length within 2 % of the extract's clipped to the
// frame, and no plant, grass or generated building stands on one. On a
// fixture, the tags Monaco lacks: width, lanes, surfaces, a bridge.
#include "bundle/bundle.hpp"
#include "support/osm_support.hpp"
#include "support/test_support.hpp"
#include "town/roads.hpp"

#include <cmath>
#include <fstream>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>
#include <set>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

struct Frame {
  OGRSpatialReference srs;
  std::unique_ptr<OGRPolygon> box;
};

// The bundle's grid as a polygon in its own CRS (sea_mask.tif).
Frame frameOf(const fs::path& bundle) {
  const test::ByteRaster sea = test::readByteRaster(bundle / "sea_mask.tif");
  const double x0 = sea.gt[0], y1 = sea.gt[3], x1 = sea.gt[0] + sea.gt[1] * sea.w,
               y0 = sea.gt[3] + sea.gt[5] * sea.h;
  Frame f;
  f.srs = sea.srs;
  OGRLinearRing ring;
  for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}})
    ring.addPoint(x, y);
  f.box = std::make_unique<OGRPolygon>();
  f.box->addRing(&ring);
  return f;
}

std::unique_ptr<OGRCoordinateTransformation> fromLonLat(const OGRSpatialReference& to) {
  OGRSpatialReference ll;
  ll.SetWellKnownGeogCS("WGS84");
  ll.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return std::unique_ptr<OGRCoordinateTransformation>(OGRCreateCoordinateTransformation(&ll, &to));
}

double lengthOf(const OGRGeometry& g) {
  switch (wkbFlatten(g.getGeometryType())) {
  case wkbLineString:
    return g.toLineString()->get_Length();
  case wkbMultiLineString:
    return g.toMultiLineString()->get_Length();
  case wkbGeometryCollection: {
    double l = 0;
    for (const OGRGeometry* p : *g.toGeometryCollection())
      l += lengthOf(*p);
    return l;
  }
  default:
    return 0;
  }
}

struct Way {
  std::int64_t id = 0;
  std::string highway;
  bool hidden = false; // tunnel or covered
  double clippedM = 0;
  std::vector<std::array<double, 2>> local; // lon/lat points in the frame's local metres
};

// The extract's highway lines, clipped to the frame (OGR).
std::vector<Way> extractWays(const fs::path& osm, const Frame& f,
                             const bundle::SceneBundle* local) {
  const std::unique_ptr<GDALDataset> ds = test::openExtract(osm);
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const auto ct = fromLonLat(f.srs);
  std::vector<Way> out;
  for (auto& feat : *ds->GetLayerByName("lines")) {
    const int k = feat->GetFieldIndex("highway");
    if (k < 0 || !feat->IsFieldSetAndNotNull(k)) continue;
    Way w;
    w.id = feat->GetFieldAsInteger64("osm_id");
    w.highway = feat->GetFieldAsString(k);
    const std::string other = feat->GetFieldAsString("other_tags");
    w.hidden = (other.find("\"tunnel\"=>") != std::string::npos &&
                other.find("\"tunnel\"=>\"no\"") == std::string::npos) ||
               other.find("\"covered\"=>\"yes\"") != std::string::npos;
    const OGRLineString* ls = feat->GetGeometryRef()->toLineString();
    if (local)
      for (int i = 0; i < ls->getNumPoints(); ++i) {
        const auto p = local->frame.toLocal(ls->getY(i), ls->getX(i));
        w.local.push_back({p.x, p.y});
      }
    std::unique_ptr<OGRGeometry> g(ls->clone());
    g->transform(ct.get());
    std::unique_ptr<OGRGeometry> in(g->Intersection(f.box.get()));
    w.clippedM = in ? lengthOf(*in) : 0.0;
    if (w.clippedM > 0) out.push_back(std::move(w));
  }
  CPLPopErrorHandler();
  return out;
}

struct OurRoad {
  nlohmann::json props;
  double lengthM = 0;
};
std::map<std::int64_t, std::vector<OurRoad>> ourRoads(const fs::path& geojson, const Frame& f) {
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(geojson.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("cannot open " + geojson.string());
  EXPECT_TRUE(ds->GetLayer(0)->GetSpatialRef()) << "roads.geojson has a CRS";
  const auto ct = fromLonLat(f.srs);
  std::map<std::int64_t, std::vector<OurRoad>> out;
  for (auto& feat : *ds->GetLayer(0)) {
    OurRoad r;
    r.props["highway"] = feat->GetFieldAsString("highway");
    r.props["surface"] = feat->GetFieldAsString("surface");
    r.props["width_m"] = feat->GetFieldAsDouble("width_m");
    r.props["bridge"] = feat->GetFieldAsInteger64("bridge");
    std::unique_ptr<OGRGeometry> g(feat->GetGeometryRef()->clone());
    g->transform(ct.get());
    r.lengthM = lengthOf(*g);
    out[feat->GetFieldAsInteger64("osm_id")].push_back(std::move(r));
  }
  return out;
}

double segmentDistance(const std::array<double, 2>& a, const std::array<double, 2>& b, double x,
                       double y) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(a[0] + t * dx - x, a[1] + t * dy - y);
}

} // namespace

TEST(OsmRoads, monacosHighwaysAreAllDrawnAtTheirLengthAndNothingStandsOnThem) {
  const fs::path out = test::monacoBundle();
  const Frame frame = frameOf(out);
  const bundle::SceneBundle s = bundle::openBundle(out);
  const auto ways = extractWays(test::monacoExtract(), frame, &s);
  const auto ours = ourRoads(out / "roads.geojson", frame);
  double extractM = 0, oursM = 0;
  std::size_t expected = 0, found = 0, hiddenDrawn = 0;
  for (const Way& w : ways) {
    const bool drawn = ours.count(w.id) > 0;
    if (w.hidden) {
      hiddenDrawn += drawn;
      continue;
    }
    ++expected;
    found += drawn;
    extractM += w.clippedM;
  }
  for (const auto& [id, list] : ours)
    for (const OurRoad& r : list)
      oursM += r.lengthM;
  std::printf("highways in the frame %zu (%.1f km), in roads.geojson %zu (%.1f km)\n", expected,
              extractM / 1e3, found, oursM / 1e3);
  EXPECT_GT(expected, 2000u);
  EXPECT_EQ(found, expected);
  EXPECT_EQ(hiddenDrawn, 0u);
  EXPECT_NEAR(oursM, extractM, 0.02 * extractM);

  // Nothing on a drawn road: the extract's lines (in the frame's metres) at
  // roads.geojson's widths, by 32 m cell.
  struct Seg {
    std::array<double, 2> a, b;
    double hw;
  };
  std::map<std::pair<int, int>, std::vector<Seg>> cells;
  for (const Way& w : ways) {
    if (w.hidden || !ours.count(w.id)) continue;
    const double hw = 0.5 * ours.at(w.id)[0].props["width_m"].get<double>();
    for (std::size_t i = 0; i + 1 < w.local.size(); ++i) {
      const Seg sg{w.local[i], w.local[i + 1], hw};
      for (int r = int(std::floor((std::min(sg.a[1], sg.b[1]) - 20) / 32));
           r <= int(std::floor((std::max(sg.a[1], sg.b[1]) + 20) / 32)); ++r)
        for (int c = int(std::floor((std::min(sg.a[0], sg.b[0]) - 20) / 32));
             c <= int(std::floor((std::max(sg.a[0], sg.b[0]) + 20) / 32)); ++c)
          cells[{c, r}].push_back(sg);
    }
  }
  // How far into a road (its half width plus `margin`) a point is; <= 0 off every road.
  auto into = [&](double x, double y, double margin) {
    double worst = -1e9;
    const auto it = cells.find({int(std::floor(x / 32)), int(std::floor(y / 32))});
    if (it == cells.end()) return worst;
    for (const Seg& sg : it->second)
      worst = std::max(worst, sg.hw + margin - segmentDistance(sg.a, sg.b, x, y));
    return worst;
  };
  // The tagged trees (natural=tree) stand where they are, on pavements too.
  std::set<std::pair<long, long>> tagged;
  {
    const std::unique_ptr<GDALDataset> ds = test::openExtract(test::monacoExtract());
    CPLPushErrorHandler(CPLQuietErrorHandler);
    for (auto& f : *ds->GetLayerByName("points")) {
      const std::string other = f->GetFieldAsString("other_tags");
      if (other.find("\"natural\"=>\"tree\"") == std::string::npos) continue;
      const OGRPoint* p = f->GetGeometryRef()->toPoint();
      const auto l = s.frame.toLocal(p->getY(), p->getX());
      tagged.insert({std::lround(l.x * 10), std::lround(l.y * 10)});
    }
    CPLPopErrorHandler();
  }
  // The plants from plants.csv (their collision radius, to the millimetre).
  std::size_t plants = 0, plantsOn = 0, grass = 0, grassOn = 0;
  {
    std::ifstream csv(out / "plants.csv");
    ASSERT_TRUE(csv);
    std::string line;
    std::getline(csv, line);
    ASSERT_EQ(line.rfind("species,kind,x_m,y_m,", 0), 0u) << line;
    while (std::getline(csv, line)) {
      std::array<std::string, 12> f;
      std::stringstream ss(line);
      for (auto& v : f)
        std::getline(ss, v, ',');
      const double x = std::stod(f[2]), y = std::stod(f[3]), radius = std::stod(f[11]);
      if (tagged.count({std::lround(x * 10), std::lround(y * 10)})) continue;
      ++plants;
      plantsOn += into(x, y, radius) > 0.005;
    }
  }
  ASSERT_TRUE(s.cover);
  const scatter::RegionGrid& rg = s.cover->regions();
  scatter::GrassField field;
  field.regions = rg;
  field.species = s.cover->grassSpecies();
  for (int region = 0; region < rg.count(); ++region) {
    for (const auto& gi : s.cover->grass(region)) {
      const auto xy = field.position(region, gi);
      ++grass;
      grassOn += into(xy[0], xy[1], 0.0) > 0.01;
    }
  }
  std::size_t buildingsOn = 0;
  for (const auto& b : s.buildings)
    for (const auto& c : b.corners())
      buildingsOn += into(c[0], c[1], 0.0) > 0.01 || into(b.x, b.y, 0.0) > 0.01;
  std::printf("plants %zu, on a road %zu; grass %zu, on a road %zu; generated buildings %zu\n",
              plants, plantsOn, grass, grassOn, s.buildings.size());
  EXPECT_GT(plants, 100000u);
  EXPECT_EQ(plantsOn, 0u);
  EXPECT_EQ(grassOn, 0u);
  EXPECT_EQ(buildingsOn, 0u);
}

TEST(OsmRoads, aFixturesWidthsSurfacesBridgeAndTunnelsAreDrawnAsTagged) {
  const fs::path dir = test::freshDir("osm_roads_fixture");
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" +
                                      (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                                      "\"\n[osm]\npath = \"" +
                                      (test::sourceDir() / "tests/data/osm/roads.osm").string() +
                                      "\"\n[frame]\ncell_m = 10\n");
  const auto r =
      test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Frame frame = frameOf(dir / "out");
  const auto ways = extractWays(test::sourceDir() / "tests/data/osm/roads.osm", frame, nullptr);
  auto ours = ourRoads(dir / "out/roads.geojson", frame);
  auto one = [&](std::int64_t id) -> nlohmann::json {
    EXPECT_EQ(ours[id].size(), 1u) << id;
    return ours[id].empty() ? nlohmann::json() : ours[id][0].props;
  };
  EXPECT_EQ(one(501)["width_m"], 5.5); // residential
  EXPECT_EQ(one(501)["surface"], "asphalt");
  EXPECT_EQ(one(502)["surface"], "gravel");
  EXPECT_EQ(one(502)["width_m"], 2.0);
  EXPECT_EQ(one(503)["width_m"], 4.0);
  EXPECT_EQ(one(503)["surface"], "dirt");
  EXPECT_EQ(one(504)["width_m"], 9.75); // 3 lanes
  EXPECT_EQ(one(505)["bridge"], 1);
  EXPECT_EQ(ours.count(506), 0u);
  EXPECT_EQ(ours.count(507), 0u);
  EXPECT_EQ(ours.count(508), 1u);
  EXPECT_EQ(one(509)["width_m"], 3.5); // "wide": the class's
  EXPECT_EQ(one(510)["surface"], "paving_stones");
  for (const Way& w : ways)
    if (w.id == 510) {
      EXPECT_NEAR(ours[510][0].lengthM, w.clippedM, 0.005 * w.clippedM); // clipped to the frame
      EXPECT_LT(w.clippedM, 700);
    }
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  EXPECT_EQ(j["roads"]["tunnels_not_drawn"], 2);
  EXPECT_EQ(j["roads"]["bridges"], 1);
  EXPECT_EQ(j["roads"]["bad_tags"], 1);
  EXPECT_EQ(j["roads"]["count"], 8);
  // Level across (both edges of a cross-section at one height), over the
  // ground at both edges; the bridge straight between its ends.
  const bundle::SceneBundle s = bundle::openBundle(dir / "out");
  ASSERT_EQ(s.roads.size(), 8u);
  for (const town::Road& road : s.roads) {
    std::map<long, std::vector<const town::RoadVertex*>> byAlong;
    for (const auto& v : road.vertices)
      if (v.nz > 0.5) byAlong[std::lround(v.along * 1000)].push_back(&v);
    ASSERT_GT(byAlong.size(), 2u) << road.osmId;
    const double len = double(byAlong.rbegin()->first) / 1000;
    const double z0 = byAlong.begin()->second[0]->z, z1 = byAlong.rbegin()->second[0]->z;
    for (const auto& [along, vs] : byAlong) {
      ASSERT_EQ(vs.size(), 2u);
      EXPECT_NEAR(vs[0]->z, vs[1]->z, 1e-4) << road.osmId;
      if (road.bridge)
        EXPECT_NEAR(vs[0]->z, z0 + (z1 - z0) * double(along) / 1000 / len, 0.01);
      else
        for (const auto* v : vs)
          EXPECT_GE(v->z, geo::sampleBilinear(s.elevationM, v->x, v->y) - 1.0) << road.osmId;
    }
  }
}
