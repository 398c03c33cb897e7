#include "tiles/tiles_support.hpp"

#include "support/test_support.hpp"

#include <cstdio>
#include <gtest/gtest.h>

namespace macchia::test {

namespace fs = std::filesystem;

// The tileset of the sample, exported once per process.
const fs::path& sampleTiles() {
  static const fs::path dir = [] {
    const fs::path d = freshDir("tiles-sample");
    const auto r =
        runMacchia({"export-tiles", sampleBundle().string(), "-o", (d / "tiles").string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return d / "tiles";
  }();
  return dir;
}

std::string run(const std::string& cmd) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n = 0;
  while (p && (n = std::fread(buf, 1, sizeof buf, p)) > 0)
    out.append(buf, n);
  const int rc = p ? ::pclose(p) : -1;
  return rc == 0 ? out : "FAILED(" + std::to_string(rc) + "): " + out;
}

} // namespace macchia::test
