// `macchia compare` and `macchia walk`: EXIF cameras, skyline refinement,
// camera paths. The "photo" is a render from a known pose with EXIF written
// into the JPEG (no real geotagged photo of the sample exists). Label "gl".
#include "app/photo_compare.hpp"
#include "app/walk_video.hpp"
#include "geo/error.hpp"
#include "io/exif.hpp"
#include "render/renderer.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
const fs::path& sampleDir() {
  return test::sampleBundle();
}
const bundle::SceneBundle& sample() {
  static const bundle::SceneBundle b = bundle::loadBundle(sampleDir());
  return b;
}

// A pose with a strong skyline: the coastal plain south-west of the Carmel,
// looking north-east at the ridge.
constexpr double kLat = 32.785, kLon = 34.955, kHeading = 60, kPitch = 2, kFocal35 = 28;
constexpr int kW = 640, kH = 360;

bundle::CameraPose truePose() {
  bundle::CameraRequest r;
  r.lat = kLat, r.lon = kLon, r.aglM = 2.0;
  r.headingDeg = kHeading, r.pitchDeg = kPitch;
  r.fovDeg = bundle::horizontalFovFrom35mm(kFocal35, double(kW) / kH);
  return bundle::resolveCamera(sample(), r);
}

// The "photo": the true view, with EXIF that says heading + headingError.
fs::path makePhoto(const std::string& name, double headingError, bool gps = true,
                   double lat = kLat) {
  const bundle::CameraPose pose = truePose();
  const auto img = render::renderOffscreen(sample(), pose, kW, kH);
  io::PhotoExif e;
  if (gps) {
    e.lat = lat, e.lon = kLon;
    e.altM = pose.position.z;
  }
  e.headingDeg = kHeading + headingError;
  e.focal35mm = kFocal35;
  e.focalMm = 4.3;
  const fs::path p = test::freshDir("compare_photos") / name;
  io::writeJpegWithExif(p.string(), kW, kH, img.rgb.data(), e);
  return p;
}
} // namespace

TEST(Exif, knownTagsGiveTheExpectedCamera) {
  const fs::path p = test::freshDir("exif") / "tags.jpg";
  std::vector<unsigned char> grey(300 * 200 * 3, 128);
  io::PhotoExif e;
  e.lat = 32.80123, e.lon = 34.98765, e.altM = 412.5;
  e.headingDeg = 301.25;
  e.headingMagnetic = true;
  e.focal35mm = 28;
  e.focalMm = 6.1;
  io::writeJpegWithExif(p.string(), 300, 200, grey.data(), e);

  const io::PhotoExif back = io::readExif(p.string());
  EXPECT_EQ(back.width, 300);
  EXPECT_EQ(back.height, 200);
  ASSERT_TRUE(back.lat && back.lon && back.altM && back.headingDeg && back.focal35mm);
  EXPECT_NEAR(*back.lat, 32.80123, 1e-6); // degrees/minutes/seconds rationals
  EXPECT_NEAR(*back.lon, 34.98765, 1e-6);
  EXPECT_NEAR(*back.altM, 412.5, 0.01);
  EXPECT_NEAR(*back.headingDeg, 301.25, 0.01);
  EXPECT_TRUE(back.headingMagnetic);
  EXPECT_EQ(*back.focal35mm, 28);

  bundle::CompareOptions o;
  o.declinationDeg = 4.5; // east: true = magnetic + 4.5
  std::vector<std::string> notes;
  const bundle::CameraRequest r = bundle::cameraFromExif(sample(), back, o, p.string(), notes);
  EXPECT_NEAR(*r.lat, 32.80123, 1e-6);
  EXPECT_NEAR(*r.altM, 412.5, 0.01);
  EXPECT_NEAR(r.headingDeg, 305.75, 0.01);
  EXPECT_EQ(r.pitchDeg, 0);
  // 28 mm on a 3:2 frame: the 36 mm side, 2 atan(18 / 28) = 65.47 degrees.
  EXPECT_NEAR(r.fovDeg, 2 * std::atan(18.0 / 28.0) * 180 / M_PI, 1e-6);
  EXPECT_NEAR(r.fovDeg, 65.47, 0.01);
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes[0].find("magnetic"), std::string::npos);

  // Overrides win; focal length + sensor width when there is no 35 mm value.
  io::PhotoExif noLens = back;
  noLens.focal35mm.reset();
  o.sensorWidthMm = 6.17;
  o.headingDeg = 10;
  o.aglM = 30;
  notes.clear();
  const bundle::CameraRequest s = bundle::cameraFromExif(sample(), noLens, o, p.string(), notes);
  EXPECT_NEAR(s.fovDeg, 2 * std::atan(6.17 / (2 * 6.1)) * 180 / M_PI, 1e-4); // float rational
  EXPECT_EQ(s.headingDeg, 10);
  EXPECT_FALSE(s.altM);
  EXPECT_EQ(*s.aglM, 30);
  o.sensorWidthMm.reset();
  EXPECT_THROW(bundle::cameraFromExif(sample(), noLens, o, p.string(), notes), InputError);
}

TEST(Compare, skylineRefinementRecoversAPerturbedHeadingAndPitch) {
  // EXIF heading 3 degrees off; EXIF has no pitch (compare starts at 0, the truth is 2).
  const fs::path photo = makePhoto("perturbed.jpg", 3.0);
  const fs::path out = test::freshDir("compare_out") / "c";
  const auto r =
      test::runMacchia({"compare", sampleDir().string(), photo.string(), "-o", out.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(out / "compare.json"));
  EXPECT_NEAR(j["camera_exif"]["heading_deg"].get<double>(), kHeading + 3, 1e-3);
  // Sub-pixel shifts on the exact (depth-buffer) skyline: within a tenth of a pixel column.
  EXPECT_NEAR(j["camera_refined"]["heading_deg"].get<double>(), kHeading, 0.2) << j.dump(2);
  EXPECT_NEAR(j["camera_refined"]["pitch_deg"].get<double>(), kPitch, 0.3) << j.dump(2);
  const double before = j["skyline_error_px"]["before"], after = j["skyline_error_px"]["after"];
  EXPECT_GT(before, 5.0); // 3 degrees of heading on a ridge is visible
  EXPECT_LT(after, 0.5 * before);
  EXPECT_LT(after, 3.0);
  EXPECT_EQ(j["size"][0], kW);
  EXPECT_EQ(j["size"][1], kH);
  for (const char* f : {"render.png", "side_by_side.png", "blend.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST(Compare, aPhotoOutsideTheSceneOrWithoutGpsIsAClearError) {
  const fs::path out = test::freshDir("compare_err") / "c";
  const fs::path far = makePhoto("far.jpg", 0, true, 33.5);
  auto r = test::runMacchia({"compare", sampleDir().string(), far.string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("outside the scene"), std::string::npos) << r.err;
  const fs::path noGps = makePhoto("nogps.jpg", 0, false);
  r = test::runMacchia({"compare", sampleDir().string(), noGps.string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no GPS"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--lat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)); // nothing half-written
  // With the position given, the same photo compares.
  r = test::runMacchia({"compare", sampleDir().string(), noGps.string(), "-o", out.string(),
                        "--lat", std::to_string(kLat), "--lon", std::to_string(kLon), "--agl", "2",
                        "--no-refine"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

namespace {
fs::path writePath(const std::string& name, const std::string& walk, bool middleHeight = true) {
  const fs::path p = test::freshDir("walk_paths") / name;
  test::writeFile(p, walk + "\n[[waypoints]]\nlat = 32.790\nlon = 34.990\n" +
                         "\n[[waypoints]]\nlat = 32.796\nlon = 34.985\n" +
                         (middleHeight ? "height_m = 12\n" : "") +
                         "\n[[waypoints]]\nlat = 32.800\nlon = 34.986\n");
  return p;
}
// The ground the walk stands on: the drawn surface (what the camera sees).
double groundAt(const glm::dvec3& p) {
  return sample().surface().groundM(p.x, p.y);
}
} // namespace

TEST(Walk, theCameraStaysAboveTheRequestedHeightAlongASmoothPath) {
  for (const bool fly : {false, true}) {
    const fs::path file = writePath(fly ? "fly.toml" : "walk.toml",
                                    fly ? "[walk]\nmode = \"fly\"\nheight_m = 50\nfps = 4\n"
                                        : "[walk]\nheight_m = 3\nspeed_mps = 20\nfps = 2\n");
    const bundle::WalkPath path = bundle::readWalkPath(file.string(), sample());
    const auto poses = bundle::walkPoses(path, sample());
    ASSERT_GT(poses.size(), 20u);
    for (std::size_t f = 0; f < poses.size(); ++f) {
      const double above = poses[f].position.z - groundAt(poses[f].position);
      // Between waypoints 1 and 2 the requested height ramps to 12 m (walk) / from 12 m (fly).
      EXPECT_GE(above, std::min(path.heightM, 12.0) - 1e-6) << "frame " << f;
    }
    // Starts and ends at the first and last waypoint, at a near-constant speed.
    EXPECT_NEAR(poses.front().position.x, path.waypoints.front().x, 1e-6);
    EXPECT_NEAR(poses.back().position.y, path.waypoints.back().y, 1e-6);
    const double step = path.speedMps / path.fps;
    for (std::size_t f = 1; f < poses.size(); ++f) {
      const double d = glm::length(glm::dvec2(poses[f].position - poses[f - 1].position));
      EXPECT_NEAR(d, step, 0.05 * step) << "frame " << f;
      EXPECT_LT(std::abs(std::remainder(poses[f].headingDeg - poses[f - 1].headingDeg, 360.0)),
                15.0);
    }
  }
  // One height all along: every frame is at least that high above the ground
  // under it, walking (3 m) and flying (50 m over the smoothed ground).
  for (const bool fly : {false, true}) {
    const fs::path file = writePath(fly ? "fly_flat.toml" : "walk_flat.toml",
                                    fly ? "[walk]\nmode = \"fly\"\nheight_m = 50\nfps = 4\n"
                                        : "[walk]\nheight_m = 3\nspeed_mps = 20\nfps = 2\n",
                                    false);
    const bundle::WalkPath path = bundle::readWalkPath(file.string(), sample());
    const auto poses = bundle::walkPoses(path, sample());
    ASSERT_GT(poses.size(), 20u);
    double lowest = 1e9;
    for (std::size_t f = 0; f < poses.size(); ++f) {
      const double above = poses[f].position.z - groundAt(poses[f].position);
      lowest = std::min(lowest, above);
      EXPECT_GE(above, path.heightM - 1e-6) << (fly ? "fly" : "walk") << " frame " << f;
    }
    // Walking follows the ground exactly; flying may only be higher.
    if (!fly) {
      EXPECT_NEAR(lowest, path.heightM, 1e-3);
    }
  }
}

TEST(Walk, framesAreIdenticalAcrossRunsAndWalkJsonListsThePoses) {
  const fs::path file =
      writePath("short.toml", "[walk]\nspeed_mps = 120\nfps = 1\nsize = \"160x90\"\n");
  const fs::path a = test::freshDir("walk_a") / "w", b = test::freshDir("walk_b") / "w";
  std::string progress, summary;
  for (const auto& out : {a, b}) {
    const auto r =
        test::runMacchia({"walk", sampleDir().string(), file.string(), "-o", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    progress = r.err;
    summary = r.out;
  }
  const auto j = nlohmann::json::parse(test::readFile(a / "walk.json"));
  const std::size_t frames = j["frames"];
  ASSERT_GE(frames, 5u);
  // Progress goes to stderr and ends with the last frame.
  const std::string last =
      "walk: frame " + std::to_string(frames) + " of " + std::to_string(frames) + "\n";
  EXPECT_TRUE(progress.ends_with(last)) << progress;
  for (std::size_t f = 1; f <= frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", f);
    const std::string fa = test::readFile(a / "frames" / name),
                      fb = test::readFile(b / "frames" / name);
    ASSERT_FALSE(fa.empty()) << name;
    EXPECT_EQ(fa, fb) << name;
  }
  EXPECT_FALSE(fs::exists(a / "frames" / "frame_00000.png"));
  for (const auto& p : j["poses"])
    EXPECT_GE(p["above_ground_m"].get<double>(), 1.7 - 1e-6);

  // The video: with ffmpeg (scripts/install-deps installs it) an H.264 MP4 of
  // every frame, byte-identical across runs; without it, a note and no file.
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    ASSERT_TRUE(fs::exists(a / "walk.mp4")) << summary;
    EXPECT_EQ(test::readFile(a / "walk.mp4"), test::readFile(b / "walk.mp4"));
    const fs::path probe = test::freshDir("walk_probe") / "probe.txt";
    const std::string cmd = "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                            "stream=codec_name,width,height,nb_read_frames -of "
                            "default=noprint_wrappers=1 '" +
                            (a / "walk.mp4").string() + "' > '" + probe.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string info = test::readFile(probe);
    EXPECT_NE(info.find("codec_name=h264"), std::string::npos) << info;
    EXPECT_NE(info.find("width=160"), std::string::npos) << info;
    EXPECT_NE(info.find("height=90"), std::string::npos) << info;
    EXPECT_NE(info.find("nb_read_frames=" + std::to_string(frames)), std::string::npos) << info;
  } else {
    EXPECT_FALSE(fs::exists(a / "walk.mp4"));
    EXPECT_NE(summary.find("ffmpeg is not installed"), std::string::npos) << summary;
  }
}

TEST(Walk, badPathFilesNameTheFileAndKey) {
  const fs::path out = test::freshDir("walk_err") / "w";
  const fs::path one = test::freshDir("walk_err_in") / "one.toml";
  test::writeFile(one, "[[waypoints]]\nlat = 32.79\nlon = 34.99\n");
  auto r = test::runMacchia({"walk", sampleDir().string(), one.string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("at least two"), std::string::npos) << r.err;
  const fs::path outside = test::freshDir("walk_err_in2") / "outside.toml";
  test::writeFile(
      outside, "[[waypoints]]\nlat = 32.79\nlon = 34.99\n[[waypoints]]\nlat = 33.5\nlon = 34.99\n");
  r = test::runMacchia({"walk", sampleDir().string(), outside.string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("outside the scene"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside.toml"), std::string::npos) << r.err;
  const fs::path typo = test::freshDir("walk_err_in3") / "typo.toml";
  test::writeFile(
      typo, "[walk]\nsped_mps = 3\n[[waypoints]]\nx = 0\ny = 0\n[[waypoints]]\nx = 100\ny = 0\n");
  r = test::runMacchia({"walk", sampleDir().string(), typo.string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("sped_mps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Walk, aGpxTrackIsAPath) {
  const fs::path gpx = test::freshDir("walk_gpx") / "track.gpx";
  test::writeFile(gpx, R"(<?xml version="1.0"?>
<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1">
<trk><name>ridge</name><trkseg>
<trkpt lat="32.790" lon="34.990"/><trkpt lat="32.793" lon="34.988"/><trkpt lat="32.796" lon="34.985"/>
</trkseg></trk></gpx>
)");
  const bundle::WalkPath path = bundle::readWalkPath(gpx.string(), sample());
  ASSERT_EQ(path.waypoints.size(), 3u);
  const geo::LocalXY xy = sample().frame.toLocal(32.793, 34.988);
  EXPECT_NEAR(path.waypoints[1].x, xy.x, 0.01);
  EXPECT_NEAR(path.waypoints[1].y, xy.y, 0.01);
  EXPECT_FALSE(path.fly);
}

TEST(Walk, waypointTimesSetThePace) {
  const fs::path file = test::freshDir("walk_times") / "timed.toml";
  test::writeFile(file, "[walk]\nfps = 2\n"
                        "[[waypoints]]\nx = 0\ny = 0\ntime_s = 0\n"
                        "[[waypoints]]\nx = 100\ny = 0\ntime_s = 10\n"
                        "[[waypoints]]\nx = 100\ny = 300\ntime_s = 15\n");
  const bundle::WalkPath path = bundle::readWalkPath(file.string(), sample());
  const auto poses = bundle::walkPoses(path, sample());
  ASSERT_EQ(poses.size(), 31u);                 // 15 s at 2 fps, both ends included
  EXPECT_NEAR(poses[20].position.x, 100, 1e-6); // at 10 s, the second waypoint
  EXPECT_NEAR(poses[20].position.y, 0, 1e-6);
  // Slow first leg (~10 m/s), fast second (~60 m/s).
  EXPECT_LT(glm::length(glm::dvec2(poses[5].position - poses[4].position)), 8.0);
  EXPECT_GT(glm::length(glm::dvec2(poses[26].position - poses[25].position)), 20.0);

  test::writeFile(
      file, "[[waypoints]]\nx = 0\ny = 0\ntime_s = 5\n[[waypoints]]\nx = 100\ny = 0\ntime_s = 5\n");
  try {
    bundle::readWalkPath(file.string(), sample());
    ADD_FAILURE() << "equal times accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time_s"), std::string::npos) << e.what();
  }
}

// Found by fuzz_walk_path: a GPX point 1,600 km away made a path of millions of
// frames (a hang). Points must lie in the scene, and a path is at most 10^6 frames.
TEST(Walk, aGpxPointOutsideTheSceneOrAPathOfMillionsOfFramesIsRefused) {
  const fs::path dir = test::freshDir("walk_gpx_far");
  test::writeFile(dir / "far.gpx", R"(<?xml version="1.0"?>
<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1">
<trk><name>ridge</name><trkseg>
<trkpt lat="32.790" lon="34.990"/><trkpt lat="32.793" lon="17.988"/><trkpt lat="32.796" lon="34.985"/>
</trkseg></trk></gpx>
)");
  try {
    (void)bundle::readWalkPath((dir / "far.gpx").string(), sample());
    ADD_FAILURE() << "accepted a point outside the scene";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("track_points 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the scene"), std::string::npos) << e.what();
  }
  test::writeFile(dir / "slow.toml", "[walk]\nspeed_mps = 0.001\n\n[[waypoints]]\nlat = 32.79\n"
                                     "lon = 34.99\n\n[[waypoints]]\nlat = 32.796\nlon = 34.985\n");
  const bundle::WalkPath slow = bundle::readWalkPath((dir / "slow.toml").string(), sample());
  try {
    (void)bundle::walkPoses(slow, sample());
    ADD_FAILURE() << "made a path of ~" << 800 / 0.001 * slow.fps << " frames";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames"), std::string::npos) << e.what();
  }
}
