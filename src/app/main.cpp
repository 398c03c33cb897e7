// The `macchia` command line (`macchia-app`, run by the `macchia` launcher,
// launcher.cpp). Bad input or data: one clear line, exit 2.
#include "app/commands.hpp"
#include "app/version.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>

using macchia::app::kVersion;

int main(int argc, char** argv) {
  // --version answers after any subcommand too, before anything is parsed or loaded.
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--") == 0) break;
    if (std::strcmp(argv[i], "--version") == 0) {
      std::printf("%s\n", kVersion);
      return 0;
    }
  }
  CLI::App app{"Macchia: real Mediterranean landscapes from public geodata"};
  app.require_subcommand(1);
  app.set_version_flag("--version", kVersion);
  // --help shows each option's default.
  app.option_defaults()->always_capture_default();
  int exitCode = 0;
  macchia::app::addInfoCommand(app, exitCode);
  macchia::app::addBuildCommand(app, exitCode);
  macchia::app::addPlanCommand(app, exitCode);
  macchia::app::addRunCommand(app, exitCode);
  macchia::app::addClassifyCommand(app, exitCode);
  macchia::app::addMeshCommand(app, exitCode, macchia::app::loadRasterHeightmap);
  macchia::app::addRenderCommand(app, exitCode);
  macchia::app::addViewCommand(app, exitCode);
  macchia::app::addCompareCommand(app, exitCode);
  macchia::app::addWalkCommand(app, exitCode);
  macchia::app::addTestIslandCommand(app, exitCode);
  macchia::app::addSceneCommand(app, exitCode);
  macchia::app::addInitCommand(app, exitCode);
  macchia::app::addExportTilesCommand(app, exitCode);
  return macchia::app::runCommandLine(app, argc, argv, exitCode);
}
