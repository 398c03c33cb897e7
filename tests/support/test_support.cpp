#include "support/test_support.hpp"

#include "geo/error.hpp"
#include "scene/scene.hpp"

#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>

namespace macchia::test {

namespace fs = std::filesystem;

fs::path sourceDir() {
  return fs::path(MACCHIA_SAMPLES).parent_path();
}
fs::path sampleDir() {
  return fs::path(MACCHIA_SAMPLES) / "haifa_carmel";
}
fs::path sampleScene() {
  return sampleDir() / "scene.toml";
}
fs::path macchiaExe() {
  return fs::path(MACCHIA_EXE);
}
const fs::path& sampleBundle() {
  static const fs::path p = [] {
    const fs::path b(MACCHIA_SAMPLE_BUNDLE);
    // Run outside ctest (no fixture), the test builds it itself.
    if (!fs::exists(b / "report.json")) {
      const auto r = runMacchia({"build", sampleScene().string(), "-o", b.string(), "-q"});
      EXPECT_EQ(r.exitCode, 0) << r.err;
    }
    return b;
  }();
  return p;
}
const fs::path& monacoBundle() {
  static const fs::path p = [] {
    const fs::path b(MACCHIA_MONACO_BUNDLE);
    if (!fs::exists(b / "report.json")) {
      const auto r =
          runMacchia({"build", (sourceDir() / "data_samples/monaco_osm/scene.toml").string(), "-o",
                      b.string(), "-q", "--inventory", "csv,geojson"});
      EXPECT_EQ(r.exitCode, 0) << r.err;
    }
    return b;
  }();
  return p;
}

fs::path freshDir(const std::string& name) {
  // ctest runs tests in parallel processes: the test's own name keeps folders apart.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string owner = info ? std::string(info->test_suite_name()) + "." + info->name() : "x";
  const fs::path p = fs::path(MACCHIA_TEST_TMP) / owner / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
} // namespace

RunResult runMacchia(const std::vector<std::string>& args) {
  return runMacchiaUnder("", args);
}

RunResult runMacchiaUnder(const std::string& shellPrefix, const std::vector<std::string>& args) {
  return runProgram(macchiaExe(), args, shellPrefix);
}

RunResult runProgram(const fs::path& exe, const std::vector<std::string>& args,
                     const std::string& shellPrefix) {
  static int counter = 0;
  const fs::path errFile = fs::path(MACCHIA_TEST_TMP) / ("stderr-" + std::to_string(::getpid()) +
                                                         "-" + std::to_string(counter++) + ".txt");
  std::string cmd = shellPrefix;
  cmd.append(quote(exe.string()));
  // Appended piece by piece: GCC 12 warns (-Wstringop-overflow, falsely) on " " + string.
  for (const auto& a : args)
    cmd.append(" ").append(quote(a));
  cmd.append(" 2>").append(quote(errFile.string()));
  RunResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0)
    r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = readFile(errFile);
  fs::remove(errFile);
  return r;
}

std::string neededLibraries(const fs::path& exe) {
  const RunResult r = runProgram("readelf", {"-d", exe.string()});
  std::string needed;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.find("(NEEDED)") != std::string::npos) needed += line + "\n";
  return needed;
}

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& contents) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f << contents;
}

bool dirIsEmptyOrMissing(const fs::path& p) {
  return !fs::exists(p) || fs::is_empty(p);
}

std::string sampleSceneText(bool light) {
  std::string s = readFile(sampleScene());
  for (const char* f : {"srtm3_tiles/N32E034.hgt", "srtm3_tiles/N32E035.hgt", "landsat8_rgb.tif",
                        "labels/reference_shoreline.geojson"}) {
    const std::string q = std::string(1, '"').append(f).append(1, '"'); // (GCC 12 PR105651)
    const auto pos = s.find(q);
    EXPECT_NE(pos, std::string::npos) << q;
    if (pos != std::string::npos)
      s.replace(pos, q.size(), (sampleDir() / f).string().insert(0, 1, '"').append(1, '"'));
  }
  if (light) {
    auto replace = [&](const std::string& from, const std::string& to) {
      const auto pos = s.find(from);
      EXPECT_NE(pos, std::string::npos) << from;
      if (pos != std::string::npos) s.replace(pos, from.size(), to);
    };
    replace("[frame]\n", "[frame]\nextent_lonlat = [34.94, 32.80, 34.975, 32.83]\n");
    s += "\n[texturing]\ntexture_size = 128\n"; // over the preset's 512
  }
  return s;
}

std::string presetList(const std::string& header) {
  const std::string text = readFile(sourceDir() / "src/scene/presets/mediterranean.toml");
  std::string out;
  std::size_t at = 0;
  while ((at = text.find("\n" + header + "\n", at)) != std::string::npos) {
    ++at;
    // To the next table header of another kind (a comment line before it stays out).
    std::size_t end = at + header.size();
    for (;;) {
      end = text.find("\n[", end);
      if (end == std::string::npos || text.compare(end + 1, header.size(), header) != 0) break;
      ++end;
    }
    const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
    out += text.substr(at, stop - at);
    if (end == std::string::npos) break;
    at = stop;
  }
  EXPECT_FALSE(out.empty()) << header;
  return out;
}

fs::path writeSampleScene(const fs::path& dir, bool light) {
  writeFile(dir / "scene.toml", sampleSceneText(light));
  return dir / "scene.toml";
}

fs::path fourTileSampleJob(const fs::path& dir, bool run) {
  const fs::path scene = writeSampleScene(dir, true), job = dir / "job";
  const auto p = runMacchia({"plan", scene.string(), "-o", job.string(), "--tile-km", "2", "-q"});
  EXPECT_EQ(p.exitCode, 0) << p.err;
  if (run && p.exitCode == 0) {
    const auto r = runMacchia({"run", job.string(), "-j", "2", "-q"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
  }
  return job;
}

std::string sceneErrorOf(const std::string& toml, const std::string& dirName) {
  const fs::path dir = freshDir(dirName);
  writeFile(dir / "s.toml", toml);
  try {
    loadScene(dir / "s.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string sceneErrorOnSampleDem(const std::string& extra, const std::string& dirName) {
  return sceneErrorOf("[dem]\npath = \"" + (sampleDir() / "dem_srtm3_wgs84.tif").string() + "\"\n" +
                          extra,
                      dirName);
}

} // namespace macchia::test
