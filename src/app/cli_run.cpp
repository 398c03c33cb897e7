// The part of main() that macchia-app and macchia-mesh share: an unknown
// command named with the closest one, and every error as one line.
#include "app/commands.hpp"
#include "app/version.hpp"
#include "geo/error.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace macchia::app {

namespace {
// The closest name within two edits, for "did you mean".
std::optional<std::string> closestName(const std::string& word,
                                       const std::vector<std::string>& names) {
  std::optional<std::string> best;
  std::size_t bestD = 3;
  for (const std::string& n : names) {
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(n.size() + 1);
    for (std::size_t j = 0; j <= n.size(); ++j)
      row[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= n.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (word[i - 1] == n[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[n.size()] < bestD) bestD = row[n.size()], best = n;
  }
  return best;
}
} // namespace

int runCommandLine(CLI::App& app, int argc, char** argv, const int& exitCode) {
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({}))
      names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const auto near = closestName(argv[1], names);
      std::string list;
      for (const auto& n : names)
        list += (list.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "macchia: unknown command '%s'%s (commands: %s; see macchia --help)\n",
                   argv[1], near ? (" (did you mean '" + *near + "'?)").c_str() : "", list.c_str());
      return 2;
    }
  }
  try {
    // An empty output path is bad input for every command that takes one
    // (std::filesystem would fail on it deep inside, as an internal error).
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const bool flag = a == "-o" || a == "--output";
      if ((flag && i + 1 < argc && std::string(argv[i + 1]).empty()) || a == "--output=")
        throw InputError(std::string(argc > 1 ? argv[1] : "macchia") +
                         " -o: an empty path; give the output " +
                         "folder or file (for example -o out/scene)");
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "macchia: %s\n", e.what());
    return 2;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "macchia: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "macchia: internal error: %s\n", e.what());
    return 1;
  }
  return exitCode;
}

int runSingleCommand(int argc, char** argv,
                     const std::function<void(CLI::App&, int& exitCode)>& addCommand) {
  CLI::App app{"Macchia: real Mediterranean landscapes from public geodata"};
  app.require_subcommand(1);
  app.set_version_flag("--version", kVersion);
  app.option_defaults()->always_capture_default();
  int exitCode = 0;
  addCommand(app, exitCode);
  return runCommandLine(app, argc, argv, exitCode);
}

} // namespace macchia::app
