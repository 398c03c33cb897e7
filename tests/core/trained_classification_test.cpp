// The trained land-cover method (issue 17): a random forest on labelled
// pixels, its spatially cross-validated accuracy, the labels' reader, further
// image bands, and the warnings a class map earns.
#include "classify/forest.hpp"
#include "classify/training_samples.hpp"
#include "geo/error.hpp"
#include "geo/labelled_shapes.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

struct Trained {
  Scene scene = loadScene(test::sampleDir() / "scene_trained.toml");
  Georeferenced geo = Georeferencer(scene.georeference).run();
  Classification classes = *classifyImage(scene.classify, geo);
};
const Trained& trained() {
  static const Trained t;
  return t;
}

double coverAccuracy(const Classification& c) {
  return classify::overallOf(classify::coverConfusion(c.accuracy, c.classes),
                             classify::kCoverCount);
}

// The labels' "woodland" holds maquis: shrub and trees count as one here.
double woodyAsOneAccuracy(const Classification& c) {
  auto m = classify::coverConfusion(c.accuracy, c.classes);
  const int n = classify::kCoverCount, shrub = int(classify::Cover::Shrub),
            trees = int(classify::Cover::Trees);
  std::int64_t right = 0, all = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto v = m[std::size_t(i) * n + j];
      all += v;
      const bool woody = (i == shrub || i == trees) && (j == shrub || j == trees);
      if (i == j || woody) right += v;
    }
  return double(right) / double(all);
}

std::string contains(const std::vector<std::string>& ws, const std::string& part) {
  for (const auto& w : ws)
    if (w.find(part) != std::string::npos) return w;
  return {};
}

} // namespace

// The labels were drawn at random and labelled by eye (labels/PROTOCOL.md);
// whole 1 km blocks are held out, so a pixel is never judged by its neighbour.
TEST(TrainedClassification, theSampleIsRightOnHeldOutBlocksAtCoverLevel) {
  const Classification& c = trained().classes;
  ASSERT_TRUE(c.accuracy.present());
  EXPECT_EQ(c.accuracy.method, "spatial_cv");
  EXPECT_EQ(c.accuracy.folds, 5);
  EXPECT_EQ(c.accuracy.samplesOutside, 0);
  EXPECT_GE(c.accuracy.samples(), 280);
  EXPECT_GE(coverAccuracy(c), 0.90) << "cover-level spatial CV accuracy (measured 0.916)";
  // Every labelled class but the rarest is found in the map.
  std::size_t found = 0;
  for (double f : c.fractions)
    found += f > 0.001;
  EXPECT_GE(found, c.classes.classes.size() - 1);
}

TEST(TrainedClassification, theTrainedMapBeatsTheHsvRulesOnTheSameLabels) {
  Scene hsv = loadScene(test::sampleScene());
  hsv.classify.training = test::sampleDir() / "labels/training_points.geojson";
  hsv.classify.trainingAsWritten = "labels/training_points.geojson";
  // The HSV table names its classes otherwise: label them by cover type.
  const Trained& t = trained();
  fs::path dir = test::freshDir("hsv_labels");
  std::string geojson = test::readFile(*hsv.classify.training);
  const std::vector<std::pair<std::string, std::string>> rename = {
      {"\"sea\"", "\"deep_sea\""}, {"\"woodland\"", "\"pine_oak_woodland\""}};
  for (const auto& [from, to] : rename)
    for (std::size_t p = geojson.find(from); p != std::string::npos; p = geojson.find(from, p))
      geojson.replace(p, from.size(), to), p += to.size();
  test::writeFile(dir / "labels.geojson", geojson);
  hsv.classify.training = dir / "labels.geojson";
  const Georeferenced geo = Georeferencer(hsv.georeference).run();
  const Classification c = *classifyImage(hsv.classify, geo);
  ASSERT_TRUE(c.accuracy.present());
  EXPECT_EQ(c.accuracy.method, "agreement");
  EXPECT_EQ(c.accuracy.samples(), t.classes.accuracy.samples());
  EXPECT_GT(coverAccuracy(t.classes), woodyAsOneAccuracy(c) + 0.1)
      << "trained " << coverAccuracy(t.classes) << ", HSV " << woodyAsOneAccuracy(c);
}

TEST(TrainedClassification, theSameSceneGivesTheSameMap) {
  const Trained& t = trained();
  const Classification again = *classifyImage(t.scene.classify, t.geo);
  EXPECT_TRUE(std::equal(again.classMap.values().begin(), again.classMap.values().end(),
                         t.classes.classMap.values().begin()));
  EXPECT_EQ(again.accuracy.confusion, t.classes.accuracy.confusion);
}

// Polygons in another CRS than the image's: every pixel whose centre they hold.
TEST(TrainedClassification, polygonLabelsInAProjectedCrsCoverTheirPixels) {
  const fs::path dir = test::freshDir("polygon_labels");
  // 600 m x 300 m of open sea west of the coast, in UTM 36N.
  test::writeFile(dir / "labels.geojson", R"({"type":"FeatureCollection",
    "crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32636"}},
    "features":[{"type":"Feature","properties":{"class":"sea"},"geometry":{"type":"Polygon",
    "coordinates":[[[682000,3633000],[682600,3633000],[682600,3633300],[682000,3633300],
    [682000,3633000]]]}}]})");
  const auto shapes = geo::readLabelledShapes((dir / "labels.geojson").string(), "class", 10);
  ASSERT_EQ(shapes.size(), 1u);
  ASSERT_EQ(shapes[0].polygons.size(), 1u);
  const Trained& t = trained();
  const auto set = classify::trainingSamples(
      shapes, t.classes.classes,
      [&](const geo::LonLat& p) { return t.geo.frame.toLocal(p.lat, p.lon); }, t.geo.image->valid,
      1000.0, "labels.geojson");
  const double cell = t.geo.image->valid.spec().cellM;
  EXPECT_NEAR(double(set.samples.size()), 600.0 * 300.0 / (cell * cell), 40.0);
  for (const auto& s : set.samples)
    EXPECT_EQ(t.classes.classMap.values()[s.pixel], 0) << "open sea is class 0 (sea)";
}

TEST(TrainedClassification, aLabelOfNoClassOrWithoutAClassIsAClearError) {
  const fs::path dir = test::freshDir("bad_labels");
  test::writeFile(dir / "unknown.geojson", R"({"type":"FeatureCollection","features":[
    {"type":"Feature","properties":{"class":"sea"},"geometry":{"type":"Point","coordinates":[34.95,32.8]}},
    {"type":"Feature","properties":{"class":"lava"},"geometry":{"type":"Point","coordinates":[34.96,32.8]}}]})");
  test::writeFile(dir / "none.geojson", R"({"type":"FeatureCollection","features":[
    {"type":"Feature","properties":{"kind":"sea"},"geometry":{"type":"Point","coordinates":[34.95,32.8]}}]})");
  test::writeFile(dir / "line.geojson", R"({"type":"FeatureCollection","features":[
    {"type":"Feature","properties":{"class":"sea"},"geometry":{"type":"LineString","coordinates":[[34.95,32.8],[34.96,32.8]]}}]})");
  const Trained& t = trained();
  auto messageOf = [&](const std::string& file) {
    Scene s = t.scene;
    s.classify.training = dir / file;
    s.classify.trainingAsWritten = file;
    try {
      classifyImage(s.classify, t.geo);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string unknown = messageOf("unknown.geojson");
  EXPECT_NE(unknown.find("feature 2"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("\"lava\""), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("woodland"), std::string::npos) << unknown; // the classes there are
  EXPECT_NE(messageOf("none.geojson").find("property 'class'"), std::string::npos)
      << messageOf("none.geojson");
  EXPECT_NE(messageOf("line.geojson").find("Point or Polygon"), std::string::npos)
      << messageOf("line.geojson");
  test::writeFile(dir / "broken.geojson", "{\"type\": \"Feature");
  EXPECT_NE(messageOf("broken.geojson").find("cannot read"), std::string::npos)
      << messageOf("broken.geojson");
}

// A band beyond RGB that alone separates two covers: grey pixels everywhere,
// "nir" bright on the left half only. HSV cannot tell the halves; the forest,
// given the band, must.
TEST(TrainedClassification, aFurtherBandTheSceneNamesSeparatesWhatRgbCannot) {
  const geo::GridSpec spec{40, 20, 0, 20 * 30.0, 30.0};
  geo::Grid<geo::Rgb8> rgb(spec, {120, 120, 120});
  geo::Grid<std::uint8_t> valid(spec, 1);
  std::vector<std::pair<std::string, geo::Grid<float>>> bands;
  bands.emplace_back("nir", geo::Grid<float>(spec, 0.05f));
  bands.emplace_back("red", geo::Grid<float>(spec, 0.1f));
  for (int r = 0; r < spec.height; ++r)
    for (int c = 0; c < spec.width / 2; ++c)
      bands[0].second(c, r) = 0.45f;
  const fs::path dir = test::freshDir("band_labels");
  // Labels: lon/lat are the grid's metres / 1000 here (toGrid below).
  std::string features;
  for (int i = 0; i < 40; ++i) {
    const double x = 15 + 30 * ((i * 7) % 40), y = 15 + 30 * ((i * 3) % 20);
    const char* cls = x < spec.widthM() / 2 ? "woodland" : "bare_soil";
    features += std::string(i ? "," : "") + R"({"type":"Feature","properties":{"class":")" + cls +
                R"("},"geometry":{"type":"Point","coordinates":[)" + std::to_string(x / 1000) +
                "," + std::to_string(y / 1000) + "]}}";
  }
  test::writeFile(dir / "labels.geojson",
                  R"({"type":"FeatureCollection","features":[)" + features + "]}");
  ClassifySettings s = trained().scene.classify;
  s.training = dir / "labels.geojson";
  s.haze.enabled = false;
  s.minAreaPx = 0;
  s.forest.blockM = 300; // 8 blocks across the small grid
  ClassifyContext context;
  context.toGrid = [](const geo::LonLat& p) { return geo::LocalXY{p.lon * 1000, p.lat * 1000}; };
  context.bands = &bands;
  const Classification c = classifyRgb(s, rgb, valid, nullptr, context);
  int woodland = 0, bare = 0;
  for (int k = 0; k < int(s.classes.classes.size()); ++k) {
    if (s.classes.classes[std::size_t(k)].name == "woodland") woodland = k;
    if (s.classes.classes[std::size_t(k)].name == "bare_soil") bare = k;
  }
  for (int r = 0; r < spec.height; ++r)
    for (int col = 0; col < spec.width; ++col)
      ASSERT_EQ(c.classMap(col, r), col < spec.width / 2 ? woodland : bare) << col << "," << r;
  // Held out, only 2 of the 15 features vary here (nir, ndvi): trees whose
  // random feature subsets miss both vote the majority, so the cross-validated
  // accuracy stays well under the map's (measured 0.75) but above chance.
  EXPECT_GT(c.accuracy.overall(), 0.6);
  classify::FeatureInputs in;
  in.rgb = &rgb;
  for (const auto& [n, g] : bands)
    in.bands.emplace_back(n, &g);
  const auto f = classify::computeFeatures(in);
  EXPECT_NE(std::find(f.names.begin(), f.names.end(), "ndvi"), f.names.end());
}

// image.extra_bands reaches the co-registered image: a 4-band raster made
// from the sample's reflectance with a 4th band that is the column number.
TEST(TrainedClassification, extraBandsOfTheImageAreWarpedWithIt) {
  const fs::path dir = test::freshDir("extra_bands");
  GDALAllRegister();
  std::unique_ptr<GDALDataset> src(GDALDataset::Open(
      (test::sampleDir() / "landsat8_sr_reflectance.tif").c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(src);
  const int w = src->GetRasterXSize(), h = src->GetRasterYSize();
  std::unique_ptr<GDALDataset> out(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      (dir / "four.tif").c_str(), w, h, 4, GDT_Float32, nullptr));
  double gt[6];
  src->GetGeoTransform(gt);
  out->SetGeoTransform(gt);
  out->SetSpatialRef(src->GetSpatialRef());
  std::vector<float> v(std::size_t(w) * h);
  for (int b = 1; b <= 3; ++b) {
    ASSERT_EQ(src->GetRasterBand(b)->RasterIO(GF_Read, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0,
                                              0, nullptr),
              CE_None);
    out->GetRasterBand(b)->SetNoDataValue(std::nan(""));
    ASSERT_EQ(out->GetRasterBand(b)->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0,
                                              0, nullptr),
              CE_None);
  }
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      v[std::size_t(r) * w + c] = float(c);
  ASSERT_EQ(out->GetRasterBand(4)->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0,
                                            nullptr),
            CE_None);
  out.reset();
  test::writeFile(dir / "s.toml", "[scene]\nname = \"x\"\nseed = 1\n[dem]\npath = \"" +
                                      (test::sampleDir() / "dem_srtm3_utm36n_30m.tif").string() +
                                      "\"\n[image]\npath = \"four.tif\"\nvalue_range = [0.0, 0.3]\n"
                                      "extra_bands = { nir = 4 }\n[frame]\nprojection = \"utm\"\n"
                                      "cell_m = 30\n[[classes]]\nname = \"a\"\ncover = \"bare\"\n");
  const Scene scene = loadScene(dir / "s.toml");
  const Georeferenced geo = Georeferencer(scene.georeference).run();
  ASSERT_EQ(geo.image->extra.size(), 1u);
  EXPECT_EQ(geo.image->extra[0].first, "nir");
  const auto& nir = geo.image->extra[0].second;
  ASSERT_EQ(nir.spec(), geo.image->rgb.spec());
  // The band still counts columns of the source, now on the UTM scene grid.
  const int r = nir.height() / 2;
  double prev = -1;
  int rising = 0, steps = 0;
  for (int c = 10; c < nir.width() - 10; ++c) {
    if (std::isnan(nir(c, r))) continue;
    rising += nir(c, r) > prev;
    ++steps;
    prev = nir(c, r);
  }
  EXPECT_GT(steps, nir.width() / 2);
  EXPECT_GE(rising, steps - 1);
  std::string bad = test::readFile(dir / "s.toml");
  bad.replace(bad.find("nir = 4"), 7, "nir = 9");
  test::writeFile(dir / "bad.toml", bad);
  try {
    Georeferencer{loadScene(dir / "bad.toml").georeference};
    ADD_FAILURE() << "band 9 of a 4-band image was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("image.extra_bands.nir: band 9"), std::string::npos)
        << e.what();
  }
}

// Warnings instead of silence: a water class on the hills, a class with no
// pixel, a haze correction whose dark object is clipped pixels.
TEST(ClassificationWarnings, suspiciousClassMapsAndHazeAreReported) {
  Scene s = loadScene(test::sampleScene());
  // Dark water that takes the shadowed wadis too, and a class nothing matches.
  for (auto& c : s.classify.classes.classes)
    if (c.name == "dark_water") c.boxes = {classify::HsvBox{{0, 360}, {0, 1}, {0, 0.25}}};
  classify::ClassDef none;
  none.name = "never";
  none.cover = classify::Cover::Rock;
  none.boxes = {classify::HsvBox{{0, 1}, {0.999, 1}, {0.999, 1}}};
  s.classify.classes.classes.insert(s.classify.classes.classes.begin(), none);
  ++s.classify.classes.fallback;
  const Georeferenced geo = Georeferencer(s.georeference).run();
  const Classification c = *classifyImage(s.classify, geo);
  const auto w = classificationWarnings(s.classify, c, geo, s.sea.seaLevelM);
  EXPECT_NE(contains(w, "water class \"dark_water\""), "") << testing::PrintToString(w);
  EXPECT_NE(contains(w, "class \"never\" takes no pixel"), "") << testing::PrintToString(w);
  EXPECT_EQ(contains(w, "haze"), "") << testing::PrintToString(w);

  // The reflectance stretched so that everything darker than 0.06 clips to 0.
  Scene clipped = loadScene(test::sampleScene());
  clipped.georeference.image->paths = {test::sampleDir() / "landsat8_sr_reflectance.tif"};
  clipped.georeference.image->valueRange = std::array<double, 2>{0.06, 0.3};
  const Georeferenced g2 = Georeferencer(clipped.georeference).run();
  const Classification c2 = *classifyImage(clipped.classify, g2);
  const auto w2 = classificationWarnings(clipped.classify, c2, g2, clipped.sea.seaLevelM);
  EXPECT_NE(contains(w2, "subtracted nothing"), "") << testing::PrintToString(w2);
  EXPECT_NE(contains(w2, "clipped"), "") << testing::PrintToString(w2);

  // The sample as shipped earns none.
  const Scene plain = loadScene(test::sampleScene());
  const Georeferenced g3 = Georeferencer(plain.georeference).run();
  EXPECT_TRUE(classificationWarnings(plain.classify, *classifyImage(plain.classify, g3), g3,
                                     plain.sea.seaLevelM)
                  .empty());
}
