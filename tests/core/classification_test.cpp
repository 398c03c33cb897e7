#include "classify/classifier.hpp"
#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
struct Sample {
  Scene scene = loadScene(test::sampleScene());
  Georeferenced geo = Georeferencer(scene.georeference).run();
  std::optional<Classification> classes = classifyImage(scene.classify, geo);
  std::vector<std::string> demWarnings = resolveDem(scene.dem, geo, classes);
  classify::Coast coast = reconstructCoastline(scene.sea, geo, classes);
};
const Sample& sample() {
  static const Sample s;
  return s;
}

std::string sceneError(const std::string& extra) {
  return test::sceneErrorOnSampleDem(extra, "cls_scene");
}
} // namespace

TEST(SampleClassification, openSeaIsClassedAsWater) {
  const Sample& s = sample();
  ASSERT_TRUE(s.classes);
  const auto& cm = s.classes->classMap;
  ASSERT_EQ(cm.spec(), s.geo.elevationM.spec());
  std::size_t open = 0, water = 0;
  for (int r = 0; r < cm.height(); ++r)
    for (int c = 0; c < cm.width(); ++c) {
      if (cm(c, r) == classify::kNoClass) continue;
      if (!(s.geo.elevationM(c, r) <= 0.5f)) continue;
      if (s.coast.distanceToShoreM(c, r) > -3 * cm.spec().cellM) continue;
      ++open;
      water += s.classes->classes.classes[cm(c, r)].cover == classify::Cover::Water;
    }
  ASSERT_GT(open, 10000u);
  EXPECT_GE(double(water) / double(open), 0.95) << water << " of " << open;
}

TEST(SampleClassification, everyDefaultCoverIsFoundAndFractionsSumToOne) {
  const Sample& s = sample();
  double sum = 0;
  for (double f : s.classes->fractions)
    sum += f;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  // The Mediterranean set: each class holds a visible share of this scene.
  for (std::size_t k = 0; k < s.classes->classes.classes.size(); ++k) {
    const std::string& name = s.classes->classes.classes[k].name;
    if (name == "green_grass" || name == "beach_sand") continue; // thin here, but present
    // Crops come from maps (OSM, CORINE), never from the image's colours.
    if (s.classes->classes.classes[k].cover == classify::Cover::Crops) continue;
    EXPECT_GT(s.classes->fractions[k], 0.02) << name;
  }
  EXPECT_GT(s.classes->haze.haze[2], s.classes->haze.haze[0]); // blue shift removed more in blue
}

TEST(SampleClassification, openSeaIsWaterAndDowntownIsBuilt) {
  const Sample& s = sample();
  auto coverAt = [&](double lat, double lon) {
    const geo::LocalXY p = s.geo.frame.toLocal(lat, lon);
    const auto& cm = s.classes->classMap;
    const int c = int(cm.spec().colOf(p.x) + 0.5), r = int(cm.spec().rowOf(p.y) + 0.5);
    return s.classes->classes.classes[cm(c, r)].cover;
  };
  using classify::Cover;
  EXPECT_EQ(coverAt(32.835, 34.945), Cover::Water); // open sea, north-west
  EXPECT_EQ(coverAt(32.818, 35.005), Cover::Built); // downtown by the port
}

TEST(SampleCoast, landInsideTheRingsMatchesTheLandCells) {
  const Sample& s = sample();
  std::size_t land = 0;
  for (std::uint8_t v : s.coast.sea.values())
    land += v == 0;
  const double cellArea = s.geo.elevationM.spec().cellM * s.geo.elevationM.spec().cellM;
  EXPECT_NEAR(s.coast.landAreaM2 / (land * cellArea), 1.0, 0.05);
  EXPECT_GT(s.coast.coastLengthM, 15000.0); // ~8 km west coast + the cape + Haifa Bay
  EXPECT_LT(s.coast.coastLengthM, 40000.0);
  EXPECT_NEAR(s.coast.seaFraction, 0.40, 0.04); // PROVENANCE: ~40 % at or below 1 m
}

TEST(SampleCoast, everyRingIsClosedAndFreeOfSelfIntersections) {
  const Sample& s = sample();
  geo::initGdal();
  ASSERT_FALSE(s.coast.land.empty());
  for (const geo::RegionPolygon& p : s.coast.land) {
    OGRPolygon poly;
    for (const geo::Ring* r : [&] {
           std::vector<const geo::Ring*> v{&p.outer};
           for (const auto& h : p.holes)
             v.push_back(&h);
           return v;
         }()) {
      ASSERT_GE(r->points.size(), 3u);
      OGRLinearRing ring;
      for (const auto& q : r->points)
        ring.addPoint(q.x, q.y);
      ring.closeRings();
      EXPECT_TRUE(ring.get_IsClosed());
      OGRLinearRing* copy = new OGRLinearRing(ring);
      poly.addRingDirectly(copy);
      // The ring alone: simple (no self-intersection).
      OGRPolygon single;
      single.addRing(&ring);
      EXPECT_TRUE(single.IsValid()) << "ring of " << r->points.size() << " points";
    }
    EXPECT_TRUE(poly.IsValid());
  }
}

TEST(SampleCoast, geoJsonOpensInGdalWithItsCrs) {
  const fs::path out = test::sampleBundle();
  geo::initGdal();
  GDALDataset* ds = GDALDataset::Open((out / "coast.geojson").c_str(), GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_TRUE(layer->GetSpatialRef());
  EXPECT_TRUE(layer->GetSpatialRef()->IsGeographic());
  EXPECT_GE(layer->GetFeatureCount(), 2);
  OGREnvelope env;
  ASSERT_EQ(layer->GetExtent(&env), OGRERR_NONE);
  EXPECT_GT(env.MinX, 34.93);
  EXPECT_LT(env.MaxX, 35.03);
  GDALClose(ds);
  for (const char* f :
       {"classes.tif", "classes.png", "haze_before_after.png", "coast.png", "sea_mask.tif"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  GDALDataset* cls = GDALDataset::Open((out / "classes.tif").c_str(), GDAL_OF_RASTER);
  ASSERT_TRUE(cls);
  EXPECT_TRUE(cls->GetSpatialRef());
  EXPECT_TRUE(cls->GetRasterBand(1)->GetColorTable());
  GDALClose(cls);
}

// Without an image or a map: the preset's classes from the terrain
// ([classify.terrain]), which say nothing of the water (the coast is the
// DEM's alone); a scene of preset "none" has no classification at all.
TEST(Classification, syntheticTerrainWithoutImageHasTheTerrainsClassesAndTheDemsCoast) {
  const fs::path dir = test::freshDir("cls_synth");
  const std::string synthetic = "[synthetic]\norigin_lat = 43.0\norigin_lon = 16.0\nwidth = 96\n"
                                "height = 96\ncell_m = 20\nisland_falloff = 0.4\n";
  test::writeFile(dir / "s.toml", synthetic);
  const Scene scene = loadScene(dir / "s.toml");
  Georeferenced g = Georeferencer(scene.georeference).run();
  const auto c = classifyImage(scene.classify, g);
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->fromTerrain);
  // Land above coast_height_m has a class; the sea and the coastal band none.
  std::size_t classed = 0, land = 0;
  for (std::size_t i = 0; i < g.elevationM.values().size(); ++i) {
    const float z = g.elevationM.values()[i];
    land += z > scene.sea.coastHeightM;
    classed += c->classMap.values()[i] != classify::kNoClass;
    if (z <= scene.sea.coastHeightM) EXPECT_EQ(c->classMap.values()[i], classify::kNoClass);
  }
  EXPECT_GT(land, 0u);
  EXPECT_EQ(classed, land);
  Georeferenced plain = g;
  resolveDem(scene.dem, g, c);
  resolveDem(scene.dem, plain, std::nullopt);
  const classify::Coast coast = reconstructCoastline(scene.sea, g, c);
  const classify::Coast demOnly = reconstructCoastline(scene.sea, plain, std::nullopt);
  EXPECT_GT(coast.seaFraction, 0.1);
  EXPECT_LT(coast.seaFraction, 0.9);
  EXPECT_DOUBLE_EQ(coast.seaFraction, demOnly.seaFraction);
  EXPECT_GE(coast.land.size(), 1u);
  auto r =
      test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "coast.geojson"));
  EXPECT_TRUE(fs::exists(dir / "out" / "classes.tif"));

  test::writeFile(dir / "none.toml", "[scene]\npreset = \"none\"\n" + synthetic);
  const Scene none = loadScene(dir / "none.toml");
  Georeferenced gn = Georeferencer(none.georeference).run();
  EXPECT_FALSE(classifyImage(none.classify, gn));
  r = test::runMacchia(
      {"build", (dir / "none.toml").string(), "-o", (dir / "out_none").string(), "-q"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out_none" / "coast.geojson"));
  EXPECT_FALSE(fs::exists(dir / "out_none" / "classes.tif"));
}

TEST(ClassRules, badRulesAreClearErrorsNamingTheKey) {
  EXPECT_NE(sceneError("[[classes]]\nname = \"a\"\ncover = \"water\"\nsat = [0.8, 0.2]\n")
                .find("s.toml:6 classes[0].sat: inverted range"),
            std::string::npos);
  EXPECT_NE(sceneError("[[classes]]\nname = \"a\"\ncover = \"water\"\nval = [0.3, 0.3]\n")
                .find("classes[0].val: empty range"),
            std::string::npos);
  EXPECT_NE(sceneError("[[classes]]\nname = \"a\"\ncover = \"lava\"\nval = [0.3, 0.5]\n")
                .find("classes[0].cover: expected one of \"water\", \"sand\""),
            std::string::npos);
  EXPECT_NE(sceneError("[[classes]]\nname = \"a\"\ncover = \"water\"\nhue = [10, 400]\n")
                .find("classes[0].hue: expected [low, high] in degrees 0..360"),
            std::string::npos);
  EXPECT_NE(sceneError("[[classes]]\nname = \"a\"\ncover = \"water\"\nval = [0.1, 0.5]\n"
                       "[classify]\nfallback = \"b\"\n")
                .find("classify.fallback: no class is named \"b\""),
            std::string::npos);
  // The preset brings classes; a scene without one and an image needs its own.
  EXPECT_NE(
      sceneError("[scene]\npreset = \"none\"\n[image]\npath = \"x.tif\"\n").find("no [[classes]]"),
      std::string::npos);
  EXPECT_EQ(sceneError("[image]\npath = \"x.tif\"\n"), "");
}

TEST(ClassRules, classifyCommandRejectsAnImageWithTheWrongBandCount) {
  const auto r = test::runMacchia({"classify", (test::sampleDir() / "dem_srtm3_wgs84.tif").string(),
                                   "--scene", test::sampleScene().string(), "-o",
                                   (test::freshDir("cls_bands") / "c.png").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("expected an RGB image with at least 3 bands"), std::string::npos) << r.err;
}

TEST(ClassRules, classifyCommandPrintsTheShares) {
  const fs::path out = test::freshDir("cls_cmd") / "c.png";
  const auto r =
      test::runMacchia({"classify", (test::sampleDir() / "landsat8_rgb.tif").string(), "--scene",
                        test::sampleScene().string(), "-o", out.string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  double sum = 0;
  for (auto& [k, v] : j.items())
    sum += v.get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_GT(j["deep_sea"].get<double>(), 0.1);
  EXPECT_TRUE(fs::exists(out));
}

// `macchia classify --training`: the forest on the image alone (no DEM there),
// its cross-validated accuracy as JSON and the confusion matrices as a PNG.
TEST(ClassRules, classifyCommandTrainsAndReportsTheAccuracy) {
  const fs::path dir = test::freshDir("cls_train");
  const auto r = test::runMacchia({"classify", (test::sampleDir() / "landsat8_rgb.tif").string(),
                                   "--scene", (test::sampleDir() / "scene_trained.toml").string(),
                                   "-o", (dir / "c.png").string(), "--accuracy-png",
                                   (dir / "a.png").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["accuracy"]["method"], "spatial_cv");
  EXPECT_EQ(j["accuracy"]["block_m"].get<double>(), 1000.0);
  EXPECT_GE(j["accuracy"]["samples"].get<int>(), 280);
  EXPECT_GT(j["accuracy"]["overall_cover"].get<double>(), 0.75); // measured 0.85 without the DEM
  EXPECT_TRUE(fs::exists(dir / "a.png"));
  const auto bad =
      test::runMacchia({"classify", (test::sampleDir() / "landsat8_rgb.tif").string(), "--scene",
                        test::sampleScene().string(), "-o", (dir / "c2.png").string(),
                        "--accuracy-png", (dir / "a2.png").string()});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--accuracy-png needs labels"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "c2.png")); // refused before any output
}

// `macchia classify` runs in macchia-classify, which must load no OpenImageIO,
// GL or CGAL and print and write exactly what macchia-app does, HSV rules and
// the trained forest alike.
TEST(ClassRules, classifyProgramIsSmallAndWritesWhatTheFullProgramWrites) {
  const fs::path bin = test::macchiaExe().parent_path();
  const std::string dynamic = test::neededLibraries(bin / "macchia-classify");
  EXPECT_NE(dynamic.find("libgdal"), std::string::npos) << dynamic;
  for (const char* heavy : {"libOpenImageIO", "libGL", "libEGL", "libglfw", "libepoxy", "libgmp"})
    EXPECT_EQ(dynamic.find(heavy), std::string::npos) << heavy << " in " << dynamic;
  const fs::path dir = test::freshDir("cls_lean");
  const std::string image = (test::sampleDir() / "landsat8_rgb.tif").string();
  for (const fs::path& scene : {test::sampleScene(), test::sampleDir() / "scene_trained.toml"}) {
    SCOPED_TRACE(scene.filename().string());
    std::string out[2], map[2];
    const fs::path exes[2] = {test::macchiaExe(), bin / "macchia-app"};
    for (int k = 0; k < 2; ++k) {
      const fs::path png = dir / ("c" + std::to_string(k) + ".png");
      const auto r = test::runProgram(
          exes[k], {"classify", image, "--scene", scene.string(), "-o", png.string(), "--json"});
      ASSERT_EQ(r.exitCode, 0) << r.err;
      out[k] = r.out, map[k] = test::readFile(png);
    }
    EXPECT_EQ(out[0], out[1]);
    EXPECT_EQ(map[0], map[1]);
    EXPECT_GT(map[0].size(), 1000u);
  }
  const auto bad = test::runMacchia(
      {"classify", image, "--scene", test::sampleScene().string(), "-o", (dir / "c.jpg").string()});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("must be a .png file name"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "c.jpg"));
}
