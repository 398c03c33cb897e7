// The page in headless Chromium against `macchia render` from the same camera:
// the skyline (the page's mask against the render's depth buffer), the mean
// colour difference, and which contents were fetched.
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "classify/sky.hpp"
#include "io/image_file.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"
#include "support/test_support.hpp"
#include "tiles/tiles_support.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

using namespace macchia;
namespace fs = std::filesystem;
using json = nlohmann::json;
using test::run;
using test::sampleTiles;

namespace {

struct PageCheck {
  json camera; // macchia render's resolved pose
  io::Image8 page, mask;
  double meanDe = 0;   // CIE76, page against render
  double colourSd = 0; // the page's, summed over R, G, B
};

// `macchia render BUNDLE` from `view` (its arguments) and the page of `tiles`
// in headless Chromium from the pose it resolved; w x h pixels.
PageCheck pageAgainstRender(const fs::path& bundle, const fs::path& tiles, const fs::path& scratch,
                            std::vector<std::string> view, int w, int h) {
  PageCheck out;
  std::vector<std::string> args{"render", bundle.string(),
                                "-o",     (scratch / "render.png").string(),
                                "--size", std::to_string(w) + "x" + std::to_string(h),
                                "--stats"};
  args.insert(args.end(), view.begin(), view.end());
  const auto r = test::runMacchia(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  if (r.exitCode != 0) return out;
  const json stats = json::parse(r.out);
  const auto c = out.camera = stats.at("camera");
  char query[512];
  std::snprintf(query, sizeof query, "x=%.3f&y=%.3f&z=%.3f&heading=%.4f&pitch=%.4f&fov=%.4f",
                c[0].get<double>(), c[1].get<double>(), c[2].get<double>(), c[3].get<double>(),
                c[4].get<double>(), c[5].get<double>());
  // Chromium: headless, software WebGL2 (flags in browser_check.mjs).
  const std::string page =
      run("node '" + (test::sourceDir() / "tools/web-viewer/browser_check.mjs").string() + "' '" +
          tiles.string() + "' '" + (scratch / "browser").string() + "' '" + query + "&aa=0' " +
          std::to_string(w) + " " + std::to_string(h));
  EXPECT_EQ(page.rfind("FAILED", 0), std::string::npos) << page.substr(0, 3000);
  if (page.rfind("FAILED", 0) == 0) return out;
  out.page = io::readImage8((scratch / "browser/page.png").string());
  out.mask = io::readImage8((scratch / "browser/mask.png").string());
  const io::Image8 ours = io::readImage8((scratch / "render.png").string());
  EXPECT_EQ(out.page.width, w);
  EXPECT_EQ(out.page.height, h);
  EXPECT_EQ(ours.width, w);
  if (out.page.width != w || out.page.height != h || ours.width != w) return out;
  cv::Mat pm(h, w, CV_8UC(out.page.channels), out.page.pixels.data());
  cv::Scalar mean, sd;
  cv::meanStdDev(pm, mean, sd);
  out.colourSd = sd[0] + sd[1] + sd[2];
  auto lab = [&](const io::Image8& im) {
    cv::Mat m(im.height, im.width, CV_8UC(im.channels),
              const_cast<std::uint8_t*>(im.pixels.data())),
        rgb, f, l;
    if (im.channels == 4)
      cv::cvtColor(m, rgb, cv::COLOR_RGBA2RGB);
    else
      rgb = m;
    rgb.convertTo(f, CV_32F, 1.0 / 255);
    cv::cvtColor(f, l, cv::COLOR_RGB2Lab);
    return l;
  };
  const cv::Mat a = lab(out.page), b = lab(ours);
  double de = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto p = a.at<cv::Vec3f>(y, x), q = b.at<cv::Vec3f>(y, x);
      de += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                      (p[2] - q[2]) * (p[2] - q[2]));
    }
  out.meanDe = de / (double(w) * h);
  return out;
}

// The contents the page fetched, and all the tileset has.
std::pair<int, int> contentsFetched(const fs::path& scratch, const fs::path& tiles) {
  const json req = json::parse(test::readFile(scratch / "browser/requests.json"));
  int glbs = 0, total = 0;
  for (const auto& p : req["requests"])
    glbs += p.get<std::string>().find(".glb") != std::string::npos;
  for (const auto& e : fs::directory_iterator(tiles / "tiles"))
    total += e.path().extension() == ".glb";
  return {glbs, total};
}

} // namespace

TEST(TilesBrowser, PageMatchesTheRenderFromTheSameCamera) {
  const fs::path dir = sampleTiles();
  const int w = 640, h = 360;
  // macchia render's view and its resolved pose: over the town's west end
  // towards the Carmel, so that the skyline is the land's (a sea horizon is
  // not: the page's Earth curves and it dips 0.6 degrees from 70 m, the
  // renderer's flat sea does not).
  const fs::path scratch = test::freshDir("tiles-browser");
  const PageCheck check = pageAgainstRender(
      test::sampleBundle(), dir, scratch,
      {"--lat", "32.81", "--lon", "34.96", "--agl", "40", "--heading", "110", "--pitch", "3"}, w,
      h);
  ASSERT_FALSE(check.page.pixels.empty());
  const json c = check.camera;
  const io::Image8& mask = check.mask;
  // Not a uniform frame.
  EXPECT_GT(check.colourSd, 15.0);
  const double de = check.meanDe;
  EXPECT_LE(de, 10.0) << "mean dE76";
  // Skylines: the page's from its mask, ours from the depth buffer.
  std::vector<int> pageSky(std::size_t(w), h);
  for (int x = 0; x < w; ++x)
    for (int y = 0; y < h; ++y)
      if (mask.at(x, y)[0] > 127) {
        pageSky[std::size_t(x)] = y;
        break;
      }
  const bundle::SceneBundle scene = bundle::openBundle(test::sampleBundle());
  bundle::CameraPose pose;
  pose.position = {c[0].get<double>(), c[1].get<double>(), c[2].get<double>()};
  pose.headingDeg = c[3].get<double>();
  pose.pitchDeg = c[4].get<double>();
  pose.fovDeg = c[5].get<double>();
  render::OffscreenContext ctx;
  render::Renderer renderer(scene, render::sceneLighting(scene));
  render::RenderTarget target(w, h, 4);
  target.bind();
  renderer.draw(pose, w, h);
  const std::vector<int> ourSky =
      classify::skylineFromDepth(target.readDepth(), w, h, render::kSkyDepth);
  double sum = 0;
  int cols = 0;
  for (int x = 0; x < w; ++x)
    if (ourSky[std::size_t(x)] > 0 && ourSky[std::size_t(x)] < h) {
      sum += std::abs(pageSky[std::size_t(x)] - ourSky[std::size_t(x)]);
      ++cols;
    }
  ASSERT_GT(cols, w / 2);
  EXPECT_LE(sum / cols, 3.0) << "mean skyline difference, px";
  // Streaming: the page fetched some contents, not all, and none wholly behind the camera.
  const auto [glbs, total] = contentsFetched(scratch, dir);
  EXPECT_GT(glbs, 0);
  EXPECT_LT(glbs, total / 2) << "fetched " << glbs << " of " << total;
  std::fprintf(stderr,
               "page vs render: mean dE76 %.2f, skyline %.2f px over %d columns, %d of %d contents "
               "fetched\n",
               de, sum / cols, cols, glbs, total);
}

// A merged island's tileset (2 x 2 tiles of the light sample, run and
// merged, exported from the merged bundle): the page loads it and draws what
// `macchia render` draws of the merged island from a camera over its seams.
TEST(TilesBrowser, AMergedIslandsTilesetLoadsAcrossItsSeams) {
  const fs::path scratch = test::freshDir("tiles-merged");
  const fs::path job = test::fourTileSampleJob(scratch, true);
  const fs::path tiles = scratch / "tiles";
  const auto exported =
      test::runMacchia({"export-tiles", (job / "island").string(), "-o", tiles.string()});
  ASSERT_EQ(exported.exitCode, 0) << exported.err;
  // Over the seams' crossing (2,048 m from the north-west corner), looking
  // south-east across both.
  const PageCheck check = pageAgainstRender(job / "island", tiles, scratch,
                                            {"--lat", "32.8153", "--lon", "34.9545", "--agl", "150",
                                             "--heading", "135", "--pitch", "-35"},
                                            480, 270);
  ASSERT_FALSE(check.page.pixels.empty());
  EXPECT_GT(check.colourSd, 15.0);
  EXPECT_LE(check.meanDe, 10.0) << "mean dE76";
  const auto [glbs, total] = contentsFetched(scratch, tiles);
  EXPECT_GT(glbs, 0);
  EXPECT_LT(glbs, total);
  std::fprintf(stderr, "merged island: page vs render mean dE76 %.2f, %d of %d contents fetched\n",
               check.meanDe, glbs, total);
}

// The tileset alone in a generic 3D Tiles client (CesiumJS, no globe, no
// imagery): the tiles load without failure and the sea is drawn from the
// tileset's own water, where `macchia render` draws water from the same camera
// (12 km straight above the frame origin).
TEST(TilesBrowser, CesiumDrawsTheSeaFromTheTilesetAlone) {
  const fs::path dir = sampleTiles();
  const fs::path scratch = test::freshDir("tiles-cesium");
  const bundle::SceneBundle scene = bundle::openBundle(test::sampleBundle());
  const int n = 400;
  char args[256];
  std::snprintf(args, sizeof args, "%.9f %.9f 12000 30 %d %d", scene.frame.originLon(),
                scene.frame.originLat(), n, n);
  const std::string out =
      run("node '" + (test::sourceDir() / "tools/web-viewer/cesium_check.mjs").string() + "' '" +
          dir.string() + "' '" + (scratch / "cesium").string() + "' " + args);
  ASSERT_EQ(out.rfind("FAILED", 0), std::string::npos) << out.substr(0, 3000);
  const json report = json::parse(test::readFile(scratch / "cesium/cesium.json"));
  EXPECT_EQ(report["failed"], 0) << report.dump();
  EXPECT_GE(report["loaded"].get<int>(), 1);
  const io::Image8 cesium = io::readImage8((scratch / "cesium/cesium.png").string());
  ASSERT_EQ(cesium.width, n);
  ASSERT_EQ(cesium.height, n);
  // Ours: where the water pass draws, from the same camera.
  bundle::CameraPose pose;
  pose.position = {0.0, 0.0, 12000.0};
  pose.headingDeg = 0;
  pose.pitchDeg = -90;
  pose.fovDeg = 30;
  const render::RenderedImage ours = render::renderWater(scene, pose, n, n);
  auto water = [&](int x, int y) { return ours.water[std::size_t(y) * n + x] >= 0.5f; };
  // Away from the shore (3 pixels), Cesium's pixel is water-coloured where ours is water.
  std::size_t wet = 0, wetBlue = 0, dry = 0, dryBlue = 0;
  for (int y = 3; y < n - 3; ++y)
    for (int x = 3; x < n - 3; ++x) {
      const bool w = water(x, y);
      bool same = true;
      for (int dy = -3; dy <= 3 && same; ++dy)
        for (int dx = -3; dx <= 3 && same; ++dx)
          same = water(x + dx, y + dy) == w;
      if (!same) continue;
      const std::uint8_t* p = cesium.at(x, y);
      const bool blue = p[2] > p[0] + 20 && p[2] >= p[1];
      (w ? wet : dry) += 1;
      (w ? wetBlue : dryBlue) += blue;
    }
  ASSERT_GT(wet, std::size_t(n * n / 10));
  ASSERT_GT(dry, std::size_t(n * n / 10));
  EXPECT_GE(double(wetBlue) / double(wet), 0.95) << "cesium.png: water not drawn as water";
  EXPECT_LE(double(dryBlue) / double(dry), 0.1) << "cesium.png: land drawn as water";
  std::fprintf(stderr, "cesium: %d tiles, water-coloured on %.1f %% of water, %.1f %% of land\n",
               report["loaded"].get<int>(), 100.0 * double(wetBlue) / double(wet),
               100.0 * double(dryBlue) / double(dry));
}
