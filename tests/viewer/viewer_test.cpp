// The viewer without its window: scripted input, a synthetic clock, EGL.
#include "app/editor/scene_editor.hpp"
#include "app/viewer/camera_controller.hpp"
#include "app/viewer/viewer_app.hpp"
#include "bundle/camera_clearance.hpp"
#include "geo/error.hpp"
#include "io/image_file.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

using namespace macchia;
using namespace macchia::app;
using namespace macchia::bundle;
using namespace macchia::render;
namespace fs = std::filesystem;

namespace {
class Script : public InputSource {
public:
  InputState next;
  InputState poll() override {
    InputState s = next;
    next.toggleWalk = next.screenshot = false; // edges fire once
    return s;
  }
};
class FakeClock : public Clock {
public:
  double t = 0, step = 1.0 / 30.0;
  double seconds() override { return t += step; }
};

const SceneBundle& sample() {
  static const SceneBundle b = loadBundle(test::sampleBundle());
  return b;
}

// A copy of the light sample (test_support.hpp), so edits and saves stay in
// the scratch area and each rebuild takes seconds.
fs::path sampleCopy(const std::string& name) {
  return test::writeSampleScene(test::freshDir(name) / "haifa", true);
}
} // namespace

TEST(Walk, scriptedWalkOf100MetresKeepsEyeHeightAndStaysOutOfTheSea) {
  CameraRequest r;
  r.lat = 32.8070, r.lon = 34.9832, r.aglM = 1.7, r.headingDeg = 60;
  CameraController c(sample(), resolveCamera(sample(), r));
  c.setWalking(true);
  InputState in;
  in.forward = true;
  in.fast = true; // 7 m/s
  const glm::dvec3 start = c.pose().position;
  double walked = 0, lifted = 0;
  for (int i = 0; i < 2000 && walked < 100; ++i) {
    const glm::dvec3 before = c.pose().position;
    c.update(in, 1.0 / 30.0);
    walked += glm::length(glm::dvec2(c.pose().position - before));
    const auto& p = c.pose().position;
    // Eye height, or over the thicket on the way (at most 3.5 m more); never in a plant.
    ASSERT_GE(p.z - c.groundAt(p.x, p.y), 1.7 - 1e-9);
    ASSERT_LE(p.z - c.groundAt(p.x, p.y), 1.7 + bundle::kWalkOverBushesM + 1e-6);
    lifted = std::max(lifted, p.z - c.groundAt(p.x, p.y) - 1.7);
    ASSERT_TRUE(bundle::clearOfPlants(sample(), p, 0.3, bundle::kWalkOverBushesM).note.empty())
        << i;
    ASSERT_FALSE(c.inSea(p.x, p.y));
  }
  EXPECT_GE(walked, 100.0);
  EXPECT_GT(lifted, 0.1); // the walk starts in a mastic: over it
  // Straight ahead, give or take the steps round tall bushes (5.2 m of 100 with
  // the sample's plants since issue 38's per-region targets; 2.x before).
  EXPECT_NEAR(glm::length(glm::dvec2(c.pose().position - start)), walked, 6.0);
}

// The same walk through the viewer itself: scripted keys (Tab, then W with
// Shift) and a synthetic 30 fps clock drive ViewerApp, which draws every frame.
TEST(Walk, theViewerDrivenByScriptedKeysWalks100MetresAtEyeHeight) {
  OffscreenContext ctx;
  RenderTarget target(32, 18, 1);
  target.bind();
  Script in;
  FakeClock clock;
  clock.step = 1.0 / 10.0; // 10 frames a second: every frame on llvmpipe costs
  const fs::path dir = test::sampleBundle();
  ViewerApp app(dir.string(), in, clock);
  CameraRequest r;
  r.lat = 32.8070, r.lon = 34.9832, r.aglM = 1.7, r.headingDeg = 60;
  app.camera().setPose(resolveCamera(app.bundle(), r));
  in.next.toggleWalk = true; // Tab: walk mode
  ASSERT_TRUE(app.frame(32, 18));
  ASSERT_TRUE(app.camera().walking());
  in.next.forward = in.next.fast = true;
  const glm::dvec3 start = app.camera().pose().position;
  double walked = 0;
  int frames = 0;
  for (; frames < 1000 && walked < 100; ++frames) {
    const glm::dvec3 before = app.camera().pose().position;
    ASSERT_TRUE(app.frame(32, 18));
    EXPECT_GT(app.stats().tilesDrawn, 0);
    const auto& p = app.camera().pose().position;
    walked += glm::length(glm::dvec2(p - before));
    ASSERT_GE(p.z - app.camera().groundAt(p.x, p.y), 1.7 - 1e-9) << "frame " << frames;
    ASSERT_LE(p.z - app.camera().groundAt(p.x, p.y), 1.7 + bundle::kWalkOverBushesM + 1e-6)
        << "frame " << frames;
    ASSERT_FALSE(app.camera().inSea(p.x, p.y));
  }
  EXPECT_GE(walked, 100.0);
  // 7 m/s at 10 frames a second: about 143 frames for 100 m.
  EXPECT_NEAR(frames, 100.0 / 7.0 * 10.0, 6.0);
  EXPECT_NEAR(glm::length(glm::dvec2(app.camera().pose().position - start)), walked, 6.0);
  in.next.quit = true;
  EXPECT_FALSE(app.frame(32, 18));
}

TEST(Walk, aWalkTowardsTheSeaStopsAtTheShore) {
  CameraRequest r;
  // The coastal plain, facing the sea: 200 m of it clear of buildings (walls
  // stop a walker, as the sea does; the town covers most of this coast).
  r.lat = 32.80, r.lon = 34.958, r.aglM = 1.7, r.headingDeg = 270;
  CameraController c(sample(), resolveCamera(sample(), r));
  ASSERT_FALSE(c.inSea(c.pose().position.x, c.pose().position.y));
  c.setWalking(true);
  InputState in;
  in.forward = true;
  in.fast = true;
  for (int i = 0; i < 3000; ++i) {
    c.update(in, 1.0 / 30.0);
    ASSERT_FALSE(c.inSea(c.pose().position.x, c.pose().position.y));
  }
  // It reached the shore and went no further: within a few metres of the water.
  const auto& p = c.pose().position;
  EXPECT_LT(geo::sampleBilinear(sample().shoreDistanceM, p.x, p.y), 10.0);
  // Flying goes out over the sea.
  c.setWalking(false);
  for (int i = 0; i < 300; ++i)
    c.update(in, 1.0 / 30.0);
  EXPECT_TRUE(c.inSea(c.pose().position.x, c.pose().position.y));
}

TEST(Editor, aTextureWeightChangeRerunsTexturingOnlyAndTheNewSplatShowsInTheNextFrame) {
  const fs::path scene = sampleCopy("viewer_edit");
  // A cache of its own: what reruns must not depend on what other tests cached
  // (restored after, for the suite's other tests in this process).
  struct CacheDir {
    std::string old = std::getenv("MACCHIA_CACHE_DIR") ? std::getenv("MACCHIA_CACHE_DIR") : "";
    explicit CacheDir(const fs::path& p) { ::setenv("MACCHIA_CACHE_DIR", p.c_str(), 1); }
    ~CacheDir() { ::setenv("MACCHIA_CACHE_DIR", old.c_str(), 1); }
  } cacheDir(scene.parent_path() / "cache");
  OffscreenContext ctx;
  RenderTarget target(96, 54, 4);
  target.bind();
  Script in;
  FakeClock clock;
  ViewerApp app(scene.string(), in, clock);
  ASSERT_TRUE(app.editor());
  ASSERT_TRUE(app.frame(96, 54));
  const std::vector<std::uint8_t> before = app.bundle().splatMaps.at(0).pixels;
  // The limestone texture's slope threshold (textures[2].weights[0].min): 20° -> 8°.
  const auto params = app.editor()->params();
  const auto it = std::find_if(params.begin(), params.end(),
                               [](const auto& p) { return p.label == "limestone: slope min"; });
  ASSERT_NE(it, params.end());
  EXPECT_EQ(it->value, 20.0);
  app.editor()->set(it->path, 8.0);
  app.rebuild();
  const std::uint64_t gen = app.bundleGeneration();
  // The window keeps drawing while the build runs; the new bundle is swapped in when it is done.
  for (int i = 0; i < 2000 && app.bundleGeneration() == gen; ++i) {
    ASSERT_TRUE(app.frame(96, 54));
    if (app.rebuilding()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(app.bundleGeneration(), gen + 1) << app.lastError();
  std::map<std::string, bool> reused;
  for (const auto& s : app.lastStages())
    reused[s.name] = s.reused;
  EXPECT_FALSE(reused.at("texture"));
  for (const char* s : {"georeference", "classify", "coast", "scatter", "mesh"})
    EXPECT_TRUE(reused.at(s)) << s;
  EXPECT_NE(app.bundle().splatMaps.at(0).pixels, before);
  // And an invalid edit is refused with the scene key, leaving the scene as it was.
  EXPECT_THROW(app.editor()->set({"sea", "coast_height_m"}, -20.0), InputError);
  EXPECT_EQ(app.editor()->scene().sea.coastHeightM, 5.0);
}

// Curves are editable too: a ramp of the limestone's slope trapezoid.
TEST(Editor, aTextureCurveRampIsEditableAndValidated) {
  const fs::path scene = sampleCopy("viewer_ramp");
  editor::SceneEditor ed(scene);
  const auto params = ed.params();
  const auto it = std::find_if(params.begin(), params.end(), [](const auto& p) {
    return p.label == "limestone: slope ramp low";
  });
  ASSERT_NE(it, params.end());
  EXPECT_DOUBLE_EQ(it->value, 0.2);
  EXPECT_EQ(it->lo, 0.0);
  EXPECT_EQ(it->hi, 1.0);
  ed.set(it->path, 0.45);
  const auto& tex = ed.scene().texturing.textures;
  const auto lime =
      std::find_if(tex.begin(), tex.end(), [](const auto& t) { return t.name == "limestone"; });
  ASSERT_NE(lime, tex.end());
  EXPECT_DOUBLE_EQ(lime->weights.factors.at(0).curve.rampLow, 0.45);
  // Ramps that overlap (low + high > 1) are refused with the key, and nothing changes.
  const auto high = std::find_if(params.begin(), params.end(), [](const auto& p) {
    return p.label == "limestone: slope ramp high";
  });
  ASSERT_NE(high, params.end());
  EXPECT_THROW(ed.set(high->path, 0.9), InputError);
  EXPECT_DOUBLE_EQ(lime->weights.factors.at(0).curve.rampHigh, 0.0);
}

TEST(Editor, aSavedEditedSceneBuildsToTheEditedResultByteForByte) {
  const fs::path scene = sampleCopy("viewer_save");
  editor::SceneEditor ed(scene);
  const auto params = ed.params();
  const auto it = std::find_if(params.begin(), params.end(), [](const auto& p) {
    return p.label == "Pistacia lentiscus: density (/ha)";
  });
  ASSERT_NE(it, params.end());
  ed.set(it->path, 60.0);
  ed.set({"sea", "coast_height_m"}, 7.0);
  const fs::path dir = scene.parent_path();
  ed.rebuild(dir / "live", cache::StageCache(dir / "cache"));
  ed.wait();
  const auto done = ed.poll();
  ASSERT_TRUE(done);
  ASSERT_TRUE(done->error.empty()) << done->error;
  ed.save(dir / "edited.toml");
  // Only the overrides of the preset: the edited species list (a list replaces
  // the preset's whole) and the sea's key; not the preset's classes or textures.
  const std::string saved = test::readFile(dir / "edited.toml");
  EXPECT_NE(saved.find("[[species]]"), std::string::npos);
  EXPECT_NE(saved.find("coast_height_m = 7"), std::string::npos) << saved;
  EXPECT_EQ(saved.find("[[textures]]"), std::string::npos);
  EXPECT_EQ(saved.find("[[classes]]"), std::string::npos);
  EXPECT_EQ(saved.find("sea_level_m"), std::string::npos);
  const auto r = test::runMacchia({"build", (dir / "edited.toml").string(), "-o",
                                   (dir / "saved").string(), "-q", "--no-cache"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f :
       {"plants.csv", "grass.bin", "splat_0.png", "colormap.tif", "terrain.glb", "coast.geojson"})
    EXPECT_EQ(test::readFile(dir / "live" / f), test::readFile(dir / "saved" / f)) << f;
  const auto j = nlohmann::json::parse(test::readFile(dir / "saved" / "report.json"));
  EXPECT_EQ(j["coast"]["coast_height_m"], 7.0);
}

namespace {
// The viewer's screenshot against what its printed `macchia render` command
// line (run minus the program name) makes; returns the command.
std::string expectScreenshotIsItsRenderCommand(ViewerApp& app, const fs::path& dir) {
  const std::string png = (dir / "view.png").string();
  app.screenshot(png, 160, 90);
  const std::string cmd = app.renderCommand((dir / "render.png").string(), 160, 90);
  EXPECT_EQ(cmd.rfind("macchia render ", 0), 0u);
  std::vector<std::string> args;
  std::istringstream words(cmd.substr(std::string("macchia ").size()));
  for (std::string w; words >> w;)
    args.push_back(w);
  const auto r = test::runMacchia(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(io::readImage8(png).pixels, io::readImage8((dir / "render.png").string()).pixels);
  return cmd;
}

// The viewer on the sample at 160 x 90, offscreen, with scripted input and a fake clock.
struct SampleViewer {
  OffscreenContext ctx;
  RenderTarget target{160, 90, 4};
  Script in;
  FakeClock clock;
  std::unique_ptr<ViewerApp> app;
  SampleViewer() {
    target.bind();
    app = std::make_unique<ViewerApp>(sample().dir.string(), in, clock);
  }
};
} // namespace

TEST(Viewer, screenshotWritesWhatMacchiaRenderMakesForThatPose) {
  const fs::path dir = test::freshDir("viewer_shot");
  SampleViewer v;
  ViewerApp& app = *v.app;
  v.in.next.forward = true;
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(app.frame(160, 90));
  expectScreenshotIsItsRenderCommand(app, dir);
}

TEST(Viewer, aSunHourChosenInThePanelIsTheRenderCommandsTime) {
  const fs::path dir = test::freshDir("viewer_time");
  SampleViewer v;
  ViewerApp& app = *v.app;
  ASSERT_TRUE(app.frame(160, 90));
  const double noonEl = app.lighting().sunElevationDeg;
  app.setMoment(geo::parseIsoTime("2020-06-05T18:40:00+03:00", "t"));
  EXPECT_LT(app.lighting().sunElevationDeg, noonEl - 30); // the evening sun, low in the west
  EXPECT_GT(app.lighting().sunAzimuthDeg, 270);
  ASSERT_TRUE(app.frame(160, 90));
  const std::string cmd = expectScreenshotIsItsRenderCommand(app, dir);
  EXPECT_NE(cmd.find(" --time 2020-06-05T15:40:00Z"), std::string::npos) << cmd;
}
