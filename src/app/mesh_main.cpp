// `macchia-mesh`: `macchia mesh` as its own small program, which the launcher
// runs for that command. It links the mesher, TBB, meshoptimizer and libpng
// (a few dozen shared objects, not macchia-app's 270), so meshing a PNG
// heightmap does not wait ~0.4 s for GDAL, OpenImageIO and GL to load. Any
// other raster is handed to macchia-app, which reads it with GDAL.
#include "app/commands.hpp"
#include "geo/error.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <climits>
#include <cstring>
#include <string>
#include <unistd.h>

namespace {
char** gArgv = nullptr;

// Replaces this process with macchia-app beside it, same arguments.
[[noreturn]] macchia::geo::Grid<float> runFullProgram(const std::string& path, double) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw macchia::InputError("mesh: cannot find macchia-app to read " + path);
  self[n] = '\0';
  std::string app(self);
  app = app.substr(0, app.find_last_of('/') + 1) + "macchia-app";
  std::fflush(stdout);
  execv(app.c_str(), gArgv);
  throw macchia::InputError("mesh: cannot run " + app + " to read " + path + " (" +
                            std::strerror(errno) + ")");
}
} // namespace

int main(int argc, char** argv) {
  gArgv = argv;
  return macchia::app::runSingleCommand(argc, argv, [](CLI::App& app, int& exitCode) {
    macchia::app::addMeshCommand(app, exitCode, runFullProgram);
  });
}
