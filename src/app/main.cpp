// The `macchia` command line. Bad input or data: one clear line, exit 2.
#include "app/commands.hpp"
#include "geo/error.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"Macchia: real Mediterranean landscapes from public geodata"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "macchia 0.1.0");
  int exitCode = 0;
  macchia::app::addInfoCommand(app, exitCode);
  macchia::app::addBuildCommand(app, exitCode);
  macchia::app::addClassifyCommand(app, exitCode);
  macchia::app::addMeshCommand(app, exitCode);
  macchia::app::addRenderCommand(app, exitCode);
  macchia::app::addViewCommand(app, exitCode);
  macchia::app::addCompareCommand(app, exitCode);
  macchia::app::addWalkCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const macchia::InputError& e) {
    std::fprintf(stderr, "macchia: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "macchia: internal error: %s\n", e.what());
    return 1;
  }
  return exitCode;
}
