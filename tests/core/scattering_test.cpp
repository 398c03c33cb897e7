#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "scatter/cover_files.hpp"
#include "scene/scene.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/scattering.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
const fs::path& sampleBuild() {
  return test::sampleBundle();
}

std::string sceneError(const std::string& species) {
  return test::sceneErrorOnSampleDem(species, "species_scene");
}
} // namespace

TEST(SampleScatter, plantsCsvGeoJsonAndGrassFileAgreeWithTheReport) {
  const auto j = nlohmann::json::parse(test::readFile(sampleBuild() / "report.json"));
  const auto rows = scatter::readPlantsCsv((sampleBuild() / "plants.csv").string());
  std::vector<std::string> names;
  const auto grass = scatter::readGrassFile((sampleBuild() / "grass.bin").string(), &names);
  const Scene scene = loadScene(test::sampleScene());
  std::size_t grassSpecies = 0;
  for (const auto& s : scene.scatter.species)
    grassSpecies += s.def.highCover() ? 0 : 1;
  ASSERT_EQ(names.size(), grassSpecies); // grass.bin names its grass species only
  std::map<std::string, std::size_t> counted;
  for (const auto& r : rows)
    ++counted[r.species];
  for (const auto& region : grass.perRegion)
    for (const auto& g : region)
      ++counted[names.at(std::size_t(g.grassIndex()))];
  for (const auto& s : scene.scatter.species)
    EXPECT_EQ(counted[s.def.name], j["plants"][s.def.name].get<std::size_t>()) << s.def.name;
  EXPECT_GT(rows.size(), 50000u);       // maquis on the Carmel
  EXPECT_GT(grass.total(), 1'000'000u); // millions of grass billboards
  EXPECT_EQ(grass.total(), j["scatter"]["grid"]["instances"].get<std::size_t>());
  for (const char* f :
       {"scatter_grid.png", "scatter_collision.png", "scatter_survival.png", "grass_regions.csv"})
    EXPECT_TRUE(fs::exists(sampleBuild() / f)) << f;
  // Mediterranean: mostly low shrubs, few tall trees.
  std::size_t shrubs = 0, trees = 0;
  for (const auto& s : scene.scatter.species) {
    const auto n = j["plants"][s.def.name].get<std::size_t>();
    if (s.def.kind == scatter::SpeciesKind::Shrub) shrubs += n;
    if (s.def.kind == scatter::SpeciesKind::Tree) trees += n;
  }
  EXPECT_GT(shrubs, 5 * trees);
  geo::initGdal();
  GDALDataset* ds = GDALDataset::Open((sampleBuild() / "plants.geojson").c_str(), GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  ASSERT_TRUE(ds->GetLayer(0)->GetSpatialRef());
  EXPECT_EQ(std::size_t(ds->GetLayer(0)->GetFeatureCount()), rows.size());
  GDALClose(ds);

  // plants.gpkg: every plant, WGS 84, spatially indexed, species names in a coded domain.
  ds = GDALDataset::Open((sampleBuild() / "plants.gpkg").c_str(), GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayerByName("plants");
  ASSERT_TRUE(layer);
  ASSERT_TRUE(layer->GetSpatialRef());
  EXPECT_EQ(layer->GetSpatialRef()->GetEPSGGeogCS(), 4326);
  EXPECT_EQ(std::size_t(layer->GetFeatureCount()), rows.size());
  OGRLayer* idx = ds->ExecuteSQL("SELECT HasSpatialIndex('plants', 'geom')", nullptr, nullptr);
  ASSERT_TRUE(idx);
  std::unique_ptr<OGRFeature> hasIndex(idx->GetNextFeature());
  EXPECT_EQ(hasIndex->GetFieldAsInteger(0), 1);
  ds->ReleaseResultSet(idx);
  const auto* domain = dynamic_cast<const OGRCodedFieldDomain*>(ds->GetFieldDomain("species"));
  ASSERT_TRUE(domain);
  std::map<std::string, std::string> codes;
  for (const OGRCodedValue* v = domain->GetEnumeration(); v->pszCode; ++v)
    codes[v->pszCode] = v->pszValue ? v->pszValue : "";
  // Per species, the same counts as plants.csv.
  std::map<std::string, std::size_t> inGpkg;
  layer->ResetReading();
  for (auto& f : *layer)
    ++inGpkg[codes[f->GetFieldAsString("species")]];
  for (const auto& s : scene.scatter.species)
    if (s.def.highCover()) {
      EXPECT_EQ(inGpkg[s.def.name], counted[s.def.name]) << s.def.name;
    }
  GDALClose(ds);
}

// On the light sample: 43 % of it is sea, so the sea test is tested hard.
TEST(SampleScatter, noPlantInTheSeaOrWhereItsSpeciesHasNoWeight) {
  const Scene scene = loadScene(test::writeSampleScene(test::freshDir("scatter_light"), true));
  Georeferenced geo = Georeferencer(scene.georeference).run();
  const auto classes = classifyImage(scene.classify, geo);
  resolveDem(scene.dem, geo, classes);
  const auto coast = reconstructCoastline(scene.sea, geo, classes);
  const auto sc = scatterCover(scene.scatter, geo, classes, coast);
  ASSERT_TRUE(sc);
  const auto w = speciesWeights(scene.scatter, geo, classes, coast);
  const auto& sea = coast.sea;
  auto seaAt = [&](double x, double y) {
    const int c = int(std::floor(sea.spec().colOf(x) + 0.5)),
              r = int(std::floor(sea.spec().rowOf(y) + 0.5));
    return sea(std::clamp(c, 0, sea.width() - 1), std::clamp(r, 0, sea.height() - 1)) != 0;
  };
  for (const auto& p : sc->plants) {
    ASSERT_FALSE(seaAt(p.x, p.y));
    ASSERT_GT(w[p.species].sample(p.x, p.y), 0.0) << scene.scatter.species[p.species].def.name;
  }
  std::size_t checked = 0;
  for (int r = 0; r < sc->grass.regions.count(); ++r)
    for (const auto& g : sc->grass.perRegion[std::size_t(r)]) {
      if (++checked % 7) continue;
      const auto p = sc->grass.position(r, g);
      ASSERT_FALSE(seaAt(p[0], p[1]));
      ASSERT_GT(w[std::size_t(sc->grass.speciesOf(g))].sample(p[0], p[1]), 0.0);
    }
  // Rocks only on slopes of 12° and more (their slope factor), up to the weight grid's
  // interpolation.
  for (const auto& p : sc->plants) {
    if (scene.scatter.species[p.species].def.kind == scatter::SpeciesKind::Rock) {
      EXPECT_GT(geo::sampleBilinear(geo.terrain.slopeDeg, p.x, p.y), 8.0);
    }
  }
}

TEST(SpeciesRules, badSpeciesAreClearErrorsNamingTheKey) {
  EXPECT_NE(sceneError(
                "[[species]]\nname = \"a\"\nkind = \"shrub\"\nradius_m = -1\ndensity_per_ha = 10\n")
                .find("s.toml:6 species[0].radius_m: expected a collision radius in (0, 1000] m"),
            std::string::npos);
  EXPECT_NE(
      sceneError("[[species]]\nname = \"a\"\nkind = \"tree\"\nradius_m = 2\ndensity_per_ha = 0\n")
          .find("species[0].density_per_ha: expected a density in (0, 1000000]"),
      std::string::npos);
  EXPECT_NE(
      sceneError("[[species]]\nname = \"a\"\nkind = \"shrub\"\nradius_m = 1\ndensity_per_ha = 10\n"
                 "weights = [{ param = \"rainfall\", min = 0, max = 1 }]\n")
          .find("species[0].weights[0].param: expected one of"),
      std::string::npos);
  EXPECT_NE(sceneError("[[species]]\nname = \"a\"\nkind = \"shrub\"\nradius_m = 1\ndensity_per_ha "
                       "= 10\nheigth_m = [1, 2]\n")
                .find("species[0].heigth_m: unknown key"),
            std::string::npos);
  EXPECT_NE(sceneError("[[species]]\nname = \"a\"\nkind = \"grass\"\nradius_m = 1\n")
                .find("species[0].radius_m: grass is scattered on the jittered grid"),
            std::string::npos);
  EXPECT_NE(sceneError("[[species]]\nname = \"a\"\nkind = \"fern\"\n")
                .find("species[0].kind: expected one of"),
            std::string::npos);
}

// plants.gpkg is always written; CSV and GeoJSON only when asked for (or for
// scenes of at most 500,000 plants, as the sample): every plant in every layer.
TEST(SampleScatter, inventoryFormatsFollowTheFlag) {
  const fs::path dir = test::freshDir("inventory_flag");
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  auto build = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{
        "build",       scene.string(),          "-o", (dir / name).string(), "-q",
        "--cache-dir", (dir / "cache").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::runMacchia(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return nlohmann::json::parse(test::readFile(dir / name / "report.json"));
  };
  const auto none = build("none", {"--inventory", "none"});
  EXPECT_EQ(none["inventory"]["formats"], nlohmann::json::array({"gpkg"}));
  EXPECT_TRUE(fs::exists(dir / "none" / "plants.gpkg"));
  EXPECT_TRUE(fs::exists(dir / "none" / "plants.bin"));
  EXPECT_FALSE(fs::exists(dir / "none" / "plants.csv"));
  EXPECT_FALSE(fs::exists(dir / "none" / "plants.geojson"));
  const auto csv = build("csv", {"--inventory", "csv"});
  EXPECT_EQ(csv["inventory"]["formats"], nlohmann::json::array({"gpkg", "csv"}));
  EXPECT_TRUE(fs::exists(dir / "csv" / "plants.csv"));
  EXPECT_FALSE(fs::exists(dir / "csv" / "plants.geojson"));
  const auto dflt = build("default", {});
  EXPECT_EQ(dflt["inventory"]["formats"], nlohmann::json::array({"gpkg", "csv", "geojson"}));
  // The same plants in the GeoPackage as in the CSV.
  EXPECT_EQ(test::readFile(dir / "none" / "plants.gpkg"),
            test::readFile(dir / "default" / "plants.gpkg"));
  const auto rows = scatter::readPlantsCsv((dir / "csv" / "plants.csv").string());
  geo::initGdal();
  GDALDataset* ds = GDALDataset::Open((dir / "none" / "plants.gpkg").c_str(), GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  EXPECT_EQ(std::size_t(ds->GetLayerByName("plants")->GetFeatureCount()), rows.size());
  GDALClose(ds);
  const auto bad = test::runMacchia(
      {"build", scene.string(), "-o", (dir / "bad").string(), "--inventory", "shapefile"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_NE(bad.err.find("--inventory"), std::string::npos) << bad.err;
}

// High cover keeps off the land the image shows built (but for gardens, at
// scatter.garden_share of its weight) and off water, in the coastal band too.
TEST(SampleScatter, highCoverKeepsOffBuiltLandButForGardens) {
  const fs::path dir = test::freshDir("garden_share");
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  const std::string text = test::readFile(scene);
  auto build = [&](const std::string& name, const std::string& share) {
    const std::string t = text + "\n[scatter]\ngarden_share = " + share + "\n";
    const fs::path s = dir / "scene" / (name + ".toml");
    test::writeFile(s, t);
    const auto r =
        test::runMacchia({"build", s.string(), "-o", (dir / name).string(), "-q", "--cache-dir",
                          (dir / "cache").string(), "--inventory", "none"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return nlohmann::json::parse(test::readFile(dir / name / "report.json"));
  };
  const auto everywhere = build("everywhere", "1.0"), gardens = build("gardens", "0.1");
  const auto& a = everywhere.at("scatter").at("built_and_water");
  const auto& b = gardens.at("scatter").at("built_and_water");
  EXPECT_EQ(b.at("garden_share").get<double>(), 0.1);
  EXPECT_GT(a.at("built_ha").get<double>(), 10.0);
  const double before = a.at("plants_on_built").get<double>();
  const double after = b.at("plants_on_built").get<double>();
  EXPECT_GT(before, 500);
  EXPECT_LT(after, 0.5 * before) << "gardens only";
  EXPECT_GT(after, 0.02 * before) << "gardens still";
  // Elsewhere the cover stays what it was (competition shifts it a little).
  const double allA = everywhere.at("scatter").at("survival").at("plants").get<double>();
  const double allB = gardens.at("scatter").at("survival").at("plants").get<double>();
  // On water only where a water cell's smoothed share is not whole (its edges).
  EXPECT_LT(b.at("plants_on_water").get<double>(), 0.002 * allB);
  EXPECT_NEAR(allB - after, allA - before, 0.1 * (allA - before));
}
