// Compiled into every test executable: before main, the process (and every
// `macchia` it runs) gets HOME, caches and temporary files under the build
// tree, so a test run never writes to the user's home or /tmp. Set here rather
// than through ctest's ENVIRONMENT so that running a test binary by hand is as
// safe as running it through ctest.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

const bool kEnvironmentSet = [] {
  const std::filesystem::path root = MACCHIA_TEST_ROOT;
  auto set = [](const char* name, const std::filesystem::path& p, bool create = true) {
    if (create) std::filesystem::create_directories(p);
    ::setenv(name, p.c_str(), 1);
  };
  set("HOME", root / "home");
  set("XDG_CACHE_HOME", root / "home" / ".cache", false); // must stay absent
  set("MESA_SHADER_CACHE_DIR", root / "mesa-shader-cache");
  set("TMPDIR", root / "tmp" / "system");
  set("MACCHIA_CACHE_DIR", root / "tmp" / "stage-cache");
  ::setenv("GDAL_PAM_ENABLED", "NO", 1);
  return true;
}();

} // namespace
