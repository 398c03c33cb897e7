// `macchia`: the command users run. It answers --version itself and runs
// every command in `macchia-app` beside it, which links GDAL, OpenCV,
// OpenImageIO, CGAL's and GL's libraries (270 shared objects, most of a
// second in the dynamic loader before main): asking the version loads none.
#include "app/version.hpp"

#include <cerrno>
#include <climits>
#include <cstdio>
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
  app = app.substr(0, app.find_last_of('/') + 1) + "macchia-app";
  execv(app.c_str(), argv); // argv[0] kept: usage and messages still say `macchia`
  std::fprintf(stderr, "macchia: cannot run %s: %s (install it beside macchia)\n", app.c_str(),
               std::strerror(errno));
  return 1;
}
