// Cover rendering: the selection rules headless, then frames (label "gl").
#include "render/cover_selection.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"
#include "support/image_compare.hpp"
#include "support/test_support.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

using namespace macchia;
using namespace macchia::render;
using namespace macchia::bundle;
namespace fs = std::filesystem;

TEST(CoverSelection, grassFadesMonotonicallyToNothingAtTheCullDistance) {
  CoverSettings s;
  EXPECT_EQ(grassFade(0, s), 1.0f);
  EXPECT_EQ(grassFade(s.grassDistanceM - s.grassFadeM - 1, s), 1.0f);
  EXPECT_EQ(grassFade(s.grassDistanceM, s), 0.0f);
  EXPECT_EQ(grassFade(s.grassDistanceM + 50, s), 0.0f);
  float prev = 1.0f;
  for (double d = 0; d <= s.grassDistanceM + 10; d += 0.5) {
    const float f = grassFade(d, s);
    EXPECT_LE(f, prev);
    prev = f;
  }
}

TEST(CoverSelection, regionCullingKeepsNearRegionsAheadAndDropsThoseBehindOrFar) {
  scatter::RegionGrid rg;
  rg.xMinM = -1000, rg.yMaxM = 1000, rg.regionM = 100, rg.cols = 20, rg.rows = 20;
  const glm::dvec3 cam(0, 0, 10);
  const glm::dmat4 view =
      glm::lookAt(cam, cam + glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)); // looking north
  glm::dmat4 proj(0.0);
  const double f = 1.0 / std::tan(0.5);
  proj[0][0] = f / 1.5, proj[1][1] = f, proj[2][3] = -1, proj[3][2] = 0.5;
  CoverSettings s;
  const auto kept = visibleGrassRegions(rg, cam, proj * view, 0, 50, s);
  ASSERT_FALSE(kept.empty());
  for (int r : kept) {
    const double y0 = rg.y1(r / rg.cols) - rg.regionM, y1 = rg.y1(r / rg.cols);
    const double x0 = rg.x0(r % rg.cols), x1 = x0 + rg.regionM;
    EXPECT_GT(y1, -1e-9) << "region " << r << " lies behind the camera";
    const double dx = std::max({x0 - cam.x, 0.0, cam.x - x1}),
                 dy = std::max({y0 - cam.y, 0.0, cam.y - y1});
    EXPECT_LE(std::hypot(dx, dy), s.grassDistanceM + 1e-9);
  }
  // The region under the camera and the one ahead are kept; the one behind is not.
  auto regionAt = [&](double x, double y) { return rg.indexOf(x, y); };
  EXPECT_NE(std::find(kept.begin(), kept.end(), regionAt(50, 50)), kept.end());
  EXPECT_EQ(std::find(kept.begin(), kept.end(), regionAt(50, -150)), kept.end());
}

TEST(CoverSelection, lodFallsWithDistanceAndBothLodsDrawInTheCrossFadeBand) {
  CoverSettings s;
  int prev = 0, bands = 0;
  const double h = 5.0;
  // The last a plant is drawn: 250 x its height, 3 km at most.
  const double far = std::min(s.maxDistanceM, s.billboardPerHeight * h);
  EXPECT_EQ(far, 1250.0);
  EXPECT_EQ(chooseLod(2000, 20.0, 4, s).lodA, 3);  // a 20 m tree at 2 km
  EXPECT_EQ(chooseLod(2000, 2.0, 4, s).lodA, -1);  // a 2 m shrub: gone past 500 m
  EXPECT_EQ(chooseLod(3100, 20.0, 4, s).lodA, -1); // nothing past 3 km
  for (double d = 0; d < far + 100; d += 1.0) {
    const LodChoice c = chooseLod(d, h, 4, s);
    if (d > far) {
      EXPECT_EQ(c.lodA, -1);
      continue;
    }
    EXPECT_GE(c.lodA, prev);
    prev = c.lodA;
    if (c.lodB >= 0) {
      ++bands;
      EXPECT_EQ(c.lodB, c.lodA + 1);
      EXPECT_NEAR(c.fadeA + c.fadeB, 1.0f, 1e-5);
      EXPECT_GT(c.fadeB, 0.0f);
    }
  }
  EXPECT_EQ(prev, 3);   // ends on the billboard
  EXPECT_GT(bands, 20); // three bands, each some metres wide
  // Inside one band the incoming LOD's share rises with distance.
  const double limit = s.lodDistance[0] * h, band = s.crossFade * limit;
  EXPECT_LT(chooseLod(limit - 0.8 * band, h, 4, s).fadeB,
            chooseLod(limit - 0.2 * band, h, 4, s).fadeB);
}

namespace {
const SceneBundle& sample() {
  static const SceneBundle b = loadBundle(test::sampleBundle());
  return b;
}
CameraPose pose(double lat, double lon, double agl, double heading, double pitch, double fov) {
  CameraRequest r;
  r.lat = lat, r.lon = lon, r.aglM = agl, r.headingDeg = heading, r.pitchDeg = pitch,
  r.fovDeg = fov;
  return resolveCamera(sample(), r);
}
} // namespace

TEST(CoverRender, billboardsFallToZeroBeyondTheCullDistance) {
  OffscreenContext ctx;
  Renderer renderer(sample());
  RenderTarget target(160, 90, 4);
  target.bind();
  ASSERT_TRUE(renderer.coverSettings());
  const CameraPose p = pose(32.8070, 34.9832, 1.7, 60, -4, 75);
  const FrameStats near = renderer.draw(p, 160, 90);
  EXPECT_GT(near.billboards, 1000u);
  EXPECT_GT(near.grassRegions, 0);
  renderer.coverSettings()->grassDistanceM = 1.0; // nothing left within reach
  renderer.coverSettings()->grassFadeM = 0.5;
  const FrameStats none = renderer.draw(p, 160, 90);
  EXPECT_LE(none.grassRegions, 1);
  // From 600 m up no region is within D.
  renderer.coverSettings()->grassDistanceM = 110;
  const FrameStats high = renderer.draw(pose(32.8070, 34.9832, 600, 60, -30, 75), 160, 90);
  EXPECT_EQ(high.billboards, 0u);
  EXPECT_GT(near.instancesPerLod.at(0), 0u);
  EXPECT_GT(near.instancesPerLod.at(3), 0u); // far plants as billboards
}

// In the renderer itself: with cross-fades, plants inside a band are drawn at
// both LODs, so the per-LOD draw counts exceed those of hard switches on the
// same view, and every LOD's count grows or stays.
TEST(CoverRender, plantsInTheCrossFadeBandsAreDrawnAtBothLods) {
  OffscreenContext ctx;
  Renderer renderer(sample());
  RenderTarget target(160, 90, 4);
  target.bind();
  ASSERT_TRUE(renderer.coverSettings());
  const CameraPose p = pose(32.8070, 34.9832, 1.7, 60, -4, 75);
  const FrameStats faded = renderer.draw(p, 160, 90);
  const float band = renderer.coverSettings()->crossFade;
  ASSERT_GT(band, 0.0f);
  renderer.coverSettings()->crossFade = 0.0f;
  const FrameStats hard = renderer.draw(p, 160, 90);
  renderer.coverSettings()->crossFade = band;
  ASSERT_EQ(faded.instancesPerLod.size(), hard.instancesPerLod.size());
  std::size_t both = 0, once = 0;
  for (std::size_t l = 0; l < faded.instancesPerLod.size(); ++l) {
    EXPECT_GE(faded.instancesPerLod[l], hard.instancesPerLod[l]) << "LOD " << l;
    both += faded.instancesPerLod[l];
    once += hard.instancesPerLod[l];
  }
  EXPECT_GT(once, 1000u);
  // The bands are narrow (crossFade of each switch distance) and most plants in
  // view are far billboards, so few plants are in one; but some always are here.
  EXPECT_GT(both, once + 50) << both << " vs " << once;
  EXPECT_LT(both, 2 * once);
}

TEST(CoverRender, goldenImagesInTheMaquisAndOverAGrove) {
  const struct {
    const char* name;
    CameraPose pose;
  } shots[] = {{"maquis_ground", pose(32.8070, 34.9832, 1.7, 60, -4, 75)},
               {"grove_above", pose(32.8090, 34.9935, 40, 45, -25, 70)}};
  for (const auto& s : shots) {
    const auto img = renderOffscreen(sample(), s.pose, 320, 180);
    const std::string why = test::compareToGolden(io::Image8{img.width, img.height, 3, img.rgb},
                                                  std::string("cover_") + s.name);
    EXPECT_TRUE(why.empty()) << why;
  }
}

// Wind: the plants sway with the clock and only with it; a frame at one
// moment renders the same every time, and still air stands still.
TEST(CoverRender, plantsSwayWithTheWindClockAndAFrameRepeatsAtOneMoment) {
  OffscreenContext ctx;
  Renderer renderer(sample());
  RenderTarget target(320, 180, 4);
  ASSERT_TRUE(renderer.coverSettings());
  const CameraPose p = pose(32.8070, 34.9832, 1.7, 60, -4, 75);
  auto frame = [&](double t, double strength) {
    renderer.coverSettings()->windTimeS = t;
    renderer.coverSettings()->windStrength = strength;
    target.bind();
    renderer.draw(p, 320, 180);
    return target.readRgb();
  };
  auto changed = [](const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); i += 3)
      n += std::abs(a[i] - b[i]) + std::abs(a[i + 1] - b[i + 1]) + std::abs(a[i + 2] - b[i + 2]) >
           30;
    return double(n) / double(a.size() / 3);
  };
  const auto still = frame(0, 1);
  const std::vector<float> depth = target.readDepth(); // where nothing was drawn: the sky
  EXPECT_EQ(frame(0, 1), still);
  const auto later = frame(1.7, 1);
  const std::vector<float> depthLater = target.readDepth();
  // A breeze moves a visible share of the thicket's pixels, not the sky.
  EXPECT_GT(changed(still, later), 0.02);
  EXPECT_LT(changed(still, later), 0.6);
  // Sky pixels away from any plant's edge in both frames (multisampled: an edge
  // pixel mixes both; a near bush sways more than 2 pixels into the sky).
  std::size_t sky = 0;
  for (std::size_t p = 0; p < depth.size(); ++p) {
    const int x = int(p % 320), y = int(p / 320);
    bool open = x > 1 && y > 1 && x < 318 && y < 178;
    for (int dy = -2; dy <= 2 && open; ++dy)
      for (int dx = -2; dx <= 2 && open; ++dx)
        open = depth[std::size_t((y + dy) * 320 + x + dx)] == kSkyDepth &&
               depthLater[std::size_t((y + dy) * 320 + x + dx)] == kSkyDepth;
    if (!open) continue;
    ++sky;
    for (std::size_t k = 0; k < 3; ++k)
      ASSERT_NEAR(int(later[3 * p + k]), int(still[3 * p + k]), 2) << "pixel " << p;
  }
  EXPECT_GT(sky, 320u * 10u); // the view shows some sky (the sway test needs it)
  // Without wind the clock changes nothing.
  EXPECT_EQ(frame(0, 0), frame(5, 0));
}
