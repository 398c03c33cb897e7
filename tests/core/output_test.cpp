// Outputs are never stale, never mixed, never a user's files lost (docs/report.md).
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "io/image_file.hpp"
#include "io/output_bundle.hpp"
#include "scatter/cover_files.hpp"
#include "support/test_support.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <set>
#include <sys/file.h>
#include <unistd.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
test::RunResult build(const fs::path& scene, const fs::path& out,
                      std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"build", scene.string(), "-o", out.string(), "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::runMacchia(args);
}
} // namespace

TEST(Output, aRebuildSwapsTheWholeBundleAndLeavesNoStaleFileOrStagingFolder) {
  const fs::path dir = test::freshDir("out_swap");
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  const fs::path out = dir / "b";
  ASSERT_EQ(build(scene, out).exitCode, 0);
  EXPECT_EQ(test::readFile(out / io::OutputBundle::kMarker), "macchia bundle\n");
  test::writeFile(out / "splat_9.png", "from an older build");
  // A run killed half-way left its staging folder (its lock is free); a live run's is locked.
  test::writeFile(dir / ".b.partial-999999" / "report.json", "{}");
  test::writeFile(dir / ".b.partial-999998" / ".lock", "");
  const int fd = ::open((dir / ".b.partial-999998" / ".lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(build(scene, out).exitCode, 0);
  ::close(fd);
  EXPECT_FALSE(fs::exists(out / "splat_9.png")); // the folder was replaced, not merged
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_FALSE(fs::exists(dir / ".b.partial-999999")); // dead: removed
  EXPECT_TRUE(fs::exists(dir / ".b.partial-999998"));  // alive: kept
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n == "scene" || n == "b" || n == ".b.partial-999998") << n;
  }
}

TEST(Output, aFolderOfOtherFilesIsNeverReplacedUnlessForced) {
  const fs::path dir = test::freshDir("out_user");
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  test::writeFile(dir / "mine" / "report.json", "{\"my\": \"own report\"}");
  test::writeFile(dir / "mine" / "notes.txt", "keep me");
  auto r = build(scene, dir / "mine");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("is a folder of other files, not a Macchia bundle"), std::string::npos)
      << r.err;
  EXPECT_EQ(test::readFile(dir / "mine" / "notes.txt"), "keep me");
  EXPECT_EQ(test::readFile(dir / "mine" / "report.json"), "{\"my\": \"own report\"}");
  r = build(scene, dir / "mine", {"--force"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "mine" / "notes.txt"));
  // Other Macchia outputs are not bundles either: a walk's folder is not replaced by a build.
  test::writeFile(dir / "walk" / io::OutputBundle::kMarker, "macchia walk\n");
  test::writeFile(dir / "walk" / "walk.json", "{}");
  EXPECT_EQ(build(scene, dir / "walk").exitCode, 2);
  EXPECT_TRUE(fs::exists(dir / "walk" / "walk.json"));
}

TEST(Output, anOutputFolderHoldingTheScenesInputsIsRefused) {
  const fs::path dir = test::freshDir("out_inputs");
  std::string s = test::sampleSceneText(true);
  fs::create_directories(dir / "work");
  fs::copy_file(test::sampleDir() / "landsat8_rgb.tif", dir / "work" / "image_local.tif");
  const std::string from = (test::sampleDir() / "landsat8_rgb.tif").string();
  s.replace(s.find(from), from.size(), (dir / "work" / "image_local.tif").string());
  test::writeFile(dir / "work" / "scene.toml", s);
  const auto r = build(dir / "work" / "scene.toml", dir / "work");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("holds the scene's input"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "work" / "image_local.tif"));
  EXPECT_EQ(build(dir / "work" / "scene.toml", dir, {"--force"}).exitCode, 2); // contains it
}

TEST(Output, aFolderThatCannotBeWrittenIsAnOutputErrorWithExitStatus3) {
  const fs::path dir = test::freshDir("out_fail");
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  const auto r = build(scene, "/proc/macchia-cannot-write/b");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("macchia: output: cannot create /proc/macchia-cannot-write"),
            std::string::npos)
      << r.err;
}

TEST(StageCache, aDamagedSizeFieldIsAMissNotAHugeAllocation) {
  const fs::path dir = test::freshDir("cache_size");
  const std::string cache = (dir / "cache").string();
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  ASSERT_EQ(build(scene, dir / "a", {"--cache-dir", cache}).exitCode, 0);
  for (const auto& e : fs::directory_iterator(cache)) {
    std::string bytes = test::readFile(e.path());
    const std::uint64_t huge = std::uint64_t(16) << 30; // 16 GiB
    std::memcpy(bytes.data() + 16, &huge, 8);
    test::writeFile(e.path(), bytes);
  }
  const auto r = build(scene, dir / "b", {"--cache-dir", cache});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(test::readFile(dir / "a" / "splat_0.png"), test::readFile(dir / "b" / "splat_0.png"));
  const std::string report = test::readFile(dir / "b" / "report.json");
  EXPECT_EQ(report.find("\"reused\": true"), std::string::npos) << "every stage recomputed";
}

TEST(Output, aWalkReplacesOnlyAWalksFolderUnlessForced) {
  const fs::path dir = test::freshDir("out_walk");
  test::writeFile(dir / "p.toml", "[walk]\nspeed_mps = 20\nfps = 1\nsize = \"32x18\"\n"
                                  "[[waypoints]]\nlat = 32.790\nlon = 34.990\n"
                                  "[[waypoints]]\nlat = 32.7905\nlon = 34.9902\n");
  test::writeFile(dir / "mine" / "notes.txt", "keep me");
  const std::vector<std::string> args{"walk", test::sampleBundle().string(),
                                      (dir / "p.toml").string(), "-o", (dir / "mine").string()};
  auto r = test::runMacchia(args);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("not a Macchia walk"), std::string::npos) << r.err;
  EXPECT_EQ(test::readFile(dir / "mine" / "notes.txt"), "keep me");
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  r = test::runMacchia(forced);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "mine" / "notes.txt"));
  EXPECT_EQ(test::readFile(dir / "mine" / io::OutputBundle::kMarker), "macchia walk\n");
  EXPECT_EQ(test::runMacchia(args).exitCode, 0); // its own folder: replaced without asking
}

// A write that fails part-way (the file-size limit stands in for a full disk:
// every write past it fails with EFBIG, as ENOSPC would) is exit 3 naming the
// file and the OS error; the output folder is left as it was, no staging
// folder stays. Before, a failed PNG or GeoJSON write still ended "built".
TEST(Output, aWriteFailingPartWayIsExit3AndLeavesNoOutput) {
  const fs::path dir = test::freshDir("output_write_fails");
  const fs::path scene = test::writeSampleScene(dir / "scene", true);
  std::set<std::string> failed;
  // Limits that stop, first, a GeoTIFF, a PNG, then the larger cover files.
  for (const char* limit : {"3000", "50000", "200000", "12000000"}) {
    const fs::path out = dir / (std::string("out-") + limit);
    const auto r = test::runMacchiaUnder(
        std::string("trap '' XFSZ; exec prlimit --fsize=").append(limit).append(" "),
        {"build", scene.string(), "-o", out.string(), "--no-cache", "-q"});
    EXPECT_EQ(r.exitCode, 3) << limit << ": " << r.err;
    EXPECT_NE(r.err.find("(File too large)"), std::string::npos) << r.err;
    const auto at = r.err.find("cannot write ");
    ASSERT_NE(at, std::string::npos) << r.err;
    failed.insert(
        fs::path(r.err.substr(at + 13, r.err.find(' ', at + 13) - at - 13)).extension().string());
    EXPECT_FALSE(fs::exists(out)) << limit;
  }
  // The plant inventory is written beside the rest: which file meets the limit
  // first past 200 kB depends on timing; each is named with the OS error.
  EXPECT_TRUE(failed.count(".tif") && failed.count(".png")) << ::testing::PrintToString(failed);
  for (const auto& e : failed)
    EXPECT_TRUE((std::set<std::string>{".tif", ".png", ".bin", ".csv", ".geojson", ".gpkg", ".glb"})
                    .count(e))
        << e;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

// The writers GDAL and the plain formats share check every write: /dev/full
// answers each with ENOSPC.
TEST(Output, everyWriterReportsAFullDisk) {
  try {
    geo::writeWholeFile("/dev/full", "x", 1);
    ADD_FAILURE() << "a write to /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_THROW(scatter::writeGrassFile("/dev/full", scatter::GrassField{}, {}), OutputError);
  io::Image8 px{2, 2, 3, std::vector<std::uint8_t>(12, 7)};
  const std::vector<std::uint8_t> png = io::encodePng(px);
  EXPECT_THROW(geo::writeWholeFile("/dev/full", png.data(), png.size()), OutputError);
}
