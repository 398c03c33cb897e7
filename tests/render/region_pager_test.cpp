// The cover is paged in by distance: what is resident follows the camera and
// the reach, not the size of the scene; a paged render equals a whole one.
#include "bundle/camera.hpp"
#include "geo/error.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/region_pager.hpp"
#include "render/renderer.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;
using namespace macchia::render;

namespace {
// 40 x 30 regions of 100 m; region r holds r plants.
scatter::RegionGrid grid() {
  scatter::RegionGrid g;
  g.xMinM = 0, g.yMaxM = 3000, g.regionM = 100, g.cols = 40, g.rows = 30;
  return g;
}
RegionCover cover(int r) {
  RegionCover c;
  c.plants.resize(std::size_t(r));
  return c;
}
} // namespace

TEST(RegionPager, residentRegionsAreThoseWithinReachAndFollowTheCamera) {
  const auto g = grid();
  std::set<int> asked;
  RegionPager pager(
      g, 250,
      [&](int r) {
        asked.insert(r);
        return cover(r);
      },
      false);
  pager.update(1000, 1500);
  std::set<int> in;
  for (const auto& [r, c] : pager.resident())
    in.insert(r);
  const auto want = RegionPager::near(g, 1000, 1500, 250);
  EXPECT_EQ(in, std::set<int>(want.begin(), want.end()));
  // A disc of 250 m over 100 m squares: about (2 x 250 + 100)² / 100² x π / 4 of them.
  EXPECT_GT(in.size(), 20u);
  EXPECT_LT(in.size(), 40u);
  for (int r : in) {
    const double cx = g.x0(r % g.cols) + 50, cy = g.y1(r / g.cols) - 50;
    EXPECT_LE(std::hypot(cx - 1000, cy - 1500), 250 + 71) << r;
  }
  // 2 km east: everything near the old spot is dropped, the new spot read.
  pager.update(3000, 1500);
  for (const auto& [r, c] : pager.resident()) {
    const double cx = g.x0(r % g.cols) + 50, cy = g.y1(r / g.cols) - 50;
    EXPECT_LE(std::hypot(cx - 3000, cy - 1500), 1.25 * 250 + 71) << r;
  }
  EXPECT_GT(pager.stats().drops, 20u);
  std::size_t bytes = 0;
  for (const auto& [r, c] : pager.resident())
    bytes += std::size_t(r) * sizeof(scatter::PlacedPlant);
  EXPECT_EQ(pager.stats().bytes, bytes);
  // A small step keeps what is still within 1.25 x the reach: no re-reading at the edge.
  const auto loads = pager.stats().loads;
  pager.update(3030, 1500);
  pager.update(3000, 1500);
  EXPECT_LE(pager.stats().loads, loads + 12);
}

TEST(RegionPager, theBackgroundReaderEndsWithTheSameRegionsAndPassesErrorsOn) {
  const auto g = grid();
  RegionPager sync(g, 300, cover, false), background(g, 300, cover, true);
  for (double x : {500.0, 1800.0, 2600.0}) {
    sync.update(x, 1200);
    background.update(x, 1200);
    background.wait();
    ASSERT_EQ(sync.resident().size(), background.resident().size()) << x;
    for (const auto& [r, c] : sync.resident()) {
      ASSERT_TRUE(background.resident().count(r)) << r;
      EXPECT_EQ(background.resident().at(r)->plants.size(), c->plants.size());
    }
    EXPECT_EQ(background.stats().pending, 0);
  }
  RegionPager broken(
      g, 300, [](int) -> RegionCover { throw InputError("plants.bin: truncated"); }, true);
  broken.update(1000, 1000);
  EXPECT_THROW(broken.wait(), InputError);
}

// The renderer paging regions from disk (openBundle) draws exactly what it
// draws with the whole bundle in memory (loadBundle), and keeps only the
// regions within reach.
TEST(RegionPager, aPagedRenderEqualsTheWholeBundlesRender) {
  const bundle::SceneBundle whole = bundle::loadBundle(test::sampleBundle());
  const bundle::SceneBundle paged = bundle::openBundle(test::sampleBundle());
  EXPECT_TRUE(paged.plants.empty());
  EXPECT_TRUE(paged.grass.perRegion.empty());
  ASSERT_TRUE(paged.cover);
  bundle::CameraRequest q;
  q.lat = 32.8070, q.lon = 34.9832, q.aglM = 1.7, q.headingDeg = 60, q.pitchDeg = -4, q.fovDeg = 75;
  const auto pose = bundle::resolveCamera(whole, q);
  const auto a = renderOffscreen(whole, pose, 160, 90);
  const auto b = renderOffscreen(paged, pose, 160, 90);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.stats.billboards, b.stats.billboards);
  EXPECT_EQ(a.stats.instancesPerLod, b.stats.instancesPerLod);
  EXPECT_GT(b.stats.residentRegions, 0);
  EXPECT_LT(b.stats.residentRegions, paged.cover->regions().count());
  EXPECT_GT(b.stats.residentBytes, 0u);
}

TEST(RegionPager, renderStatsReportTheResidentCover) {
  const auto r = test::runMacchia({"render", test::sampleBundle().string(), "--size", "64x36",
                                   "--agl", "2", "--pitch", "-5", "--stats", "-o",
                                   (test::freshDir("pager_stats") / "s.png").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["resident_regions"].get<int>(), 0);
  EXPECT_GT(j["resident_bytes"].get<std::size_t>(), 0u);
  EXPECT_GT(j["grass_gpu_bytes"].get<std::size_t>(), 0u);
}

// Terrain tiles: the coarsest LOD of every tile stays on the GPU, the finer
// ones only while they are drawn.
TEST(RegionPager, terrainLodsOnTheGpuFollowTheView) {
  const bundle::SceneBundle b = bundle::openBundle(test::sampleBundle());
  std::size_t all = 0, coarsest = 0;
  for (const auto& t : b.tiles) {
    for (const auto& l : t.lods)
      all += (l.vertices.size() + l.indices.size()) * 4;
    coarsest += (t.lods.back().vertices.size() + t.lods.back().indices.size()) * 4;
  }
  OffscreenContext ctx;
  Renderer renderer(b);
  RenderTarget target(64, 36, 1);
  target.bind();
  bundle::CameraRequest q;
  q.lat = 32.8070, q.lon = 34.9832, q.aglM = 2, q.headingDeg = 60, q.pitchDeg = -4, q.fovDeg = 75;
  const FrameStats near = renderer.draw(bundle::resolveCamera(b, q), 64, 36);
  EXPECT_GT(near.terrainGpuBytes, coarsest);
  EXPECT_LT(near.terrainGpuBytes, all);
  // High above, looking at the sea: the near tiles' fine LODs go after a while.
  q.aglM = 3000, q.headingDeg = 270, q.pitchDeg = -10;
  const auto far = bundle::resolveCamera(b, q);
  FrameStats later;
  for (int i = 0; i < 130; ++i)
    later = renderer.draw(far, 64, 36);
  EXPECT_LT(later.terrainGpuBytes, near.terrainGpuBytes);
  EXPECT_GE(later.terrainGpuBytes, coarsest);
}
