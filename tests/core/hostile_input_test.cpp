// Input from strangers: every case is a clear error (exit 2, one line naming the
// file, key or option), never a crash, a hang or an "internal error".
#include "io/exif.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
struct Case {
  std::string name;
  std::vector<std::string> args;
  std::string expected; // in stderr
};

void expectClearErrors(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const auto r = test::runMacchia(c.args);
    EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << c.name;
  }
}

// The sample's DEM with `extra` after it, as a scene file in `dir`.
fs::path sceneWith(const fs::path& dir, const std::string& name, const std::string& extra) {
  const fs::path p = dir / (name + ".toml");
  test::writeFile(p, "[dem]\npath = \"" + (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                         "\"\n" + extra);
  return p;
}
} // namespace

TEST(HostileInput, sceneNumbersMustBeFiniteAndInTheirRange) {
  const fs::path d = test::freshDir("hostile_numbers");
  const std::string out = (d / "out").string();
  test::writeFile(
      d / "f.toml",
      "[synthetic]\norigin_lat = 43.5\norigin_lon = 16.4\nmin_m = -1e30\nmax_m = 1e30\n");
  expectClearErrors({
      {"cell_m inf",
       {"build", sceneWith(d, "a", "[frame]\ncell_m = inf\n").string(), "-o", out},
       "frame.cell_m: expected a finite number, got inf"},
      {"cell_m 1e-6",
       {"build", sceneWith(d, "b", "[frame]\ncell_m = 1e-6\n").string(), "-o", out},
       "frame.cell_m"},
      {"sea level nan",
       {"build", sceneWith(d, "c", "[sea]\nsea_level_m = nan\n").string(), "-o", out},
       "sea.sea_level_m: expected a finite number, got nan"},
      {"density inf",
       {"build",
        sceneWith(d, "e",
                  "[[species]]\nname = \"x\"\nkind = \"shrub\"\nradius_m = 1\n"
                  "density_per_ha = inf\n")
            .string(),
        "-o", out},
       "density_per_ha: expected a finite number"},
      {"synthetic 1e30", {"build", (d / "f.toml").string(), "-o", out}, "synthetic.min_m"},
  });
  EXPECT_FALSE(fs::exists(out));
}

TEST(HostileInput, deeplyNestedTomlIsRefusedBeforeParsing) {
  const fs::path d = test::freshDir("hostile_nested");
  test::writeFile(d / "deep.toml", "a = " + std::string(100000, '[') + std::string(100000, ']'));
  test::writeFile(d / "deep_path.toml", "[walk]\nsize = { a = " + std::string(5000, '{') + "\n");
  expectClearErrors({
      {"scene",
       {"build", (d / "deep.toml").string(), "-o", (d / "o").string()},
       "deep.toml:1: arrays or inline tables nested deeper than 64 levels"},
      {"walk path",
       {"walk", test::sampleBundle().string(), (d / "deep_path.toml").string(), "-o",
        (d / "w").string()},
       "nested deeper than 64 levels"},
  });
}

TEST(HostileInput, onlyRegularFilesAreReadNeverAFifoADeviceOrALinkLoop) {
  const fs::path d = test::freshDir("hostile_files");
  ASSERT_EQ(::mkfifo((d / "fifo.toml").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((d / "dem.tif").c_str(), 0600), 0);
  fs::create_symlink(d / "loop_b.toml", d / "loop_a.toml");
  fs::create_symlink(d / "loop_a.toml", d / "loop_b.toml");
  const fs::path fifoDem = sceneWith(d, "s", "");
  test::writeFile(fifoDem, "[dem]\npath = \"" + (d / "dem.tif").string() + "\"\n");
  expectClearErrors({
      {"scene FIFO",
       {"build", (d / "fifo.toml").string(), "-o", (d / "o").string()},
       "is not a regular file"},
      {"DEM FIFO", {"build", fifoDem.string(), "-o", (d / "o").string()}, "is not a regular file"},
      {"scene link loop",
       {"build", (d / "loop_a.toml").string(), "-o", (d / "o").string()},
       "cannot read"},
      {"photo /dev/zero",
       {"compare", test::sampleBundle().string(), "/dev/zero", "-o", (d / "c").string()},
       "is not a regular file"},
      {"walk path FIFO",
       {"walk", test::sampleBundle().string(), (d / "fifo.toml").string(), "-o",
        (d / "w").string()},
       "is not a regular file"},
  });
}

TEST(HostileInput, meshOptionsAndHeightsAreChecked) {
  const fs::path d = test::freshDir("hostile_mesh");
  const std::string dem = (test::sampleDir() / "dem_srtm3_utm36n_30m.tif").string();
  const std::string out = (d / "m.glb").string();
  expectClearErrors({
      {"error nan",
       {"mesh", dem, "--cell", "30", "--error", "nan", "-o", out},
       "mesh --error: expected a number"},
      {"tile 0.5", {"mesh", dem, "--cell", "30", "--tile", "0.5", "-o", out}, "mesh --tile"},
      {"tile -3", {"mesh", dem, "--cell", "30", "--tile", "-3", "-o", out}, "mesh --tile"},
      {"cell inf", {"mesh", dem, "--cell", "inf", "-o", out}, "--cell: Value inf not in range"},
      {"output a folder", {"mesh", dem, "--cell", "30", "-o", d.string()}, "is a folder"},
  });
  EXPECT_FALSE(fs::exists(out));
}

TEST(HostileInput, walkNumbersAreChecked) {
  const fs::path d = test::freshDir("hostile_walk");
  test::writeFile(d / "p.toml", "[[waypoints]]\nlat = 32.79\nlon = 34.99\n\n[[waypoints]]\n"
                                "lat = 32.796\nlon = 34.985\n");
  const std::string b = test::sampleBundle().string(), p = (d / "p.toml").string();
  expectClearErrors({
      {"speed 1e-9", {"walk", b, p, "-o", (d / "w").string(), "--speed", "1e-9"}, "walk --speed"},
      {"fps nan", {"walk", b, p, "-o", (d / "w").string(), "--fps", "nan"}, "walk --fps"},
      {"height inf", {"walk", b, p, "-o", (d / "w").string(), "--height", "inf"}, "walk --height"},
  });
}

// Requests beyond the machine's memory are refused before any work, naming
// the key that asked (they ended in std::bad_alloc, "internal error", exit 1).
TEST(HostileInput, requestsBeyondTheMachinesMemoryNameTheirKey) {
  const fs::path d = test::freshDir("hostile_memory");
  const std::string out = (d / "out").string();
  expectClearErrors({
      {"a 1.5e12-cell grid",
       {"build",
        sceneWith(d, "a", "[frame]\ncell_m = 0.01\n[limits]\nmax_cells = 4000000000000\n").string(),
        "-o", out},
       "a.toml frame.cell_m: the build would need about"},
      {"a grass grid of 1e11 candidates",
       {"build",
        sceneWith(d, "b",
                  "[scatter]\ngrass_cell_m = 0.05\n[[species]]\nname = \"g\"\nkind = \"grass\"\n"
                  "height_m = [0.4, 1.2]\n")
            .string(),
        "-o", out},
       "b.toml scatter.grass_cell_m: the build would need about"},
  });
  EXPECT_FALSE(fs::exists(out));
}

// `info` on a VRT claiming 10^6 x 10^6 pixels answers from a sample (it read
// all 10^12 pixels and never finished).
TEST(HostileInput, infoOnAHugeVrtAnswersFromASample) {
  const fs::path d = test::freshDir("hostile_info");
  GDALAllRegister();
  GDALDatasetH src = GDALOpen((test::sampleDir() / "dem_srtm3_wgs84.tif").c_str(), GA_ReadOnly);
  ASSERT_TRUE(src);
  const char* args[] = {"-of", "VRT", "-outsize", "1000000", "1000000", nullptr};
  GDALTranslateOptions* to = GDALTranslateOptionsNew(const_cast<char**>(args), nullptr);
  GDALClose(GDALTranslate((d / "huge.vrt").c_str(), src, to, nullptr));
  GDALTranslateOptionsFree(to);
  GDALClose(src);
  const auto r = test::runMacchia({"info", (d / "huge.vrt").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 1000000);
  EXPECT_EQ(j["bands"][0]["approximate"], true);
  EXPECT_GT(j["bands"][0]["max"].get<double>(), 300.0);
}

// A photo's EXIF from a stranger: tags out of range are named, never a camera
// 20 km up or a field of view from an absurd focal length.
TEST(HostileInput, exifNumbersOutOfRangeAreNamed) {
  const fs::path d = test::freshDir("hostile_exif");
  const std::vector<unsigned char> rgb(64 * 48 * 3, 128);
  auto photo = [&](const char* name, auto edit) {
    io::PhotoExif e;
    e.lat = 32.785, e.lon = 34.955, e.headingDeg = 60.0, e.focal35mm = 28.0;
    edit(e);
    const fs::path p = d / name;
    io::writeJpegWithExif(p.string(), 64, 48, rgb.data(), e);
    return p.string();
  };
  const std::string b = test::sampleBundle().string();
  expectClearErrors({
      {"altitude 20 km",
       {"compare", b, photo("alt.jpg", [](io::PhotoExif& e) { e.altM = 20000.0; }), "-o",
        (d / "c").string()},
       "EXIF GPSAltitude: expected -500..9000 m"},
      {"heading 400",
       {"compare", b, photo("heading.jpg", [](io::PhotoExif& e) { e.headingDeg = 400.0; }), "-o",
        (d / "c").string()},
       "EXIF GPSImgDirection"},
      {"focal 20000",
       {"compare", b, photo("focal.jpg", [](io::PhotoExif& e) { e.focal35mm = 20000.0; }), "-o",
        (d / "c").string()},
       "EXIF FocalLengthIn35mmFilm"},
  });
  EXPECT_FALSE(fs::exists(d / "c"));
}
