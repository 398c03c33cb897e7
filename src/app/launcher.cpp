// `macchia`: the command users run. It answers --version itself, runs `mesh`
// in `macchia-mesh` (the mesher and libpng only), `classify` in
// `macchia-classify` (no OpenImageIO, GL or CGAL) and every other command in
// `macchia-app` beside it, which links GDAL, OpenCV, OpenImageIO, CGAL's and
// GL's libraries (270 shared objects, ~0.4 s in the dynamic loader before
// main): asking the version loads none, meshing a PNG few.
#include "app/version.hpp"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--") == 0) break;
    if (std::strcmp(argv[i], "--version") == 0) {
      std::printf("%s\n", macchia::app::kVersion);
      return 0;
    }
  }
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    std::fprintf(stderr, "macchia: cannot find its own path (/proc/self/exe: %s)\n",
                 std::strerror(errno));
    return 1;
  }
  self[n] = '\0';
  std::string app(self);
  // Commands with a small program of their own; the rest run in macchia-app.
  std::string program = "macchia-app";
  for (const char* own : {"mesh", "classify"})
    if (argc > 1 && std::strcmp(argv[1], own) == 0) program = std::string("macchia-") + own;
  app = app.substr(0, app.find_last_of('/') + 1) + program;
  // Large grids in transparent huge pages: glibc's malloc then madvises its
  // big blocks, and a fresh 67 MP grid takes ~130 page faults instead of
  // ~66,000 (each costly in a VM); outputs do not change. A tunable the user
  // set is kept, and wins.
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  std::string value = "glibc.malloc.hugetlb=1";
  if (tunables && *tunables) value += std::string(":") + tunables;
  setenv("GLIBC_TUNABLES", value.c_str(), 1);
  execv(app.c_str(), argv); // argv[0] kept: usage and messages still say `macchia`
  std::fprintf(stderr, "macchia: cannot run %s: %s (install it beside macchia)\n", app.c_str(),
               std::strerror(errno));
  return 1;
}
