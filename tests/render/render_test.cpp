// Rendering tests: EGL surfaceless (llvmpipe in CI), small frames. Label "gl".
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "support/image_compare.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
const bundle::SceneBundle& sample() {
  static const bundle::SceneBundle b = bundle::loadBundle(test::sampleBundle());
  return b;
}

bundle::CameraPose camera(double lat, double lon, double agl, double heading, double pitch,
                          double fov = 70) {
  bundle::CameraRequest r;
  r.lat = lat;
  r.lon = lon;
  r.aglM = agl;
  r.headingDeg = heading;
  r.pitchDeg = pitch;
  r.fovDeg = fov;
  return bundle::resolveCamera(sample(), r);
}

io::Image8 shot(const bundle::CameraPose& pose, int w, int h, render::FrameStats* stats = nullptr) {
  auto img = render::renderOffscreen(sample(), pose, w, h);
  if (stats) *stats = img.stats;
  return io::Image8{img.width, img.height, 3, img.rgb};
}

struct Rgb {
  double r, g, b;
};
Rgb meanIn(const io::Image8& img, int y0, int y1) {
  Rgb m{0, 0, 0};
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < img.width; ++x, ++n) {
      const auto* p = img.at(x, y);
      m.r += p[0], m.g += p[1], m.b += p[2];
    }
  return {m.r / n, m.g / n, m.b / n};
}
} // namespace

TEST(Render, fromTheCarmelRidgeTheSeaIsBlueAndTheTopIsSky) {
  // The camera: about lat 32.80, lon 34.99, 150 m above ground, heading 290°.
  const auto img = shot(camera(32.80, 34.99, 150, 290, 0), 320, 180);
  const Rgb sky = meanIn(img, 0, 30);
  EXPECT_GT(sky.b, sky.r + 15);
  // 20-30° up, away from the morning sun: the darker side of a clear sky.
  EXPECT_GT(sky.b, 140);
  // Below the horizon (row 90) and above the shore, the view crosses 3-8 km of open sea.
  const Rgb sea = meanIn(img, 100, 110);
  EXPECT_GT(sea.b, sea.r + 15) << sea.r << " " << sea.g << " " << sea.b;
  EXPECT_GT(sea.b, sea.g);
  // The lower part is the ridge's own slope: warm ground, not sky or sea.
  const Rgb ground = meanIn(img, 130, 180);
  EXPECT_GT(ground.r, ground.b + 30);
}

TEST(Render, terrainOccludesTheSkyBehindARidge) {
  // From the coastal plain south-west of the Carmel, looking north-east at the ridge.
  const bundle::CameraPose pose = camera(32.785, 34.955, 2, 60, 2, 60);
  const auto img = shot(pose, 320, 180);
  // The ridge's top seen from here: march the DEM along the view direction.
  const auto& s = sample();
  const glm::dvec3 f = bundle::forwardOf(s, pose);
  const glm::dvec2 dir = glm::normalize(glm::dvec2(f.x, f.y));
  double ridge = -90;
  for (double d = 50; d < 6000; d += 10) {
    const double x = pose.position.x + dir.x * d, y = pose.position.y + dir.y * d;
    if (!s.grid.contains(x, y)) break;
    ridge =
        std::max(ridge, std::atan2(geo::sampleBilinear(s.elevationM, x, y) - pose.position.z, d) *
                            180 / M_PI);
  }
  ASSERT_GT(ridge, 3.0); // the Carmel rises well above the eye here
  // Image rows of the centre column at elevation angles a, with pitch 2° and a vertical fov from
  // 60° across.
  const double vfov = bundle::verticalFovRad(pose, 320.0 / 180.0) * 180 / M_PI;
  auto rowOf = [&](double angle) {
    const double t = std::tan((angle - pose.pitchDeg) * M_PI / 180) / std::tan(vfov * M_PI / 360);
    return int(std::lround((1 - t) * 0.5 * 180));
  };
  const int ridgeRow = rowOf(ridge);
  ASSERT_GT(ridgeRow, 10);
  // Below the ridge line: terrain (warm); well above it: sky (cool).
  const Rgb ground = meanIn(img, ridgeRow + 6, std::min(179, ridgeRow + 16));
  const Rgb above = meanIn(img, 0, std::max(1, ridgeRow - 25));
  EXPECT_GT(ground.r, ground.b) << "row " << ridgeRow;
  EXPECT_GT(above.b, above.r);
}

TEST(Render, tileLodFallsWithDistance) {
  render::OffscreenContext ctx;
  render::Renderer r(sample());
  const bundle::CameraPose pose = camera(32.80, 34.99, 150, 290, -5);
  const auto lods = r.chooseLods(pose, 1280, 720);
  std::vector<std::pair<double, int>> byDistance;
  for (std::size_t t = 0; t < lods.size(); ++t) {
    if (lods[t] < 0) continue;
    const auto& tile = sample().tiles[t];
    glm::dvec3 q;
    for (int k = 0; k < 3; ++k)
      q[k] = std::clamp(pose.position[k], double(tile.boxMin[k]), double(tile.boxMax[k]));
    byDistance.emplace_back(glm::length(q - pose.position), lods[t]);
  }
  std::sort(byDistance.begin(), byDistance.end());
  ASSERT_GT(byDistance.size(), 8u);
  for (std::size_t i = 1; i < byDistance.size(); ++i)
    EXPECT_GE(byDistance[i].second, byDistance[i - 1].second) << i;
  EXPECT_EQ(byDistance.front().second, 0);
  EXPECT_GT(byDistance.back().second, 0);
  EXPECT_LT(std::count(lods.begin(), lods.end(), -1), long(lods.size())); // some culled, not all
  EXPECT_GT(std::count(lods.begin(), lods.end(), -1), 0);
}

TEST(Render, goldenImagesOfTheSample) {
  struct Shot {
    const char* name;
    bundle::CameraPose pose;
  };
  const Shot shots[] = {{"ridge_wnw", camera(32.80, 34.99, 150, 290, -8)},
                        {"aerial_cape", camera(32.79, 34.995, 2200, 330, -38, 60)},
                        {"shore_south", camera(32.79, 34.952, 3, 10, -3, 75)},
                        // Over the city at 150 m, towards the port (issue 20).
                        {"city", camera(32.815, 34.992, 150, 330, -20)}};
  for (const Shot& s : shots) {
    const std::string why =
        test::compareToGolden(shot(s.pose, 320, 180), std::string("render_") + s.name);
    EXPECT_TRUE(why.empty()) << why;
  }
}

// The town is drawn: over the city the frame holds buildings near (windows,
// roof meshes) and far, and looking away from it none.
TEST(Render, theCityIsDrawnWithTwoLevelsOfDetail) {
  ASSERT_GT(sample().buildings.size(), 3000u);
  render::OffscreenContext ctx;
  render::Renderer r(sample());
  const auto city = r.draw(camera(32.815, 34.992, 150, 330, -20), 320, 180);
  EXPECT_GT(city.buildingsNear, 50u);
  EXPECT_GT(city.buildingsFar, 200u);
  const auto sea = r.draw(camera(32.79, 34.952, 3, 250, -3, 75), 320, 180);
  EXPECT_EQ(sea.buildingsNear + sea.buildingsFar, 0u);
}

TEST(RenderCommand, writesThePngAndStats) {
  const fs::path dir = test::freshDir("render_cmd");
  const auto r =
      test::runMacchia({"render", sample().dir.string(), "--lat", "32.80", "--lon", "34.99",
                        "--agl", "150", "--heading", "290", "--pitch", "-8", "--size", "160x90",
                        "-o", (dir / "shot.png").string(), "--stats"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["triangles"].get<int>(), 100);
  EXPECT_GT(j["tiles_drawn"].get<int>(), 0);
  EXPECT_GT(j["frame_ms"].get<double>(), 0);
  const auto img = io::readImage8((dir / "shot.png").string());
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(img.height, 90);

  // In the maquis at eye height: grass regions and billboards, and plants at
  // every mesh LOD (near ones as meshes, far ones as impostors).
  const auto m =
      test::runMacchia({"render", sample().dir.string(), "--lat", "32.8070", "--lon", "34.9832",
                        "--agl", "1.7", "--heading", "60", "--pitch", "-4", "--size", "160x90",
                        "-o", (dir / "maquis.png").string(), "--stats"});
  ASSERT_EQ(m.exitCode, 0) << m.err;
  const auto k = nlohmann::json::parse(m.out);
  EXPECT_GT(k["grass_regions"].get<int>(), 0);
  EXPECT_GT(k["billboards"].get<int>(), 100);
  ASSERT_EQ(k["instances_per_lod"].size(), 4u) << k.dump();
  for (int lod = 0; lod < 4; ++lod)
    EXPECT_GT(k["instances_per_lod"][lod].get<int>(), 0) << "LOD " << lod << ": " << k.dump();
}

TEST(RenderCommand, badCamerasAndBundlesAreClearErrors) {
  const std::string dir = sample().dir.string();
  const std::string out = (test::freshDir("render_bad") / "x.png").string();
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const Case cases[] = {
      {{"--pitch", "95"}, "render --pitch: expected degrees in -90..90"},
      {{"--fov", "0"}, "render --fov: expected a horizontal field of view in (0, 180)"},
      {{"--lat", "40.0", "--lon", "20.0"}, "is outside the scene"},
      {{"--size", "12xfoo"}, "render --size: expected WxH"},
      {{"--alt", "1", "--lat", "32.80", "--lon", "34.99"}, "is below the ground"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"render", dir, "-o", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = test::runMacchia(args);
    EXPECT_EQ(r.exitCode, 2) << c.expected;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  const fs::path broken = test::freshDir("render_broken");
  fs::copy(dir, broken / "b", fs::copy_options::recursive);
  fs::remove(broken / "b" / "terrain.glb");
  const auto r = test::runMacchia({"render", (broken / "b").string(), "-o", out});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("terrain.glb is missing"), std::string::npos) << r.err;
}

// As many splat maps as the textures need: 20 textures give five RGBA maps,
// every texel's weights over all of them sum to 255, and the renderer draws
// the scene with all five bound. 33 textures are a clear error.
TEST(Render, twentyTexturesGiveFiveSplatMapsAndRender) {
  const fs::path dir = test::freshDir("render_20tex");
  const char* kinds[] = {"limestone",  "terra_rossa", "dry_grass",    "green_grass",
                         "beach_sand", "pebbles",     "maquis_litter"};
  std::string toml = "[scene]\nseed = 3\n[synthetic]\norigin_lat = 43.0\norigin_lon = 16.0\n"
                     "width = 96\nheight = 96\ncell_m = 20\nmin_m = -30\nmax_m = 400\n"
                     "island_falloff = 0.4\n[texturing]\ntexture_size = 64\n";
  for (int i = 0; i < 20; ++i)
    toml += "[[textures]]\nname = \"t" + std::to_string(i) + "\"\nprocedural = \"" + kinds[i % 7] +
            "\"\ntint = [" + std::to_string(0.6 + 0.04 * i) + ", 1.0, 1.0]\n" +
            "weights = [{ param = \"elevation\", min = " + std::to_string(-40 + 14 * i) +
            ", max = " + std::to_string(10 + 14 * i) + " }]\n";
  test::writeFile(dir / "s.toml", toml);
  const fs::path out = dir / "out";
  auto r = test::runMacchia({"build", (dir / "s.toml").string(), "-o", out.string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto report = nlohmann::json::parse(test::readFile(out / "report.json"));
  EXPECT_EQ(report["splat"]["maps"], 5);
  EXPECT_EQ(report["splat"]["textures"].size(), 20u);
  std::vector<io::Image8> maps;
  for (int m = 0; m < 5; ++m)
    maps.push_back(io::readImage8((out / ("splat_" + std::to_string(m) + ".png")).string()));
  EXPECT_FALSE(fs::exists(out / "splat_5.png"));
  std::size_t lastMapUsed = 0;
  for (int y = 0; y < maps[0].height; y += 3)
    for (int x = 0; x < maps[0].width; x += 3) {
      int sum = 0;
      for (auto& m : maps)
        for (int c = 0; c < 4; ++c)
          sum += m.at(x, y)[c];
      ASSERT_EQ(sum, 255) << x << "," << y;
      lastMapUsed +=
          maps[4].at(x, y)[0] + maps[4].at(x, y)[1] + maps[4].at(x, y)[2] + maps[4].at(x, y)[3] > 0;
    }
  EXPECT_GT(lastMapUsed, 0u); // the high textures (16..19) are somewhere on the island

  r = test::runMacchia({"render", out.string(), "--lat", "43.0", "--lon", "16.0", "--agl", "900",
                        "--heading", "0", "--pitch", "-60", "--size", "160x90", "-o",
                        (dir / "shot.png").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto img = io::readImage8((dir / "shot.png").string());
  double lo = 255, hi = 0;
  for (int y = 45; y < 90; ++y)
    for (int x = 0; x < 160; ++x) {
      const double v = img.pixels[(std::size_t(y) * 160 + x) * 3 + 1];
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  EXPECT_GT(hi - lo, 20.0); // textured ground, not one flat colour

  std::string many = toml;
  for (int i = 20; i < 33; ++i)
    many += "[[textures]]\nname = \"t" + std::to_string(i) + "\"\nprocedural = \"pebbles\"\n";
  test::writeFile(dir / "many.toml", many);
  r = test::runMacchia({"build", (dir / "many.toml").string(), "-o", (dir / "x").string(), "-q"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("textures: at most 32 textures (8 splat maps)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x"));
}
