#include "geo/colour_space.hpp"
#include "geo/error.hpp"
#include "io/image_file.hpp"
#include "pipeline/code_hash.hpp"
#include "scene/scene.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/texturing.hpp"
#include "support/test_support.hpp"
#include "texturing/light_model.hpp"
#include "weights/weighting.hpp"

#include <cstdlib>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
fs::path buildInto(const fs::path& scene, const fs::path& out,
                   const std::vector<std::string>& extra) {
  std::vector<std::string> args{"build", scene.string(), "-o", out.string(), "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::runMacchia(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return out;
}

nlohmann::json report(const fs::path& dir) {
  return nlohmann::json::parse(test::readFile(dir / "report.json"));
}

std::string sceneError(const std::string& textures) {
  return test::sceneErrorOnSampleDem(textures, "tex_scene");
}

// The light sample (test_support.hpp) with one texture parameter changed.
fs::path editedSample(const fs::path& dir) {
  // The preset's textures, limestone's slope factor changed (a list replaces
  // the preset's whole).
  std::string textures = test::presetList("[[textures]]");
  const std::string from =
      "{ param = \"slope\", min = 20, max = 90, curve = \"trapezoid\", ramp = [0.2, 0.0] }";
  const auto at = textures.find(from);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos)
    textures.replace(
        at, from.size(),
        "{ param = \"slope\", min = 12, max = 90, curve = \"trapezoid\", ramp = [0.3, 0.0] }");
  test::writeFile(dir / "edited.toml", test::sampleSceneText(true) + "\n" + textures);
  return dir / "edited.toml";
}
} // namespace

TEST(SampleTexturing, splatChannelsSumTo255OnEveryTexel) {
  const fs::path out = test::sampleBundle();
  const auto j = report(out);
  const int maps = j["splat"]["maps"];
  ASSERT_EQ(maps, 3); // 9 textures
  std::vector<io::Image8> imgs;
  for (int m = 0; m < maps; ++m)
    imgs.push_back(io::readImage8((out / ("splat_" + std::to_string(m) + ".png")).string()));
  const std::size_t texels = std::size_t(imgs[0].width) * imgs[0].height;
  EXPECT_EQ(imgs[0].width, j["splat"]["width"].get<int>());
  for (std::size_t i = 0; i < texels; ++i) {
    int sum = 0;
    for (const auto& im : imgs)
      for (int c = 0; c < 4; ++c)
        sum += im.pixels[i * 4 + std::size_t(c)];
    ASSERT_EQ(sum, 255) << "texel " << i;
  }
  double cover = 0;
  for (auto& [k, v] : j["splat"]["coverage"].items())
    cover += v.get<double>();
  EXPECT_NEAR(cover, 1.0, 1e-6);
  EXPECT_TRUE(j["splat"]["zero_weight_textures"].empty());
  for (const auto& t : j["splat"]["textures"])
    EXPECT_TRUE(fs::exists(out / t["file"].get<std::string>()));
  EXPECT_TRUE(fs::exists(out / "colormap.tif"));
  EXPECT_TRUE(fs::exists(out / "splat_1.tif"));
}

TEST(SampleTexturing, aClassLimitedTextureHasNoWeightOffItsClassesAboveTheCoastalHeight) {
  const Scene scene = loadScene(test::sampleScene());
  Georeferenced geo = Georeferencer(scene.georeference).run();
  const auto classes = classifyImage(scene.classify, geo);
  resolveDem(scene.dem, geo, classes);
  const auto coast = reconstructCoastline(scene.sea, geo, classes);
  const weights::Parameters params(parameterInputs(geo, classes, coast));
  const TextureDef* litter = nullptr;
  for (const auto& t : scene.texturing.textures)
    if (t.name == "maquis_litter") litter = &t;
  ASSERT_TRUE(litter);
  const geo::GridSpec grid = splatGrid(scene.texturing.cellM, geo.elevationM.spec());
  const auto w = weights::GridWeighting({litter->weights}, params, grid).grids()[0];
  std::vector<int> shrubOrTrees;
  for (std::size_t k = 0; k < classes->classes.classes.size(); ++k) {
    const auto c = classes->classes.classes[k].cover;
    if (c == classify::Cover::Shrub || c == classify::Cover::Trees) shrubOrTrees.push_back(int(k));
  }
  int checkedOff = 0, checkedBelow = 0;
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c) {
      const double x = grid.centreX(c), y = grid.centreY(r);
      double m = 0;
      for (int k : shrubOrTrees)
        m += geo::sampleBilinear(classes->weights.perClass[std::size_t(k)], x, y);
      const double infl = geo::sampleBilinear(coast.classInfluence, x, y) *
                          geo::sampleBilinear(classes->weights.coverage, x, y);
      if (m == 0.0 && infl >= 0.999999) {
        EXPECT_EQ(w(c, r), 0.0f);
        ++checkedOff;
      }
      const double z = geo::sampleBilinear(geo.elevationM, x, y);
      if (infl == 0.0 && z > 2.5 && geo::sampleBilinear(geo.terrain.slopeDeg, x, y) < 30) {
        EXPECT_GT(w(c, r), 0.0f); // below h_c the class factor is 1
        ++checkedBelow;
      }
    }
  EXPECT_GT(checkedOff, 10000);
  EXPECT_GT(checkedBelow, 10);
}

TEST(StageCache, isReusedWhenNothingChangedAndOnlyDownstreamStagesRerun) {
  const fs::path dir = test::freshDir("cache_reuse");
  const std::string cache = (dir / "cache").string();
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  const auto first = report(buildInto(scene, dir / "a", {"--cache-dir", cache}));
  for (const char* s : {"georeference", "classify", "coast", "texture"})
    EXPECT_FALSE(first["stages"][s]["reused"]) << s;
  const auto second = report(buildInto(scene, dir / "b", {"--cache-dir", cache}));
  for (const char* s : {"georeference", "classify", "coast", "texture"}) {
    EXPECT_TRUE(second["stages"][s]["reused"]) << s;
    // The time spent now, and apart the time it took when computed.
    EXPECT_EQ(second["stages"][s]["computed_seconds"], first["stages"][s]["seconds"]) << s;
    EXPECT_FALSE(first["stages"][s].contains("computed_seconds")) << s;
  }
  EXPECT_LT(second["stages"]["texture"]["seconds"].get<double>(),
            second["stages"]["texture"]["computed_seconds"].get<double>());
  for (const char* f :
       {"splat_0.png", "colormap.tif", "classes.tif", "dem_local.tif", "coast.geojson"})
    EXPECT_EQ(test::readFile(dir / "a" / f), test::readFile(dir / "b" / f)) << f;

  // A texture parameter changes: texturing reruns, the rest is reused, and the
  // result equals a build without any cache.
  const fs::path edited = editedSample(dir);
  const auto third = report(buildInto(edited, dir / "c", {"--cache-dir", cache}));
  for (const char* s : {"georeference", "classify", "coast"})
    EXPECT_TRUE(third["stages"][s]["reused"]) << s;
  EXPECT_FALSE(third["stages"]["texture"]["reused"]);
  buildInto(edited, dir / "d", {"--no-cache"});
  for (const char* f :
       {"splat_0.png", "splat_1.png", "colormap.png", "colormap.tif", "classes.tif"})
    EXPECT_EQ(test::readFile(dir / "c" / f), test::readFile(dir / "d" / f)) << f;
  EXPECT_NE(test::readFile(dir / "a" / "splat_0.png"), test::readFile(dir / "c" / "splat_0.png"));
}

TEST(StageCache, aDamagedEntryIsAMissNotAnError) {
  const fs::path dir = test::freshDir("cache_damaged");
  const std::string cache = (dir / "cache").string();
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  buildInto(scene, dir / "a", {"--cache-dir", cache});
  for (const auto& e : fs::directory_iterator(cache)) {
    std::string bytes = test::readFile(e.path());
    bytes[bytes.size() / 2] ^= 0x5A;
    test::writeFile(e.path(), bytes);
  }
  const auto j = report(buildInto(scene, dir / "b", {"--cache-dir", cache}));
  EXPECT_FALSE(j["stages"]["georeference"]["reused"]);
  EXPECT_EQ(test::readFile(dir / "a" / "splat_0.png"), test::readFile(dir / "b" / "splat_0.png"));
}

// A cache written by another build (older sources, another compiler or library
// version) must miss: every key holds the build's code hash, which
// cmake/CodeHash.cmake computes from the stage sources and versions.
TEST(StageCache, keysHoldACodeHashThatChangesWithAnySourceOrVersion) {
  const std::string own = codeHash();
  ASSERT_EQ(own.size(), 64u);
  EXPECT_EQ(own.find_first_not_of("0123456789abcdef"), std::string::npos) << own;

  const fs::path dir = test::freshDir("code_hash");
  test::writeFile(dir / "a.cpp", "int a = 1;\n");
  test::writeFile(dir / "b.hpp", "#pragma once\n");
  test::writeFile(dir / "list.txt", (dir / "b.hpp").string() + "\n" + (dir / "a.cpp").string());
  auto hash = [&](const std::string& extra) {
    const fs::path out = dir / "code_hash.cpp";
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on long + chains.
    std::string cmd;
    for (const std::string& part :
         {std::string(MACCHIA_CMAKE), "-DROOT=" + dir.string(),
          "-DLIST_FILE=" + (dir / "list.txt").string(), "-DEXTRA=" + extra,
          "-DOUT_FILE=" + out.string(), std::string("-P"),
          std::string(MACCHIA_SOURCE_DIR) + "/cmake/CodeHash.cmake"})
      cmd.append("'").append(part).append("' ");
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string text = test::readFile(out);
    const auto q = text.find("return \"");
    return q == std::string::npos ? std::string() : text.substr(q + 8, 64);
  };
  const std::string h1 = hash("GNU 12.2.0 GDAL 3.6.2");
  ASSERT_EQ(h1.size(), 64u);
  EXPECT_EQ(hash("GNU 12.2.0 GDAL 3.6.2"), h1);
  test::writeFile(dir / "a.cpp", "int a = 2;\n");
  const std::string h2 = hash("GNU 12.2.0 GDAL 3.6.2");
  EXPECT_NE(h2, h1);
  EXPECT_NE(hash("GNU 12.2.0 GDAL 3.6.3"), h2);
}

TEST(TextureRules, badTexturesAreClearErrorsNamingTheKey) {
  const std::string head = "[[textures]]\nname = \"t\"\nprocedural = \"limestone\"\n";
  EXPECT_NE(sceneError(head + "weights = [{ param = \"slope\", min = 40, max = 10 }]\n")
                .find("s.toml:6 textures[0].weights[0].max: inverted range: expected min < max, "
                      "got min 40, max 10"),
            std::string::npos);
  EXPECT_NE(sceneError(head + "weights = [{ param = \"moisture\", min = 0, max = 1 }]\n")
                .find("textures[0].weights[0].param: expected one of \"elevation\""),
            std::string::npos);
  EXPECT_NE(sceneError(head +
                       "weights = [{ param = \"slope\", min = 0, max = 30, curve = \"points\", "
                       "points = [0.0, 1.0, 0.6, 0.5, 0.4, 0.0] }]\n")
                .find("points: curve points out of order"),
            std::string::npos);
  EXPECT_NE(sceneError("[[textures]]\nname = \"t\"\npath = \"nowhere/rock.png\"\n")
                .find("textures[0].path: texture file not found: "),
            std::string::npos);
  EXPECT_NE(sceneError("[[textures]]\nname = \"t\"\nprocedural = \"granite\"\n")
                .find("textures[0].procedural: expected one of \"limestone\""),
            std::string::npos);
  EXPECT_NE(
      sceneError(head + "weights = [{ param = \"custom\", raster = \"wind\", min = 0, max = 1 }]\n")
          .find("no [[rasters]] entry is named \"wind\""),
      std::string::npos);
  // The scene's own class factor naming no class of the scene (the preset's
  // classes apart: the scene has none of its own here).
  EXPECT_NE(sceneError("[scene]\npreset = \"none\"\n" + head +
                       "weights = [{ param = \"class\", classes = [\"maquis\"] }]\n")
                .find("no class is named \"maquis\""),
            std::string::npos);
  EXPECT_NE(sceneError(head + "weights = [{ param = \"class\", classes = [\"machia\"] }]\n")
                .find("no class is named \"machia\""),
            std::string::npos);
}

TEST(Texturing, customRastersAndUserTexturesWork) {
  geo::initGdal();
  const fs::path dir = test::freshDir("tex_custom");
  // A user texture (PNG) and a "moisture" raster: the DEM itself rescaled.
  io::Image8 tex{8, 8, 3, std::vector<std::uint8_t>(8 * 8 * 3, 90)};
  io::writeImage((dir / "moss.png").string(), tex);
  test::writeFile(
      dir / "s.toml",
      "[dem]\npath = \"" + (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
          "\"\n[frame]\nextent_lonlat = [34.95, 32.78, 35.0, 32.83]\ncell_m = 60\n"
          "[[rasters]]\nname = \"moisture\"\npath = \"" +
          (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
          "\"\n[[textures]]\nname = \"moss\"\npath = \"moss.png\"\n"
          "weights = [{ param = \"custom\", raster = \"moisture\", min = 100, max = 1000 }]\n"
          "[[textures]]\nname = \"sand\"\nprocedural = \"beach_sand\"\n"
          "weights = [{ param = \"elevation\", min = -10, max = 100 }]\n");
  const auto out = buildInto(dir / "s.toml", dir / "out", {"--no-cache"});
  const auto j = report(out);
  EXPECT_GT(j["splat"]["coverage"]["moss"].get<double>(), 0.05);
  EXPECT_GT(j["splat"]["coverage"]["sand"].get<double>(), 0.05);
  EXPECT_EQ(j["splat"]["textures"][0]["source"], "moss.png");
  EXPECT_NEAR(j["splat"]["textures"][0]["mean_colour"][0].get<double>(), 90.0, 0.5);
}

// [[textures]] tint multiplies the texture's colours in linear light (it was
// parsed, documented and hashed, but nothing read it).
TEST(SampleTexturing, tintMultipliesTheTexturesColoursInLinearLight) {
  Scene scene = loadScene(test::writeSampleScene(test::freshDir("tint"), true));
  Georeferenced geo = Georeferencer(scene.georeference).run();
  const auto classes = classifyImage(scene.classify, geo);
  resolveDem(scene.dem, geo, classes);
  const auto coast = reconstructCoastline(scene.sea, geo, classes);
  const SkyView sky = computeSkyView(geo);
  scene.texturing.textures.resize(2);
  for (auto& t : scene.texturing.textures)
    t.tint = {1.0, 1.0, 1.0};
  const auto plain = textureTerrain(scene.texturing, geo, classes, coast, sky);
  scene.texturing.textures[0].tint = {0.5, 1.0, 0.25};
  const auto tinted = textureTerrain(scene.texturing, geo, classes, coast, sky);
  ASSERT_TRUE(plain && tinted);
  const auto& a = plain->textures[0];
  const auto& b = tinted->textures[0];
  const double factors[3] = {0.5, 1.0, 0.25};
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(geo::srgb8ToLinear(b.meanSrgb[c]) / geo::srgb8ToLinear(a.meanSrgb[c]), factors[c],
                0.05 * factors[c]) // 8-bit rounding of dark values
        << "channel " << c;
  EXPECT_EQ(plain->textures[1].pixels, tinted->textures[1].pixels); // only its own texture
}

// A camera opens up as the sun sinks, part way; from 60° up it is the fixed
// exposure the de-lit albedo was made with, and the tone curve inverts exactly
// at any exposure (the albedo of a low acquisition sun renders back as its image).
TEST(LightModel, exposureOpensUpAtDuskAndTheToneCurveInvertsAtAnyExposure) {
  EXPECT_DOUBLE_EQ(texturing::exposureAt(60.0), 0.72);
  EXPECT_DOUBLE_EQ(texturing::exposureAt(75.0), 0.72);
  double last = 0.72;
  for (double el : {45.0, 30.0, 15.0, 5.0, 1.0}) {
    const double e = texturing::exposureAt(el);
    EXPECT_GT(e, last) << el;
    last = e;
  }
  EXPECT_LE(texturing::exposureAt(-5.0), 3 * 0.72 + 1e-12);
  for (double exposure : {0.72, 1.3, 2.1})
    for (double y : {0.02, 0.2, 0.5, 0.9}) {
      const double c = texturing::inverseToneMap(y, exposure);
      EXPECT_NEAR(texturing::toneMap(c, exposure), y, 1e-9) << exposure << " " << y;
    }
}
