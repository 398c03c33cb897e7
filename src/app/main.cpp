// The `macchia` command line (`macchia-app`, run by the `macchia` launcher,
// launcher.cpp). Bad input or data: one clear line, exit 2.
#include "app/cli_options.hpp"
#include "app/commands.hpp"
#include "app/version.hpp"
#include "geo/error.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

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
  macchia::app::addClassifyCommand(app, exitCode);
  macchia::app::addMeshCommand(app, exitCode);
  macchia::app::addRenderCommand(app, exitCode);
  macchia::app::addViewCommand(app, exitCode);
  macchia::app::addCompareCommand(app, exitCode);
  macchia::app::addWalkCommand(app, exitCode);
  macchia::app::addTestIslandCommand(app, exitCode);
  macchia::app::addExportTilesCommand(app, exitCode);
  // An unknown subcommand is named, with the closest one.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({}))
      names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const auto near = macchia::app::closestName(argv[1], names);
      std::string list;
      for (const auto& n : names)
        list += (list.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "macchia: unknown command '%s'%s (commands: %s; see macchia --help)\n",
                   argv[1], near ? (" (did you mean '" + *near + "'?)").c_str() : "", list.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const macchia::InputError& e) {
    std::fprintf(stderr, "macchia: %s\n", e.what());
    return 2;
  } catch (const macchia::OutputError& e) {
    std::fprintf(stderr, "macchia: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "macchia: internal error: %s\n", e.what());
    return 1;
  }
  return exitCode;
}
